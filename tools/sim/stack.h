// The hakobu objects as the robot runs them, set up for the host: Vision
// (colour table), Cognition (target spec, colour roles, camera projector,
// the Pilot) and Locomotion (walk calibration).  The simulator, replay and
// the evaluation tools share this so they run the same configuration.
//
//   sim::Stack stack(sim::StackOptions{tm, col, spec_json});
//   stack.addTo(simulation);   // or addReplayObjects(runtime)
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "firmware/cognition/CognitionObject.h"
#include "firmware/cognition/PilotAdapter.h"
#include "firmware/locomotion/LocomotionObject.h"
#include "firmware/vision/VisionObject.h"
#include "tools/sim/world.h"
#include "tools/sim/world_spec.h"
#include "vision/landmarks.h"
#include "vision/target_project.h"
#include "vision/target_spec.h"

namespace hakobu::sim {

class Simulation;

struct StackOptions {
  std::string tm_path;            // empty: HAKOBU_SHARED_DATA/ers7/7general.tm
  std::string col_path;           // empty: HAKOBU_SHARED_DATA/ers7/default.col
  std::string target_spec_json;   // the spec text (a scenario's), or
  std::string target_spec_path;   // a spec file (wins when set)
  // A walk calibration table measured in the simulator's legged mode
  // (hakobu walk measure --legged --out TABLE).  When set, addTo() gives it
  // to the Locomotion object (odometry through it, the walk compensated by
  // it) in place of the kinematic mode's walkcal fit.  Empty: none.
  std::string legged_walkcal_path;
  // Floor landmarks the robot is told of (a scenario's floor_tapes, world
  // frame) and where the robot starts in that frame: the cognition object
  // gets them as a LANDMARK.CFG map in the robot's start frame (the
  // odometry's origin, the frame of the Pilot's world goals).  Empty: no
  // localisation.
  std::vector<FloorTape> floor_tapes;
  PlanePose robot_start;
};

std::string defaultTmPath();
std::string defaultColPath();

class Stack {
 public:
  // Throws std::runtime_error naming the file and field at fault.
  explicit Stack(const StackOptions& options);
  // Vision, Cognition and Locomotion into a simulation (kinematic mode:
  // the body follows the locomotion object's executed walk).
  void addTo(Simulation& sim);

  vision::VisionObject vision;
  cognition::CognitionObject cognition;
  locomotion::LocomotionObject locomotion;
  cognition::PilotAdapter pilot;
  vision::CameraProjector projector;
  vision::TargetSpec spec{};
  vision::RoleTable roles{};
  vision::LandmarkMap landmarks{};

 private:
  std::string legged_walkcal_path_;
};

}  // namespace hakobu::sim
