// The plan-level world: a 2-D stand-in for the simulator in which the Pilot
// runs closed-loop, fast enough for unit tests and hundreds of evaluation
// trials.  Host only.  It is NOT the MuJoCo simulator: no legs, no camera,
// no vision.  What it models:
//   - a waypoint executor that walks the queue with speed limits, its
//     odometry integrating the commanded motion and the true body moving by
//     that motion perturbed by a per-trial scale/turn bias and noise;
//   - the box as a rectangle on a floor with Coulomb friction, pushed by the
//     robot's chest (quasi-static, ellipsoidal limit surface with a per-trial
//     pressure distribution unknown to the Pilot, friction-bias rotation);
//     any overlap of the robot footprint and the box counts as a contact;
//   - a synthetic "observed model": the box pose as cognition would report
//     it in the odometry frame, every 250 ms while the box is in the head's
//     field of regard, with noise that grows with distance;
//   - faults: dropped views, the box nudged, occlusion, odometry slips, an
//     immovable box, the box removed.
#pragma once

#include <cstdint>
#include <random>

#include "control/pilot_geometry.h"
#include "firmware/msg/Odometry.h"
#include "firmware/msg/TargetModel.h"
#include "firmware/msg/WaypointQueue.h"
#include "firmware/msg/WaypointStatus.h"

namespace hakobu::eval {

using control::pilot::Box;
using control::pilot::Pose;

struct WorldConfig {
  Box box;                          // true box at the start
  double box_height_mm = 100.0;
  Pose robot;                       // true robot pose at the start (odometry starts equal)
  // Locomotion error (per trial biases and per-mm noise).
  double odo_scale_error = 0.0;     // true/commanded translation - 1
  double odo_turn_error = 0.0;      // true/commanded rotation - 1
  // True heading drift per mm walked forward, signed: walking back turns it
  // back, as the simulator's walk error (a gain on the commanded speeds,
  // tools/sim/walk_model.h) does.
  double odo_drift_rad_per_mm = 0.0;
  double odo_noise_mm_per_sqrt_mm = 0.3;
  double odo_noise_rad_per_sqrt_mm = 0.0006;
  // Observation noise.
  double obs_sigma_mm = 4.0;        // at 0 mm, plus obs_sigma_per_m per metre
  double obs_sigma_per_m = 6.0;
  double obs_sigma_rad = 0.015;
  double obs_size_bias_mm = 0.0;    // length/width error of the model
  // Box response to pushing.
  double push_c_scale = 1.0;        // true limit-surface ratio / uniform-pressure value
  double push_rot_bias_rad_per_mm = 0.0;
  double push_rot_noise_rad_per_sqrt_mm = 0.0015;
  double push_slip = 0.0;           // fraction of the pusher's travel lost at the contact
  // Faults.
  double frame_drop = 0.0;          // probability a view is dropped
  double nudge_at_s = -1.0;         // box moved by nudge at this time (s), <0 never
  Pose nudge;                       // (box frame) displacement
  double occlusion_from_s = -1.0, occlusion_to_s = -1.0;
  double slip_at_s = -1.0;          // true body jumps by slip, odometry does not
  Pose slip;
  bool box_stuck = false;           // the box does not move
  double box_removed_at_s = -1.0;   // the box disappears from view
  std::uint64_t seed = 1;
};

class PlanWorld {
 public:
  explicit PlanWorld(const WorldConfig& c);

  // Advance by dt (s); now_us is the time at the end of the step.
  void step(std::uint64_t now_us, double dt_s);
  // A queue from the Pilot (kReplace, kAppend, kAbort, kEmergencyStop).
  void command(const msg::WaypointQueue& q);
  // Nudges and odometry slips happen only while allowed (the evaluation
  // allows them while the robot approaches: "the box nudged mid-approach").
  void allowFaults(bool allowed) { faults_allowed_ = allowed; }

  msg::Odometry odometry() const;
  msg::WaypointStatus status() const;
  // A view of the box produced during the last step, if any.
  bool view(msg::TargetModel* out) const;

  const Box& trueBox() const { return box_; }
  const Pose& trueRobot() const { return robot_; }
  const Pose& odomRobot() const { return odo_; }
  bool touching() const { return touching_; }   // footprint overlaps the box now
  bool chestContact() const { return chest_contact_; }
  double time_s() const { return time_s_; }

 private:
  void advanceExecutor(double dt_s);
  void moveBody(const Pose& commanded);
  void resolveContact(const Pose& before);
  void maybeView(std::uint64_t now_us);

  WorldConfig cfg_;
  std::mt19937_64 rng_;
  Box box_;
  Pose robot_, odo_;
  double distance_mm_ = 0.0;
  double time_s_ = 0.0;
  bool touching_ = false, chest_contact_ = false;
  bool nudged_ = false, slipped_ = false, faults_allowed_ = true;

  msg::WaypointQueue queue_{};
  std::uint32_t index_ = 0;
  bool running_ = false, wp_started_ = false;
  Pose wp_target_;
  std::uint32_t completed_ = 0;
  std::uint8_t last_state_ = msg::WaypointStatus::kIdle;

  double next_view_s_ = 0.0;
  bool have_view_ = false;
  msg::TargetModel view_{};
  std::uint32_t views_ = 0;
};

}  // namespace hakobu::eval
