// The Locomotion object: walks the Pilot's waypoint queues, drives the head,
// reports odometry.
//
//   subject   Effector  EffectorCommand (OVirtualRobotComm)  kReject; sent when the
//                       robot comm asserts ready (OPEN-R's ReadyEffector)
//   subject   Odometry  Odometry        (Cognition)          every 4 motion frames (32 ms)
//   subject   Status    WaypointStatus  (Cognition)          on every change, else every 128 ms
//   observes  Sensor    SensorFrame     (OVirtualRobotComm)  newest wins, depth 2
//   observes  Waypoints WaypointQueue   (Cognition)          reject, depth 4
//   observes  Head      HeadCommand     (Cognition)          reject, depth 4
//
// Per effector message (frames_per_message 8 ms frames): for each frame the
// waypoint executor turns the odometry pose into a body velocity, the walk
// engine into leg joints, the head motion into head joints; dead reckoning
// integrates what the legs executed.  Nothing is sent before the first
// sensor frame has told where the joints are (the legs then move from
// there to the stance at their speed limits).
//
// Safety: WaypointQueue kEmergencyStop freezes the joints from the next
// frame generated; any later queue releases it.  Frames already handed to
// the robot comm still play (OPEN-R has no way to take back a command
// vector it holds), so at most frames_per_message * messages_in_flight
// frames move after a stop.  The defaults, one-frame messages with one in
// flight, keep that to the one motion frame the robot comm holds: all
// motion halts within one motion frame (test: EmergencyStopLatency*).
// Several-frame messages (fewer messages, more slack against a late
// ReadyEffector on the robot) are a configuration away, at that latency.  A plan left without a new WaypointQueue for plan_watchdog_us is
// aborted (counted).  Clipped commands are counted in WaypointStatus.clipped.
#pragma once

#include <cstdint>

#include "control/head_motion.h"
#include "control/odometry.h"
#include "control/walk_calibration.h"
#include "control/walk_engine.h"
#include "control/waypoint_executor.h"
#include "firmware/msg/EffectorCommand.h"
#include "firmware/msg/HeadCommand.h"
#include "firmware/msg/Odometry.h"
#include "firmware/msg/SensorFrame.h"
#include "firmware/msg/WaypointQueue.h"
#include "firmware/msg/WaypointStatus.h"
#include "hal/object.h"

namespace hakobu::locomotion {

struct LocomotionConfig {
  // Frames played after an emergency stop: up to frames_per_message * messages_in_flight.
  std::uint32_t frames_per_message = 1;        // 8 ms frames per EffectorCommand (1..16)
  std::uint32_t messages_in_flight = 1;        // effector messages sent ahead of the one playing
  std::uint64_t plan_watchdog_us = 10000000;   // abort a plan with no new queue for this long (0: off)
  control::ExecutorLimits limits;
  control::WalkParams walk;
  control::HeadMotionParams head;
};

struct LocomotionCounters {
  std::uint32_t effector_sent = 0;
  std::uint32_t effector_refused = 0;     // the robot comm refused a message (kept for the next ready)
  std::uint32_t status_refused = 0;
  std::uint32_t odometry_refused = 0;
  std::uint32_t queues_refused = 0;       // WaypointQueues the executor refused
  std::uint32_t head_refused = 0;
  std::uint32_t plan_watchdog_aborts = 0;
  std::uint32_t emergency_stops = 0;
};

class LocomotionObject : public hal::Object {
 public:
  static constexpr const char* kName = "Locomotion";
  explicit LocomotionObject(const LocomotionConfig& config = LocomotionConfig{});

  // A walk calibration: odometry uses it; with compensate, the walk is
  // commanded so that it achieves what the executor asks.
  void setCalibration(const control::WalkCalibration& cal, bool compensate);
  const control::WalkCalibration& calibration() const { return calibration_; }
  bool compensating() const { return compensate_; }

  // Defined here, not in the .cpp: the class then has no key function, so
  // code built with RTTI (the tests under UBSan) gets its typeinfo too.
  void doStart() override { start(); }

  const control::WaypointExecutor& executor() const { return executor_; }
  const control::WalkEngine& walk() const { return walk_; }
  const control::HeadMotion& head() const { return head_; }
  const control::DeadReckoning& odometry() const { return odometry_; }
  const LocomotionCounters& counters() const { return counters_; }
  std::uint32_t framesGenerated() const { return frame_; }

 private:
  static control::WalkVelocity envelope(const void* self, const control::WalkVelocity& v);
  void start();
  void onEffectorReady();
  void onSensor(const msg::SensorFrame& m);
  void onWaypoints(const msg::WaypointQueue& q);
  void onHead(const msg::HeadCommand& c);
  void pump();
  void generate(msg::EffectorCommand* out);
  void publishStatus(bool force);
  std::uint32_t clippedTotal() const;

  // Ports, in stub.cfg order.
  hal::Subject<msg::EffectorCommand> effector_{this, "Effector", &LocomotionObject::onEffectorReady};
  hal::Subject<msg::Odometry> odometry_out_{this, "Odometry"};
  hal::Subject<msg::WaypointStatus> status_{this, "Status"};
  hal::Observer<msg::SensorFrame> sensor_{this, "Sensor", &LocomotionObject::onSensor,
                                          hal::Overflow::kNewestWins, 2};
  hal::Observer<msg::WaypointQueue> waypoints_{this, "Waypoints", &LocomotionObject::onWaypoints,
                                               hal::Overflow::kReject, 4};
  hal::Observer<msg::HeadCommand> head_in_{this, "Head", &LocomotionObject::onHead, hal::Overflow::kReject, 4};

  LocomotionConfig config_;
  control::WaypointExecutor executor_;
  control::WalkEngine walk_;
  control::HeadMotion head_;
  control::DeadReckoning odometry_;
  control::WalkCalibration calibration_;
  bool compensate_ = false;

  double joints_[ers7::kNumJoints] = {};
  double last_sent_[ers7::kNumJoints] = {};   // last frame the robot comm accepted (rad)
  bool have_posture_ = false;
  std::uint32_t credits_ = 0;           // effector messages the robot comm can take now
  std::uint32_t frame_ = 0;             // next motion frame number
  std::uint64_t t0_us_ = 0;             // time of frame 0
  std::uint64_t last_plan_us_ = 0;
  msg::EffectorCommand pending_{};      // built, not yet accepted
  bool have_pending_ = false;
  msg::WaypointStatus last_status_{};
  std::uint32_t frames_since_status_ = 0;
  std::uint32_t frames_since_odometry_ = 0;
  LocomotionCounters counters_;
};

}  // namespace hakobu::locomotion
