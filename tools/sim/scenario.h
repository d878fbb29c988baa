// A simulation scenario, read from JSON (tools/sim/scenarios/*.json):
//
//   {
//     "name": "demo", "description": "...", "duration_s": 100,
//     "box": {"length_mm": 300, "width_mm": 200, "height_mm": 90, "mass_kg": 0.4,
//             "friction": 0.5, "x_mm": 900, "y_mm": 0, "theta_deg": 180,
//             "side_from_right_mm": 75},
//     "target": {"front": "pink", "back": "blue", "side": "yellow",
//                "tape_width_mm": 20, "end_inset_mm": 10, "edge_inset_mm": 5},
//     "robot": {"x_mm": 0, "y_mm": 0, "theta_deg": 0, "head_deg": [-20, 0, 0]},
//     "camera": {"noise_y": 2.5, "noise_c": 2, "vignetting": 0.35, "corner_cr": 6,
//                "corner_cb": 10, "exposure": 1, "white_balance": [1, 1, 1]},
//     "odometry": {"noise_scale": 1},
//     "lighting": {"sun_azimuth_deg": 35, "sun_elevation_deg": 63, "sun": 0.65,
//                  "ambient": 0.35, "shadows": true},
//     "faults": [{"kind": "frame_drops", "rate": 0.2},
//                {"kind": "nudge_box", "at_s": 20, "dx_mm": 60, "dy_mm": 0, "dtheta_deg": 10},
//                {"kind": "occlude", "at_s": 12, "duration_s": 2},
//                {"kind": "odometry_slip", "at_s": 30, "dx_mm": 40, "dtheta_deg": 5}],
//     "request": {"kind": "push_target", "goal_x_mm": -350, "push_distance_mm": 400, ...},
//     "drive": [{"at_s": 0, "vx_mm_s": 100, "vy_mm_s": 0, "omega_rad_s": 0}],
//     "locomotion": "kinematic" | "legged"   (tools/sim/legged.h; default kinematic)
//   }
//
// Every member is optional except the ones a field's absence would make
// meaningless; unknown members are errors (FILE: field 'box.lenght_mm': ...).
// "request" is a PilotRequest (fields named as in firmware/msg/PilotRequest.h,
// angles in _deg or _rad); "drive" scripts body velocities when no
// locomotion object runs (kinematic mode only).
#pragma once

#include <string>
#include <vector>

#include "firmware/msg/PilotRequest.h"
#include "tools/sim/camera.h"
#include "tools/sim/world_spec.h"

namespace hakobu::sim {

struct Fault {
  enum Kind { kFrameDrops, kNudgeBox, kOcclude, kOdometrySlip } kind;
  double at_s = 0, duration_s = 0;
  double rate = 0;                       // frame drops: fraction of frames lost
  double dx_mm = 0, dy_mm = 0, dtheta_rad = 0;
};

struct DriveStep {
  double at_s = 0;
  double vx_mm_s = 0, vy_mm_s = 0, omega_rad_s = 0;
};

struct Scenario {
  std::string name = "unnamed";
  std::string description;
  std::string source;                    // file it was read from
  double duration_s = 60;
  WorldSpec world;
  PlanePose robot_start;
  double head_rad[3] = {-0.35, 0, 0};
  CameraEffects camera;
  double odometry_noise_scale = 1.0;
  std::vector<Fault> faults;
  bool has_request = false;
  msg::PilotRequest request{};
  std::vector<DriveStep> drive;
  std::string target_spec_json;          // the target spec the objects get
};

// Reads a scenario from a file, or by name from the scenario directory
// (HAKOBU_SCENARIO_DIR, "demo" -> demo.json).  Throws JsonError/runtime_error
// naming the file and field.
Scenario loadScenario(const std::string& name_or_file);
Scenario parseScenario(const std::string& json_text, const std::string& source);
// The names of the shipped scenarios.
std::vector<std::string> scenarioNames();

// Default PilotRequest fields of the first implementation (issue 8).
msg::PilotRequest defaultRequest();

}  // namespace hakobu::sim
