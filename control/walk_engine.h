// The walk engine: a parametric trot for the ERS-7.
//
// Every 8 ms motion frame step() turns the commanded body velocity into the
// twelve leg joint angles for that frame:
//
//   velocity command --(envelope clip, watchdog, slew)--> executed velocity
//     --> per-leg paw locus in the body frame (diagonal pairs LF+RR and
//         RF+LR half a cycle apart; stance: the paw moves with the ground,
//         swing: a half-ellipse or a rounded rectangle to the next touchdown)
//     --> leg IK (control/leg_kinematics.h) seeded with the last angles
//     --> joint limits, joint speed limits --> joint angles
//
// Contract:
//   - Smooth: the executed velocity is slewed at accel limits; the paw path
//     is continuous whatever the command does (stance integrates the ground
//     motion, swing blends from the lift-off point to the touchdown point);
//     the step height shrinks with the step length, so starting and
//     stopping need no special case.  From any start posture (reset()) the
//     joints reach the stance at their speed limits.
//   - Limits: commands outside the velocity envelope are scaled into it and
//     counted; joint angles are always within the joint limits and each
//     joint moves at most its speed limit (times speed_margin) per frame;
//     anything that had to be clipped is counted, never executed raw.
//   - Emergency stop: from the next frame on the joints hold still and the
//     executed velocity is zero, until release().
//   - Watchdog: no setCommand() for watchdog_us stops the walk (counted).
//   - Robot-side: no heap, fixed work per frame.
#pragma once

#include <cstdint>

#include <Eigen/Core>

#include "control/leg_kinematics.h"
#include "control/walk_velocity.h"
#include "hal/ers7/robot.h"

namespace hakobu::control {

struct WalkParams {
  enum Locus : std::uint8_t { kHalfEllipse = 0, kRectangle = 1 };
  // Stance: the left paws' neutral points in the body frame (right: y negated).
  // The body pitches nose-down by atan((rear - front height) / length) so
  // the head camera looks over the paws at the floor ahead.
  // The paws' midpoint in x (19.5 mm) is over the centre of mass (the head
  // and chest put it 19.5 mm ahead of the body origin in the simulator's
  // model, tools/sim/legged.h; ERS7.md gives only the total mass), so the
  // diagonal pair a trot stands on carries the body without tipping it onto
  // a swinging paw; the long base (151 mm) and the low swing (6 mm) keep the
  // rocking that is left from catching the floor.  The paws stand 85 mm out
  // so that a front paw swept inward by a turn reversing mid-stance stays
  // within the elevator's -10 deg (at 80 mm a 60 s full-envelope random
  // walk hit it).  Measured in the simulator's legged mode (hakobu walk
  // measure --legged): the paws at 70/-60, 80 mm out with a 10 mm swing
  // reached 38-88 % of the commanded speeds and turned at 0.5 rad/s when
  // told to walk straight; this stance reaches 81-112 % (24 of 24 grid
  // commands within 20 %, no turn when walking straight).
  double front_x_mm = 95.0, rear_x_mm = -56.0;
  double paw_y_mm = 85.0;
  // The heights put the body origin 112.6 mm up and pitch it 2.2 deg nose
  // down, as the stance before (paws 70/-60 at 110/115 mm): the camera
  // stands where it stood, so what it sees standing is unchanged.
  double front_height_mm = 109.05, rear_height_mm = 114.85;   // shoulder/hip above the paw
  double period_s = 0.55;          // one gait cycle (s)
  double duty = 0.5;               // fraction of the cycle a paw is on the ground
  double lift_mm = 6.0;            // swing height for a full-length step (mm)
  double full_lift_travel_mm = 12.0;   // steps shorter than this lift proportionally less (mm)
  Locus locus = kHalfEllipse;
  double accel_mm_s2 = 400.0;      // executed-velocity slew (mm/s^2)
  double accel_rad_s2 = 6.0;       // (rad/s^2)
  // Envelope: each stance paw's speed relative to the body stays inside the
  // ellipse with these semi-axes (forward-backward, sideways; mm/s).  The
  // legs reach less far sideways (the elevator's -10 deg limit).  With the
  // front paws 95 mm ahead a turn moves them mostly sideways: 1.8 rad/s
  // would need 171 mm/s; 165 keeps the swing inside the joint speed limits
  // (test_walk_engine's sweep) and lets the walk turn at ~1.5 rad/s.
  double max_paw_speed_x_mm_s = 220.0;
  double max_paw_speed_y_mm_s = 165.0;
  double rectangle_speed_factor = 0.7; // the rectangle locus carries faster: smaller envelope
  double rectangle_lift_factor = 0.6;  // and rises steeper: lower lift
  double max_stroke_mm = 80.0;     // a paw never strays further than this/2 from neutral (mm)
  double speed_margin = 0.95;      // joints move at most this fraction of their speed limit
  std::uint32_t watchdog_us = 250000;  // stop when no command for this long (0: off)
};

struct WalkCounters {
  std::uint32_t clipped_commands = 0;   // velocity commands scaled into the envelope
  std::uint32_t clipped_strokes = 0;    // paw targets pulled back into the stroke limit
  std::uint32_t ik_failures = 0;        // paw targets IK could not reach exactly
  std::uint32_t clipped_joints = 0;     // joint values clamped to limits
  std::uint32_t rate_limited = 0;       // joint moves slowed to the speed limit
  std::uint32_t watchdog_stops = 0;     // walks stopped by the watchdog
};

class WalkEngine {
 public:
  static constexpr double kFrameS = ers7::kMotionFramePeriodUs * 1e-6;

