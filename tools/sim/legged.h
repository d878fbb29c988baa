// Legged mode of the simulator (host only): the ERS-7 is a free body that
// stands on its four paws through real contacts, and its fifteen joints are
// driven by MuJoCo position servos whose targets are the joint angles of the
// effector commands (the walk engine's output).  Nothing moves the body but
// the legs pushing on the floor.
//
// Physical parameters (LeggedParams), and why:
//   - Mass 1.6 kg (robot.h kMassKg): trunk with battery and board 0.78 kg,
//     head and neck 0.22 kg, each leg 0.13 kg (rotator housing 0.02, thigh
//     with its two servos 0.07, shin 0.04), shoulders 4 x 0.01.  Each link's
//     centre of mass is the middle of its segment; inertias those of slender
//     rods of the segment's length.
//   - Servo: kp 20 N m/rad.  In a trot two legs carry the 16 N weight: about
//     0.4 N m on an elevator or knee, so the joint gives ~1 degree (the
//     ERS-7's geared servos hold a stance within a degree or two).  Armature
//     0.003 kg m^2: a small motor rotor (~1e-7 kg m^2) seen through a gear
//     ratio of about 170.  Joint damping 0.45 N m s/rad: about critical for
//     kp and the armature (2 sqrt(kp I) = 0.49), so a joint settles in
//     ~30 ms without overshoot; the 0.55 s gait cycle is well below that
//     bandwidth.  Torque limit 1.5 N m (a stalled ERS-7 leg servo).
//   - Paws: rubber balls, radius 14 mm, friction 1.0 against the floor
//     (rubber on carpet); the ball sits where the leg chain ends (robot.h:
//     the point where the paw touches the floor) raised by its radius along
//     the shin, so that the standing paw touches the floor at the chain end.
//   - Time step 2 ms (mjcf.h kPhysicsStepS), 4 steps per 8 ms motion frame:
//     the servo's natural period (~80 ms) and the default contact time
//     constant (20 ms) are both many steps long.
//
// Fall: the body's roll or pitch beyond kFallTiltRad, the body origin lower
// than kFallHeightMm above the floor, or any robot geom that is not a paw
// touching the floor.
#pragma once

#include <string>

#include <Eigen/Geometry>

#include "hal/ers7/robot.h"
#include "tools/sim/world.h"

namespace hakobu::sim {

struct LeggedParams {
  static constexpr double kServoKpNmPerRad = 20.0;
  static constexpr double kJointDamping = 0.45;     // N m s/rad
  static constexpr double kJointArmature = 0.003;   // kg m^2
  static constexpr double kServoTorqueNm = 1.5;
  static constexpr double kPawRadiusMm = 14.0;
  static constexpr double kPawFriction = 1.0;
  static constexpr double kImpRatio = 10.0;
  static constexpr int kNoSlipIterations = 0;
  static constexpr double kTrunkMassKg = 0.78;
  static constexpr double kChestMassKg = 0.04;
};

constexpr double kFallTiltRad = 0.6;     // ~34 degrees of roll or pitch
constexpr double kFallHeightMm = 45.0;   // body origin above the floor

// Extra <option> attributes of legged mode (friction cone impedance).
std::string leggedOptionAttributes();
// Mass (kg) of the link a joint moves (legged mode); the head's nod link
// carries the head.
double leggedLinkMassKg(int joint);
// The <actuator> block: one position servo per joint (ers7::kJoints order),
// named as the joint, control range the joint range.
std::string leggedActuatorsMjcf();

class LeggedBody {
 public:
  explicit LeggedBody(World& world);   // throws if the world is not legged

  // Stands the body at `ego` with these joint angles, the paws on the floor,
  // at rest, servos holding them.
  void place(const PlanePose& ego, const double joints_rad[ers7::kNumJoints]);
  // Servo targets (rad, ers7::Joint order), clamped into the joint ranges.
  void command(const double joints_rad[ers7::kNumJoints]);
  // Moves the free body by (dx, dy) mm in its own heading frame and turns
  // it by dtheta (faults: "odometry_slip").
  void slide(double dx_mm, double dy_mm, double dtheta_rad);
  // The joint angles now (rad).
  void read(double joints_rad[ers7::kNumJoints]) const;

  // The egocentric origin (body origin dropped onto the floor) and heading.
  PlanePose egoPose() const;
  double heightMm() const;     // body origin above the floor
  double pitchRad() const;     // nose up positive
  double rollRad() const;      // left side up positive
  Eigen::Isometry3d bodyInWorld() const;   // mm
  // Gravity as the body's accelerometer reads it (mm/s^2, body frame;
  // standing level: (0, 0, -9810)).
  Eigen::Vector3d gravityInBody() const;
  // The robot's centre of mass in the body frame (mm) and its total mass (kg).
  Eigen::Vector3d centreOfMassInBody() const;
  double massKg() const;
  // Robot geoms other than the paws touching the floor now (count).
  int nonPawFloorContacts() const;
  // Paws touching the floor now (bit per ers7::Leg).
  unsigned pawContacts() const;
  // Names of the non-paw robot geoms touching the floor now (diagnostics).
  std::string nonPawFloorGeoms() const;
  // True when fallen (see above); why says which test failed.
  bool fallen(std::string* why = nullptr) const;

 private:
  World& w_;
  int torso_qpos_ = -1, torso_qvel_ = -1, torso_body_ = -1, floor_ = -1;
  // The robot geom of contact i when it is a non-paw robot geom on the floor, else -1.
  int nonPawFloorGeom(int contact) const;
  int paw_geom_[ers7::kNumLegs] = {-1, -1, -1, -1};
  int act_[ers7::kNumJoints] = {};
  int qpos_[ers7::kNumJoints] = {};
  int qvel_[ers7::kNumJoints] = {};
  int robot_body_min_ = 0, robot_body_max_ = 0;
};

}  // namespace hakobu::sim
