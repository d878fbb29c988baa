// One simulated run: the MuJoCo world, the head camera, the simulated
// OVirtualRobotComm and whatever hakobu objects the caller adds, wired by
// CONNECT.CFG and driven by the host runtime's deterministic loop with the
// robot's timing:
//
//   every 8 ms      one motion frame: an effector frame is played (joints),
//                   the body moves (kinematic mode: the commanded walk
//                   velocity through the fitted walk response; legged mode,
//                   options.legged or the scenario's "locomotion": "legged":
//                   the joints are servo targets and the legs walk the free
//                   body on the floor, see legged.h), 4 physics steps
//   every 32 ms     a SensorFrame with the 4 joint samples since the last one
//   every 33.367 ms a CameraFrame rendered from the head camera (unless
//                   rendering is off or a fault drops it), and a GroundTruth
//
// Closed loop (what `hakobu sim` and the Pilot's evaluation do):
//
//   sim::Simulation s(scenario, options);
//   VisionObject vision; CognitionObject cognition; LocomotionObject loco;
//   s.add(vision); s.add(cognition); s.add(loco);
//   s.setWalkSource([&] { return loco.walk().executed(); });   // kinematic mode
//   s.wire("MS/OPEN-R/MW/CONF/CONNECT.CFG");   // throws naming FILE:LINE
//   s.start();
//   s.sendRequest(scenario.request);          // through the scripted console
//   while (s.timeS() < scenario.duration_s && !s.requestDone()) s.advance(0.1);
//   s.finish();
//
// Everything sent between objects, the camera frames and the ground truth go
// to the log when options.log_path is set.
#pragma once

#include <cstdio>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "control/walk_velocity.h"
#include "firmware/log/GroundTruth.h"
#include "firmware/msg/PilotEvent.h"
#include "firmware/msg/PilotRequest.h"
#include "firmware/msg/TargetModel.h"
#include "firmware/msg/LineSet.h"
#include "hal/host/runtime.h"
#include "hal/host/sim_loop.h"
#include "tools/sim/camera.h"
#include "tools/sim/legged.h"
#include "tools/sim/robot_comm.h"
#include "tools/sim/scenario.h"
#include "tools/sim/walk_model.h"
#include "tools/sim/world.h"

namespace hakobu::log {
class LogWriter;
class Sink;
}

namespace hakobu::sim {

// The Text record that carries the scenario's target spec JSON in a log.
constexpr const char* kTargetSpecText = "target_spec ";

struct SimOptions {
  bool render = true;              // render camera frames (off: physics and timing only)
  bool realtime = false;           // pace the loop to the wall clock
  std::uint64_t seed = 1;
  std::string log_path;            // empty: no log
  int log_frames_every = 1;        // log every Nth camera frame (1: all)
  std::string walkcal_dir;         // empty: HAKOBU_SHARED_DATA/ers7/walkcal if present, else built-in
  double supersample = 1.25;       // render resolution relative to 208x160 (one sample per pixel)
  bool scripted_console = true;    // add an object named Console that sends the request
  bool legged = false;             // legged mode even if the scenario says kinematic (tools/sim/legged.h)
};

struct SimStats {
  std::uint64_t motion_frames = 0, camera_frames = 0, camera_dropped = 0, sensor_frames = 0;
  std::uint64_t contact_frames = 0;       // motion frames with robot-box contact
  double render_wall_s = 0, physics_wall_s = 0;
  std::uint64_t fallen_frames = 0;        // legged mode: motion frames ending fallen (legged.h)
  double first_fall_s = -1;               // when the body first fell (-1: never)
  std::string first_fall;                 // and why
};

// Stands in for the Console object when no person is connected: sends the
// scenario's PilotRequest, collects PilotEvents, TargetModels and LineSets.
class ScriptedConsole : public hal::Object {
 public:
  ScriptedConsole() : hal::Object("Console") {}
  bool send(const msg::PilotRequest& r) { return request_.send(r); }
  const std::vector<msg::PilotEvent>& events() const { return events_; }
  bool haveTarget() const { return have_target_; }
  const msg::TargetModel& lastTarget() const { return target_; }
  std::uint32_t lineSets() const { return line_sets_; }

