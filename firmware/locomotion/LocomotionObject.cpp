#include "firmware/locomotion/LocomotionObject.h"

#include <cmath>

#include "control/leg_kinematics.h"

namespace hakobu::locomotion {
namespace {

constexpr double kFrameS = ers7::kMotionFramePeriodUs * 1e-6;
constexpr std::uint32_t kStatusEveryFrames = 16;    // unchanged status at least every 128 ms
constexpr std::uint32_t kOdometryEveryFrames = 4;   // odometry every 32 ms, whatever the message size

std::int32_t toUrad(double rad) { return static_cast<std::int32_t>(std::lround(rad * 1e6)); }

bool sameStatus(const msg::WaypointStatus& a, const msg::WaypointStatus& b) {
  return a.queue_id == b.queue_id && a.state == b.state && a.current == b.current && a.remaining == b.remaining &&
         a.completed == b.completed && a.clipped == b.clipped;
}

}  // namespace

LocomotionObject::LocomotionObject(const LocomotionConfig& config)
    : hal::Object(kName), config_(config), executor_(config.limits), walk_(config.walk), head_(config.head) {
  if (config_.frames_per_message < 1) config_.frames_per_message = 1;
  if (config_.frames_per_message > ers7::kMaxFramesPerEffectorMessage)
    config_.frames_per_message = ers7::kMaxFramesPerEffectorMessage;
  if (config_.messages_in_flight < 1) config_.messages_in_flight = 1;
  executor_.setEnvelope(&LocomotionObject::envelope, this);
}

// The executor's envelope in achieved velocities: what the walk can do,
// seen through the calibration when the command is compensated.
control::WalkVelocity LocomotionObject::envelope(const void* self, const control::WalkVelocity& v) {
  const LocomotionObject& o = *static_cast<const LocomotionObject*>(self);
  if (!o.compensate_) return control::WalkEngine::envelope(&o.walk_, v);
  return o.calibration_.predict(control::WalkEngine::envelope(&o.walk_, o.calibration_.commandFor(v)));
}

void LocomotionObject::setCalibration(const control::WalkCalibration& cal, bool compensate) {
  calibration_ = cal;
  compensate_ = compensate;
  odometry_.setCalibration(cal);
}

void LocomotionObject::start() {
  t0_us_ = nowUs();
  last_plan_us_ = t0_us_;
  credits_ = config_.messages_in_flight;
  pump();
}

void LocomotionObject::onEffectorReady() {
  if (credits_ < config_.messages_in_flight) ++credits_;
  pump();
}

void LocomotionObject::onSensor(const msg::SensorFrame& m) {
  if (m.num_frames == 0 || m.num_frames > ers7::kFramesPerSensorMessage) return;
  double measured[ers7::kNumJoints];
  for (int j = 0; j < ers7::kNumJoints; ++j) measured[j] = m.joint_urad[m.num_frames - 1][j] * 1e-6;
  const control::BodyPosture posture = control::bodyPosture(control::LegSet::fromJoints(measured));
  if (posture.status == control::PostureStatus::kOk)
    odometry_.setPosture(posture.height_mm, posture.pitch_rad, posture.roll_rad);
  if (!have_posture_) {
    walk_.reset(measured);
    control::HeadAngles h;
    h.tilt = measured[ers7::kHeadTilt];
    h.pan = measured[ers7::kHeadPan];
    h.nod = measured[ers7::kHeadNod];
    head_.reset(h);
    for (int j = 0; j < ers7::kNumJoints; ++j) joints_[j] = measured[j];
    for (int j = 0; j < ers7::kNumJoints; ++j) last_sent_[j] = measured[j];
    have_posture_ = true;
  }
  pump();
}

void LocomotionObject::onWaypoints(const msg::WaypointQueue& q) {
  last_plan_us_ = t0_us_ + static_cast<std::uint64_t>(frame_) * ers7::kMotionFramePeriodUs;
  if (q.mode == msg::WaypointQueue::kEmergencyStop) {
    executor_.apply(q, odometry_.pose());
    ++counters_.emergency_stops;
    // Freeze where the robot was last told to be: a built but unsent
    // message is rewritten to hold still as well.
    walk_.reset(last_sent_);
    walk_.emergencyStop();
    control::HeadAngles h;
    h.tilt = last_sent_[ers7::kHeadTilt];
    h.pan = last_sent_[ers7::kHeadPan];
    h.nod = last_sent_[ers7::kHeadNod];
    head_.reset(h);
    head_.hold();
    for (int j = 0; j < ers7::kNumJoints; ++j) joints_[j] = last_sent_[j];
    if (have_pending_)
      for (std::uint32_t i = 0; i < pending_.num_frames; ++i)
        for (int j = 0; j < ers7::kNumJoints; ++j) pending_.joint_urad[i][j] = toUrad(last_sent_[j]);
  } else {
    if (walk_.stopped()) walk_.release();
    if (!executor_.apply(q, odometry_.pose())) ++counters_.queues_refused;
  }
  publishStatus(true);
}

void LocomotionObject::onHead(const msg::HeadCommand& c) {
  if (!head_.command(c)) ++counters_.head_refused;
}

void LocomotionObject::pump() {
  while (credits_ > 0 && have_posture_) {
    if (!have_pending_) {
      generate(&pending_);
      have_pending_ = true;
    }
    if (!effector_.send(pending_)) {
      ++counters_.effector_refused;
      return;
    }
    for (int j = 0; j < ers7::kNumJoints; ++j) last_sent_[j] = pending_.joint_urad[pending_.num_frames - 1][j] * 1e-6;
    have_pending_ = false;
    --credits_;
    ++counters_.effector_sent;
  }
}

std::uint32_t LocomotionObject::clippedTotal() const {
  const control::WalkCounters& w = walk_.counters();
  return executor_.clipped() + w.clipped_commands + w.clipped_joints + w.ik_failures + head_.clipped() +
         head_.unreachable();
}

void LocomotionObject::generate(msg::EffectorCommand* out) {
  *out = msg::EffectorCommand{};
  const std::uint64_t start_us = t0_us_ + static_cast<std::uint64_t>(frame_) * ers7::kMotionFramePeriodUs;
  out->first_frame = frame_;
  out->num_frames = config_.frames_per_message;
  out->timestamp_us = start_us;
  out->joint_mask = (1u << ers7::kNumJoints) - 1;
  if (config_.plan_watchdog_us && executor_.state() == msg::WaypointStatus::kRunning &&
      start_us - last_plan_us_ > config_.plan_watchdog_us) {
    msg::WaypointQueue abort{};
    abort.mode = msg::WaypointQueue::kAbort;
    abort.queue_id = executor_.queueId();
    executor_.apply(abort, odometry_.pose());
    ++counters_.plan_watchdog_aborts;
  }
  const control::WalkCounters before = walk_.counters();
  for (std::uint32_t i = 0; i < out->num_frames; ++i) {
    const std::uint64_t t = t0_us_ + static_cast<std::uint64_t>(frame_) * ers7::kMotionFramePeriodUs;
    const control::WalkVelocity v = executor_.step(odometry_.pose(), kFrameS);
    walk_.setCommand(compensate_ ? calibration_.commandFor(v) : v, t);
    walk_.step(t, joints_);
    head_.step(joints_);
    odometry_.update(walk_.executed(), kFrameS);
    for (int j = 0; j < ers7::kNumJoints; ++j) out->joint_urad[i][j] = toUrad(joints_[j]);
    ++frame_;
  }
  const control::WalkCounters& after = walk_.counters();
  out->clipped = (after.clipped_joints - before.clipped_joints) + (after.ik_failures - before.ik_failures) +
                 (after.clipped_strokes - before.clipped_strokes);
  frames_since_odometry_ += out->num_frames;
  if (frames_since_odometry_ >= kOdometryEveryFrames) {
    frames_since_odometry_ = 0;
    msg::Odometry o;
    odometry_.fill(&o, t0_us_ + static_cast<std::uint64_t>(frame_) * ers7::kMotionFramePeriodUs);
    if (odometry_out_.connected() && !odometry_out_.send(o)) ++counters_.odometry_refused;
  }
  frames_since_status_ += out->num_frames;
  publishStatus(false);
}

void LocomotionObject::publishStatus(bool force) {
  msg::WaypointStatus s;
  executor_.fillStatus(&s, t0_us_ + static_cast<std::uint64_t>(frame_) * ers7::kMotionFramePeriodUs);
  s.clipped = clippedTotal();
  if (!force && sameStatus(s, last_status_) && frames_since_status_ < kStatusEveryFrames) return;
  if (!status_.connected()) return;
  if (!status_.send(s)) {
    ++counters_.status_refused;
    return;
  }
  last_status_ = s;
  frames_since_status_ = 0;
}

}  // namespace hakobu::locomotion