  explicit WalkEngine(const WalkParams& params = WalkParams{});

  // Starts from measured joint angles (ers7::Joint order, rad); the legs
  // move to the stance at their speed limits.  Without a call: the stance.
  void reset(const double joints_rad[ers7::kNumJoints]);
  // The body velocity to walk; clipped into the envelope.  now_us feeds the watchdog.
  void setCommand(const WalkVelocity& v, std::uint64_t now_us);
  void emergencyStop();
  void release();
  // One motion frame at time now_us: writes the 12 leg joints of
  // joints_rad (ers7::Joint order); head joints are left untouched.
  void step(std::uint64_t now_us, double joints_rad[ers7::kNumJoints]);

  // The velocity the legs executed in the last frame (zero when standing
  // or stopped): what odometry integrates.
  const WalkVelocity& executed() const { return executed_; }
  const WalkVelocity& target() const { return target_; }
  bool walking() const { return walking_; }
  bool stopped() const { return estop_; }
  const WalkCounters& counters() const { return counters_; }
  const WalkParams& params() const { return p_; }
  double phase() const { return phase_; }

  // The velocity command scaled into the envelope (what setCommand keeps).
  WalkVelocity clipToEnvelope(const WalkVelocity& v, bool* clipped) const;
  // For WaypointExecutor::setEnvelope(&WalkEngine::envelope, &engine).
  static WalkVelocity envelope(const void* engine, const WalkVelocity& v) {
    bool clipped = false;
    return static_cast<const WalkEngine*>(engine)->clipToEnvelope(v, &clipped);
  }
  // The stance (neutral) paw point of a leg in the body frame.
  Eigen::Vector3d neutral(ers7::Leg leg) const;
  // The paw target of the last frame in the body frame (before IK).
  const Eigen::Vector3d& pawTarget(ers7::Leg leg) const { return legs_[leg].target; }
  // Joint angles of the stance.
  const LegAngles& stanceAngles(ers7::Leg leg) const { return stance_[leg]; }

 private:
  struct LegState {
    Eigen::Vector2d offset{0, 0};     // paw xy relative to neutral (mm)
    Eigen::Vector2d liftoff{0, 0};    // offset when the swing began
    double swing_from = 0;            // swing progress at lift-off (0, or 0.5 for a walk's first swing)
    bool swing = false;
    double lift = 0;                  // current height above the stance (mm)
    Eigen::Vector3d target{0, 0, 0};
  };
  double legPhase(ers7::Leg leg) const;
  Eigen::Vector2d groundVelocity(ers7::Leg leg, const Eigen::Vector2d& offset) const;
  Eigen::Vector2d groundVelocityAt(ers7::Leg leg, const WalkVelocity& v) const;

  WalkParams p_;
  LegAngles stance_[ers7::kNumLegs];
  LegState legs_[ers7::kNumLegs];
  double out_[ers7::kNumJoints] = {};   // last joint output
  WalkVelocity target_, current_, executed_;
  std::uint64_t last_command_us_ = 0;
  bool have_command_ = false;
  double phase_ = 0;
  bool walking_ = false;
  bool estop_ = false;
  WalkCounters counters_;
};

}  // namespace hakobu::control
