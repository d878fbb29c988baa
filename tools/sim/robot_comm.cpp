#include "tools/sim/robot_comm.h"

namespace hakobu::sim {

SimRobotComm::SimRobotComm() : hal::Object(kName) {}

void SimRobotComm::doStart() {}

void SimRobotComm::onEffector(const msg::EffectorCommand& c) {
  ++counters_.messages_received;
  if (count_ >= kBuffered || c.num_frames == 0 || c.num_frames > ers7::kMaxFramesPerEffectorMessage) {
    ++counters_.messages_overflow;
    return;
  }
  buf_[(head_ + count_) % kBuffered] = c;
  ++count_;
}

bool SimRobotComm::nextFrame(double joints_rad[ers7::kNumJoints]) {
  if (count_ == 0) {
    ++counters_.frames_starved;
    return false;
  }
  const msg::EffectorCommand& c = buf_[head_];
  for (int j = 0; j < ers7::kNumJoints; ++j)
    if (c.joint_mask & (1u << j)) joints_rad[j] = c.joint_urad[frame_in_head_][j] * 1e-6;
  ++counters_.frames_played;
  if (++frame_in_head_ >= c.num_frames) {
    frame_in_head_ = 0;
    head_ = (head_ + 1) % kBuffered;
    --count_;
    effector_.assertReady();   // room for one more message
  }
  return true;
}

bool SimRobotComm::sendCamera(const msg::CameraFrame& f) {
  bool ok = image_.send(f);
  ok ? ++counters_.camera_sent : ++counters_.camera_refused;
  return ok;
}

bool SimRobotComm::sendSensor(const msg::SensorFrame& f) {
  bool ok = sensor_.send(f);
  ok ? ++counters_.sensor_sent : ++counters_.sensor_refused;
  return ok;
}

}  // namespace hakobu::sim
