// A seeded spread of simulator scenes for scoring the box model: box
// lengths, widths and heights, ranges and viewing angles all around the box
// (both orientations, so left/right is exercised), and push positions (the
// robot close behind the box's back).  In every scene the robot stands still
// at the origin facing +x and looks at the box from a few head poses (a
// look-around: the box's centre, then each end); each scene is recorded as
// one hakobu log with ground truth.
//
//   std::vector<sim::SpreadScene> s = sim::makeSpread(sim::SpreadOptions{});
//   sim::recordScene(s[0], "out/scene_000.hlog");   // ~10 ms per rendered frame
//
// Head moves are hidden from the camera (the frames while the head jumps
// and the sensor frames catch up are dropped), so every logged frame is a
// view taken with the head still.  Host only.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "control/head_kinematics.h"
#include "tools/sim/scenario.h"

namespace hakobu::sim {

struct SpreadOptions {
  int scenes = 60;               // ordinary scenes (count)
  int push_scenes = 0;           // scenes from push positions (count)
  std::uint64_t seed = 1;
  int frames_per_look = 4;       // camera frames kept per head pose (count)
  double min_range_mm = 300, max_range_mm = 1000;      // robot origin to box centre
  double min_length_mm = 150, max_length_mm = 350;     // along the lines (the box's y)
  double min_width_mm = 80, max_width_mm = 200;        // across the lines (the box's x)
  double min_height_mm = 50, max_height_mm = 120;
  double max_bearing_rad = 0.45; // the box's centre this far left/right of straight ahead
};

struct SpreadScene {
  int index = 0;
  bool push = false;             // a push position: the robot close behind the box's back
  double length_mm = 0, width_mm = 0, height_mm = 0;   // target-spec names (length along the lines)
  double range_mm = 0;           // robot origin to box centre
  double bearing_rad = 0;        // direction of the box from the robot (robot frame)
  double view_rad = 0;           // where the robot is seen from the box, box frame: 0 in front, pi/2 at its left end
  std::vector<control::HeadAngles> looks;   // head poses, in order
  Scenario scenario;
  std::string describe() const;  // one line
};

// The scenes for these options: the same options, the same scenes.
std::vector<SpreadScene> makeSpread(const SpreadOptions& options);

// Simulated seconds the scene's recording lasts.
double sceneDuration(const SpreadScene& scene, int frames_per_look);

// Renders and logs the scene to log_path (camera, sensor, odometry, ground
// truth, the target spec).  Throws std::runtime_error naming the file.
void recordScene(const SpreadScene& scene, const std::string& log_path, int frames_per_look = 4,
                 std::uint64_t seed = 1);

}  // namespace hakobu::sim
