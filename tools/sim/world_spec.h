// What the simulated world holds: the box with its tape lines, the floor,
// the lights, and where things start.  Filled from a scenario file
// (scenario.h) or by tests.  Lengths in mm, angles in rad, masses in kg.
#pragma once

#include <string>
#include <vector>

namespace hakobu::sim {

// An sRGB-ish linear colour as MuJoCo takes it, 0..1.
struct Rgb {
  double r = 0, g = 0, b = 0;
};

// The tape colours by colour-class name ("pink", "blue", "yellow", "green",
// "orange"): reflectances chosen so the rendered, converted frame lands in
// that class of the real ERS-7 table (7general.tm).  Throws on an unknown name.
Rgb tapeColour(const std::string& class_name);

// Target specification, the same fields as the target-spec JSON.
struct TapeLayout {
  std::string front = "pink";
  std::string back = "blue";
  std::string side = "yellow";
  double tape_width_mm = 20;
  double end_inset_mm = 10;    // line ends from the box's short ends
  double edge_inset_mm = 5;    // length-wise lines from the long edges
  double side_from_right_mm = -1;   // centre of the width-wise line from the right end; <0: length/4
};

struct BoxSpec {
  double length_mm = 300;   // along the object's y (its left-right)
  double width_mm = 200;    // along the object's x (front-back)
  double height_mm = 90;
  double mass_kg = 0.4;
  double friction = 0.5;    // sliding friction against the floor and the robot
  Rgb body{0.77, 0.69, 0.67};   // pale grey card: "unsaturated" in the real table
  TapeLayout tape;
  double x_mm = 700, y_mm = 0, theta_rad = 3.14159265358979323846;   // world pose of the box centre
};

struct Marker {   // a small world-fixed sphere (camera agreement tests)
  double x_mm, y_mm, z_mm, radius_mm;
  Rgb colour;
};

// A tape line on the floor (a landmark, vision/landmarks.h): world frame.
struct FloorTape {
  std::string colour = "orange";   // colour-class name (tapeColour)
  double x1_mm = 0, y1_mm = 0, x2_mm = 0, y2_mm = 0;
  double width_mm = 20;
};

struct Lighting {
  double sun_azimuth_rad = 0.6;    // direction the light comes from, world frame
  double sun_elevation_rad = 1.1;
  double sun_intensity = 0.65;
  double ambient = 0.35;
  bool shadows = true;
  // The sun's shadow map covers +-shadow_clip_m around the robot (the light
  // follows it): the robot, its shadow and a box it touches.  A tight
  // frustum lets a small map keep the detail (256 px over 0.9 m: 3.5 mm
  // per texel, about one image pixel on a box top 0.7 m away).
  int shadow_map_px = 256;          // shadow map size (render time grows with it)
  double shadow_clip_m = 0.45;
};

struct WorldSpec {
  BoxSpec box;
  bool has_box = true;
  Rgb carpet{0.16, 0.28, 0.165};   // dark, muted like the real carpet; "green" in the real table
  Lighting light;
  std::vector<Marker> markers;
  std::vector<FloorTape> floor_tapes;
  bool legged = false;            // free-floating body driven by leg actuators
  int render_width = 0, render_height = 0;   // offscreen buffer (set by the camera)
};

}  // namespace hakobu::sim
