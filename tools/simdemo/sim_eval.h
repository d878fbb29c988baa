// The Pilot's evaluation trials in the MuJoCo simulator (the default world
// of `hakobu eval`): each trial is a generated scenario (box size and pose,
// robot start, camera, odometry and lighting noise, faults) run closed loop
// Vision -> Cognition (the Pilot) -> Locomotion -> simulated
// OVirtualRobotComm in kinematic mode, and judged by eval::judge() from the
// simulator's ground truth: the true box and robot poses and MuJoCo's
// contacts between the robot and the box, never from the Pilot's belief.
//
//   eval::SuiteOptions o;  o.kind = eval::WorldKind::kSim;
//   o.runner = simdemo::simTrialRunner(simdemo::SimEvalOptions());
//   o.world_name = simdemo::simWorldName(opts);
//
// Faults (suite "faults", every trial 20 % camera frame drops and one of):
// the box nudged a few seconds into the approach, the camera occluded for
// 3-9 s, the body slipping without the odometry knowing, the box taken away.
#pragma once

#include <cstdio>
#include <string>

#include "tools/eval/eval.h"
#include "tools/sim/scenario.h"

namespace hakobu::simdemo {

struct SimEvalOptions {
  bool shadows = false;       // the sun casts shadows (about twice the render cost)
  double supersample = 1.25;  // render resolution relative to 208x160
  bool legged = false;        // the simulator's legged mode (when it exists)
  double walk_noise = 1.0;    // multiplies each trial's walk-error scale (0: odometry exact; for diagnosis)
  // Floor landmarks: a grid of orange tape lines on the floor (500 mm apart,
  // 40 mm wide) that the robot is given as its LANDMARK.CFG map.
  bool landmarks = false;
  bool render = true;         // false: no camera frames (Vision sees nothing; for tests of the harness)
  std::string log_path;       // empty: no log; else the trial's log (for `hakobu replay`)
  int log_frames_every = 3;   // camera frames kept in the log
  std::FILE* trace = nullptr; // not null: a line per Pilot change and per second (truth, model)
};

// The scenario a trial runs (also what --log records); throws on a spec the
// simulator refuses.
std::string trialScenarioJson(const eval::TrialSpec& spec, const SimEvalOptions& o);
sim::Scenario trialScenario(const eval::TrialSpec& spec, const SimEvalOptions& o);
// Runs one trial; throws std::runtime_error on a configuration error (not
// on a failed trial).
eval::TrialResult runSimTrial(const eval::TrialSpec& spec, bool record_path, const SimEvalOptions& o);
eval::TrialRunner simTrialRunner(const SimEvalOptions& o);
std::string simWorldName(const SimEvalOptions& o);
// The eval's floor landmark grid (world frame).
std::vector<sim::FloorTape> landmarkGrid();
// Does this build's simulator have a legged mode?  (False + why when not.)
bool simHasLeggedMode(std::string* why);

}  // namespace hakobu::simdemo