 private:
  void onLines(const msg::LineSet&) { ++line_sets_; }
  void onTarget(const msg::TargetModel& t) { target_ = t; have_target_ = true; }
  void onEvent(const msg::PilotEvent& e) { events_.push_back(e); }
  hal::Subject<msg::PilotRequest> request_{this, "Request"};
  hal::Observer<msg::LineSet> lines_{this, "Lines", &ScriptedConsole::onLines, hal::Overflow::kNewestWins, 2};
  hal::Observer<msg::TargetModel> target_in_{this, "Target", &ScriptedConsole::onTarget, hal::Overflow::kNewestWins, 2};
  hal::Observer<msg::PilotEvent> event_{this, "Event", &ScriptedConsole::onEvent, hal::Overflow::kReject, 8};
  std::vector<msg::PilotEvent> events_;
  msg::TargetModel target_{};
  bool have_target_ = false;
  std::uint32_t line_sets_ = 0;
};

class Simulation {
 public:
  Simulation(const Scenario& scenario, const SimOptions& options);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  // Before wire(): the objects to run (not owned).
  void add(hal::Object& object);
  // Kinematic mode: the commanded walk velocity, asked every motion frame
  // (e.g. the locomotion object's walk().executed()).  Without one the
  // scenario's "drive" script moves the body.
  void setWalkSource(std::function<control::WalkVelocity()> source) { walk_source_ = std::move(source); }
  // Wires by CONNECT.CFG, skipping lines for objects not added; throws
  // std::runtime_error with FILE:LINE reasons.
  void wire(const std::string& connect_cfg_path);
  void start();
  bool sendRequest(const msg::PilotRequest& r);
  void advance(double seconds);
  void finish();   // stops the objects, closes the log

  double timeS() const;
  bool requestDone() const;   // an event for the last request arrived
  const ScriptedConsole* console() const { return console_.get(); }
  World& world() { return *world_; }
  const SimStats& stats() const { return stats_; }
  const SimRobotComm& robotComm() const { return comm_; }
  host::Runtime& runtime();
  host::SimLoop& loop() { return *loop_; }
  const WalkFit& walkFit() const { return walk_->fit(); }
  msg::GroundTruth truth() const;
  // Legged mode: the free body the servos drive (nullptr in kinematic mode).
  bool legged() const { return legged_ != nullptr; }
  const LeggedBody* leggedBody() const { return legged_.get(); }
  PlanePose trueRobotPose() const { return pose_; }
  const Scenario& scenario() const { return scenario_; }

 private:
  class RecordingRuntime;
  void motionFrame(std::uint64_t now_us);
  void leggedFrame(std::uint64_t now_us);
  void sensorFrame(std::uint64_t now_us);
  void cameraFrame(std::uint64_t now_us);
  void applyFault(const Fault& f);
  control::WalkVelocity scripted(double t_s) const;
  double uniform();

  Scenario scenario_;
  SimOptions options_;
  std::unique_ptr<World> world_;
  std::unique_ptr<Camera> camera_;
  std::unique_ptr<WalkModel> walk_;
  std::unique_ptr<LeggedBody> legged_;
  std::unique_ptr<RecordingRuntime> runtime_;
  std::unique_ptr<host::SimLoop> loop_;
  std::unique_ptr<ScriptedConsole> console_;
  SimRobotComm comm_;
  std::function<control::WalkVelocity()> walk_source_;
  std::FILE* log_file_ = nullptr;
  std::unique_ptr<log::Sink> sink_;
  std::unique_ptr<log::LogWriter> writer_;
  std::unique_ptr<msg::CameraFrame> frame_;
  PlanePose pose_;
  double joints_[ers7::kNumJoints] = {};     // commanded (legged: servo targets)
  double measured_[ers7::kNumJoints] = {};   // legged: what the joints reached
  std::int32_t samples_[ers7::kFramesPerSensorMessage][ers7::kNumJoints] = {};
  std::uint32_t sample_count_ = 0, motion_frame_ = 0, camera_frame_ = 0;
  std::uint64_t first_sample_us_ = 0;
  std::uint64_t rng_;
  std::uint32_t last_request_id_ = 0;
  bool request_sent_ = false, started_ = false, finished_ = false;
  double occluded_until_s_ = -1;
  SimStats stats_;
};

}  // namespace hakobu::sim
