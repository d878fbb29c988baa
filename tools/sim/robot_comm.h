// The simulator's OVirtualRobotComm: the hardware end of the object plan.
//
//   subject   FbkImageSensor  CameraFrame (OFbkImageVectorData)     every 33.4 ms
//   subject   Sensor          SensorFrame (OSensorFrameVectorData)  every 32 ms, 4 joint samples
//   observes  Effector        EffectorCommand (OCommandVectorData)  reject, depth 4;
//                             one 8 ms frame consumed per motion frame; ready
//                             asserted each time a whole message has played
//
// The Simulation drives it: it calls nextFrame() every 8 ms and sends what
// the world produces.  With no command in hand the joints hold their last
// commanded angles (as the real robot does).
#pragma once

#include <cstdint>

#include "firmware/msg/CameraFrame.h"
#include "firmware/msg/EffectorCommand.h"
#include "firmware/msg/SensorFrame.h"
#include "hal/object.h"

namespace hakobu::sim {

struct RobotCommCounters {
  std::uint32_t frames_played = 0;     // 8 ms frames taken from effector commands
  std::uint32_t frames_starved = 0;    // motion frames with no command queued (held)
  std::uint32_t messages_received = 0;
  std::uint32_t messages_overflow = 0; // refused: our buffer was full (sender ignored ready)
  std::uint32_t camera_sent = 0, camera_refused = 0, camera_dropped_fault = 0;
  std::uint32_t sensor_sent = 0, sensor_refused = 0;
};

class SimRobotComm : public hal::Object {
 public:
  static constexpr const char* kName = "OVirtualRobotComm";
  static constexpr int kBuffered = 4;   // effector messages held (double buffering and more)
  SimRobotComm();

  void doStart() override;
  // One motion frame: writes the commanded joints (rad, ers7::Joint order)
  // into joints_rad for the joints the command covers; false when starved.
  bool nextFrame(double joints_rad[ers7::kNumJoints]);
  bool sendCamera(const msg::CameraFrame& f);
  bool sendSensor(const msg::SensorFrame& f);
  const RobotCommCounters& counters() const { return counters_; }

 private:
  void onEffector(const msg::EffectorCommand& c);

  hal::Subject<msg::CameraFrame> image_{this, "FbkImageSensor"};
  hal::Subject<msg::SensorFrame> sensor_{this, "Sensor"};
  hal::Observer<msg::EffectorCommand> effector_{this, "Effector", &SimRobotComm::onEffector,
                                                hal::Overflow::kReject, kBuffered};
  msg::EffectorCommand buf_[kBuffered];
  int head_ = 0, count_ = 0;
  std::uint32_t frame_in_head_ = 0;
  RobotCommCounters counters_;
};

}  // namespace hakobu::sim
