// The waypoint executor: walks a queue of waypoints on odometry feedback.
//
// Each 8 ms motion frame the caller passes the current odometry pose (the
// egocentric frame's pose in the odometry frame) and gets back the body
// velocity to walk for that frame.  The same class runs in the locomotion
// object on the robot and moves the body in the simulator's kinematic mode.
//
//   WaypointExecutor ex(ExecutorLimits{});
//   ex.apply(queue_msg, odom_pose);             // append / replace / abort / stop
//   WalkVelocity v = ex.step(odom_pose, 0.008); // every motion frame
//   ex.fillStatus(&status_msg, now_us);
//
// Queue semantics (msg::WaypointQueue::Mode):
//   kAppend        adds to the end; starts walking if idle, done or aborted.
//   kReplace       drops everything queued (the current waypoint too) and
//                  walks the new list from the current pose; the velocity
//                  stays continuous (acceleration limits still apply).
//   kAbort         drops everything, decelerates to a stand at the limits.
//   kEmergencyStop drops everything, velocity zero at the next frame;
//                  stays stopped until a kReplace or kAppend arrives.
// A message with a bad kind, count or number is refused whole (apply()
// returns false, counted in rejected()).  Speeds above the limits are
// clipped to them and counted in clipped().
//
// Waypoint kinds (msg::Waypoint::Kind), goals fixed when a waypoint starts:
//   kEgocentric  (x, y, theta) relative to the pose at its start; theta is
//                the total turn, so |theta| > pi turns the long way.
//   kAbsolute    pose (x, y, theta) in the odometry frame; hold_heading 1
//                keeps the start heading while translating, then turns.
//   kTurn        turn by theta in place (position held).
//   kSidestep    move sideways by y, heading held.
//   kArc         drive along a circle of radius arc_radius_mm (positive:
//                centre on the left) until the heading has changed by
//                theta; r*theta > 0 drives forward, < 0 backward; r = 0 is a
//                turn in place.
// Translation is holonomic (the walk strafes); the heading is corrected
// every frame toward the waypoint's heading profile.
#pragma once

#include <cstddef>
#include <cstdint>

#include "control/pose2d.h"
#include "control/walk_velocity.h"
#include "firmware/msg/WaypointQueue.h"
#include "firmware/msg/WaypointStatus.h"
#include "hal/ers7/robot.h"

namespace hakobu::control {

struct ExecutorLimits {
  double max_vx_mm_s = ers7::kMaxForwardMmS;     // |forward| (mm/s)
  double max_vy_mm_s = ers7::kMaxSidewaysMmS;    // |sideways| (mm/s)
  double max_omega_rad_s = ers7::kMaxTurnRadS;   // |turn| (rad/s)
  double accel_mm_s2 = 400.0;                    // translation accel and decel, per axis (mm/s^2)
  double accel_rad_s2 = 4.0;                     // turn accel and decel (rad/s^2)
  double position_tolerance_mm = 8.0;            // a waypoint is reached within this
  double heading_tolerance_rad = 0.04;           // and this
  double position_gain_per_s = 3.0;              // speed = gain * distance near the goal (1/s)
  double heading_gain_per_s = 3.0;               // turn rate = gain * heading error (1/s)
  double turn_weight_mm_per_rad = 100.0;         // progress: 1 rad of turning counts as this
};

class WaypointExecutor {
 public:
  static constexpr std::size_t kCapacity = 2 * msg::WaypointQueue::kMaxWaypoints;

  explicit WaypointExecutor(const ExecutorLimits& limits = ExecutorLimits{});

  // An extra, convex velocity envelope the walk imposes (e.g. WalkEngine's:
  // fast forward and fast turning together exceed the legs' reach).  The
  // executor scales its wish into it before the acceleration limits, so the
  // walk never has to clip what the executor sends.  fn(ctx, v) returns v
  // scaled into the envelope; nullptr: none.
  using EnvelopeFn = WalkVelocity (*)(const void* ctx, const WalkVelocity& v);
  void setEnvelope(EnvelopeFn fn, const void* ctx) {
    envelope_ = fn;
    envelope_ctx_ = ctx;
  }

  // Applies a queue message at the current pose; false when refused.
  bool apply(const msg::WaypointQueue& q, const Pose2D& now);
  // One motion frame of dt_s seconds: the velocity to walk.
  WalkVelocity step(const Pose2D& now, double dt_s);

  // Immediate halt, as an emergency stop message would do.
  void emergencyStop();

  msg::WaypointStatus::State state() const { return state_; }
  std::uint32_t queueId() const { return queue_id_; }
  std::size_t remaining() const { return count_ + (active_ ? 1 : 0); }
  std::size_t currentIndex() const { return current_index_; }
  double progress() const { return progress_; }       // of the current waypoint, 0..1
  std::uint32_t completed() const { return completed_; }
  std::uint32_t clipped() const { return clipped_; }
  std::uint32_t rejected() const { return rejected_; }
  const WalkVelocity& velocity() const { return cmd_; }   // last commanded
  // The goal pose of the current waypoint in the odometry frame.
  const Pose2D& goal() const { return goal_; }
  const ExecutorLimits& limits() const { return limits_; }

  void fillStatus(msg::WaypointStatus* out, std::uint64_t timestamp_us) const;

 private:
  bool valid(const msg::Waypoint& w) const;
  void clearPlan();
  void activate(const Pose2D& now);
  WalkVelocity track(const Pose2D& now, bool* reached);
  WalkVelocity pointControl(const Pose2D& now, const Eigen::Vector2d& target, double heading_error,
                            double speed, double turn_speed) const;
  double profile(double remaining, double max_speed, double accel, double gain) const;
  WalkVelocity limit(const WalkVelocity& want, double dt_s) const;

  ExecutorLimits limits_;
  EnvelopeFn envelope_ = nullptr;
  const void* envelope_ctx_ = nullptr;
  msg::Waypoint plan_[kCapacity];
  std::size_t head_ = 0, count_ = 0;        // ring buffer of waiting waypoints

  bool active_ = false;
  msg::Waypoint wp_{};                      // the current waypoint (speeds clipped)
  Pose2D start_, goal_;
  double turned_ = 0.0;                     // heading change since the start (rad, unwrapped)
  double last_theta_ = 0.0;
  double arc_swept_ = 0.0;                  // kArc: angle swept around the centre (rad)
  double arc_last_bearing_ = 0.0;
  Eigen::Vector2d arc_centre_{0, 0};
  bool translation_done_ = false;           // kAbsolute with hold_heading
  double metric0_ = 0.0;                    // initial distance-to-go for progress

  msg::WaypointStatus::State state_ = msg::WaypointStatus::kIdle;
  std::uint32_t queue_id_ = 0;
  std::size_t current_index_ = 0;
  double progress_ = 0.0;
  std::uint32_t completed_ = 0, clipped_ = 0, rejected_ = 0;
  WalkVelocity cmd_;
};

}  // namespace hakobu::control
