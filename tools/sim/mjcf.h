// The MuJoCo model of the world, generated from hal/ers7/robot.h and a
// WorldSpec.  MuJoCo works in metres; everything else in hakobu in mm.
//
// Bodies and joints the simulator looks up by name:
//   torso (free joint "torso_kinematic" set every step in kinematic mode,
//   free joint "torso_free" in legged mode),
//   joints named as ers7::kJoints[j].name, camera "head_cam" (MuJoCo
//   convention: looks along its -z, x image right, y image up),
//   box with free joint "box_free", lights "sun".
// Collision groups: floor contype 1 / conaffinity 1; box 1 / 3; robot
// 2 / 0 in kinematic mode (touches the box only), 2 / 1 in legged mode.
#pragma once

#include <string>

#include "tools/sim/world_spec.h"

namespace hakobu::sim {

// Physics step (s): 4 steps per 8 ms motion frame.
constexpr double kPhysicsStepS = 0.002;

// Kinematic mode: the armature (kg, kg m^2) of every robot degree of
// freedom, so large that a box's contact cannot change the robot's velocity
// within a step: the robot moves the box as its commanded motion says.
constexpr double kKinematicArmature = 1000.0;

// Where the occluder (a mocap body "occluder") waits, below the floor (m).
constexpr double kOccluderParkedZ = -3.0;
// The tape on the box top: 0.3 mm thick (real tape ~0.1 mm), so the lines'
// surface is within 0.3 mm of the box height a spec names.  The width-wise
// line lies on top where it crosses the others, raised by kSideTapeRaiseMm.
constexpr double kTapeThicknessMm = 0.3;
constexpr double kSideTapeRaiseMm = 0.05;

std::string makeMjcf(const WorldSpec& spec);

}  // namespace hakobu::sim
