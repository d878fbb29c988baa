#include "firmware/vision/VisionObject.h"

#include <cstring>

namespace hakobu::vision {

bool JointHistory::add(std::uint64_t t_us, const std::int32_t (&joints)[ers7::kNumJoints]) {
  if (size_ > 0 && t_us <= get(size_ - 1).t_us) return false;
  Sample* s;
  if (size_ < kCapacity) {
    s = &samples_[(head_ + size_) % kCapacity];
    ++size_;
  } else {
    s = &samples_[head_];
    head_ = (head_ + 1) % kCapacity;
  }
  s->t_us = t_us;
  std::memcpy(s->joints, joints, sizeof s->joints);
  return true;
}

JointHistory::Fit JointHistory::at(std::uint64_t t, std::int32_t (&joints)[ers7::kNumJoints]) const {
  if (size_ == 0) {
    std::memset(joints, 0, sizeof joints);
    return Fit::kEmpty;
  }
  if (t <= get(0).t_us || t >= get(size_ - 1).t_us) {
    const Sample& s = t <= get(0).t_us ? get(0) : get(size_ - 1);
    std::memcpy(joints, s.joints, sizeof joints);
    return (t == s.t_us) ? Fit::kInterpolated : Fit::kExtrapolated;
  }
  std::size_t i = size_ - 1;
  while (get(i - 1).t_us > t) --i;   // get(i-1).t <= t < get(i).t
  const Sample& a = get(i - 1);
  const Sample& b = get(i);
  const std::int64_t span = static_cast<std::int64_t>(b.t_us - a.t_us);
  const std::int64_t dt = static_cast<std::int64_t>(t - a.t_us);
  for (std::size_t j = 0; j < ers7::kNumJoints; ++j) {
    const std::int64_t d = static_cast<std::int64_t>(b.joints[j]) - a.joints[j];
    const std::int64_t num = d * dt;
    // Rounded to nearest, halves away from zero.
    const std::int64_t q = (num >= 0 ? num + span / 2 : num - span / 2) / span;
    joints[j] = static_cast<std::int32_t>(a.joints[j] + q);
  }
  return Fit::kInterpolated;
}

std::uint32_t fillSegments(const LineBuffers& lines, msg::LineSet& out) {
  const std::uint32_t n = lines.num_lines;
  const std::uint32_t cap = static_cast<std::uint32_t>(msg::LineSet::kMaxSegments);
  // With too many, keep those with the most pixels: the cap-th largest is the threshold.
  std::uint32_t threshold = 0, at_threshold_allowed = cap;
  if (n > cap) {
    std::uint32_t lo = 0, hi = 0xFFFFFFFFu;   // binary search for the threshold pixel count
    while (lo < hi) {
      const std::uint32_t mid = lo + (hi - lo) / 2 + 1;
      std::uint32_t count = 0;
      for (std::uint32_t i = 0; i < n; ++i) count += lines.lines[i].pixels >= mid;
      if (count >= cap) lo = mid; else hi = mid - 1;
    }
    threshold = lo;
    std::uint32_t above = 0;
    for (std::uint32_t i = 0; i < n; ++i) above += lines.lines[i].pixels > threshold;
    at_threshold_allowed = cap - above;
  }
  std::uint32_t k = 0;
  for (std::uint32_t i = 0; i < n && k < cap; ++i) {
    const Line& l = lines.lines[i];
    if (l.pixels < threshold) continue;
    if (n > cap && l.pixels == threshold) {
      if (at_threshold_allowed == 0) continue;
      --at_threshold_allowed;
    }
    msg::LineSegment& s = out.segments[k++];
    s.x1_q8 = l.x1_q8;
    s.y1_q8 = l.y1_q8;
    s.x2_q8 = l.x2_q8;
    s.y2_q8 = l.y2_q8;
    s.width_q8 = l.width_q8;
    s.angle_q12 = l.angle_q12;
    s.pixels = l.pixels;
    s.residual_q8 = l.residual_q8;
    s.color = l.color;
    s.flags = static_cast<std::uint8_t>(((l.flags & Line::kValid1) ? msg::LineSegment::kValid1 : 0) |
                                        ((l.flags & Line::kValid2) ? msg::LineSegment::kValid2 : 0) |
                                        ((l.flags & Line::kBridged) ? msg::LineSegment::kBridged : 0));
  }
  for (std::uint32_t i = k; i < cap; ++i) std::memset(&out.segments[i], 0, sizeof out.segments[i]);
  out.num_segments = k;
  return n - k;
}

VisionObject::VisionObject(const VisionConfig& config) : hal::Object(kName), config_(config) {}

bool VisionObject::loadColorTable(const char* tm_path, const char* col_path, LoadError& err) {
  if (!own_table_.load(tm_path, col_path, err)) return false;
  table_ = &own_table_;
  return true;
}

std::uint32_t VisionObject::cost() {
  if (meter_) return meter_(meter_ctx_);
  return static_cast<std::uint32_t>(nowUs() * 1000);
}

void VisionObject::onSensor(const msg::SensorFrame& f) {
  const std::uint32_t n = f.num_frames < ers7::kFramesPerSensorMessage ? f.num_frames
                                                                        : ers7::kFramesPerSensorMessage;
  for (std::uint32_t i = 0; i < n; ++i) {
    if (history_.add(f.timestamp_us + std::uint64_t{i} * ers7::kMotionFramePeriodUs, f.joint_urad[i]))
      ++counters_.sensor_frames;
    else
      ++counters_.sensor_out_of_order;
  }
  releaseCovered();
}

void VisionObject::publish(msg::LineSet& out) {
  std::int32_t joints[ers7::kNumJoints];
  switch (history_.at(out.timestamp_us, joints)) {
    case JointHistory::Fit::kInterpolated: break;
    case JointHistory::Fit::kExtrapolated: ++counters_.exposure_extrapolated; break;
    case JointHistory::Fit::kEmpty: ++counters_.exposure_without_sensor; break;
  }
  for (std::size_t j = 0; j < ers7::kNumHeadJoints; ++j) out.head_urad[j] = joints[j];
  for (std::size_t j = 0; j < ers7::kNumLegs * ers7::kJointsPerLeg; ++j)
    out.leg_urad[j] = joints[ers7::kNumHeadJoints + j];
  if (&out != &last_) std::memcpy(&last_, &out, sizeof last_);
  if (lines_.connected() && !lines_.send(last_)) ++counters_.lines_refused;
}

void VisionObject::releaseCovered() {
  while (held_count_ > 0 && held_[held_head_].timestamp_us <= history_.newestUs()) {
    publish(held_[held_head_]);
    held_head_ = (held_head_ + 1) % kMaxHeld;
    --held_count_;
  }
}

void VisionObject::flushPending() {
  while (held_count_ > 0) {
    ++counters_.exposure_forced;
    publish(held_[held_head_]);
    held_head_ = (held_head_ + 1) % kMaxHeld;
    --held_count_;
  }
}

void VisionObject::onImage(const msg::CameraFrame& frame) {
  if (!table_) {
    ++counters_.frames_without_table;
    return;
  }
  ++counters_.frames;
  msg::LineSet& out = work_;
  // Runs and regions only of the classes lines are looked for in.
  seg_.run_classes = config_.lines.color_mask;
  const std::uint32_t c0 = cost();
  classify(*table_, bandView(frame.data), seg_);
  const std::uint32_t c1 = cost();
  encodeRuns(seg_);
  const std::uint32_t c2 = cost();
  buildRegions(seg_);
  const std::uint32_t c3 = cost();
  extractLines(seg_, *table_, config_.lines, lines_buf_);
  const std::uint32_t c4 = cost();

  out.frame_number = frame.frame_number;
  out.timestamp_us = frame.timestamp_us;
  out.cost_lookup = c1 - c0;
  out.cost_runs = c2 - c1;
  out.cost_regions = c3 - c2;
  out.cost_lines = c4 - c3;
  out.dropped_segments = fillSegments(lines_buf_, out) + lines_buf_.dropped;
  counters_.segments_dropped += out.dropped_segments;
  counters_.runs_dropped += seg_.runs_dropped;
  counters_.regions_dropped += seg_.regions_dropped;
  // Older held frames first: publication stays in frame order.
  releaseCovered();
  const std::uint64_t newest = history_.newestUs();
  const bool wait = config_.sensor_wait_us > 0 && history_.size() > 0 && out.timestamp_us > newest &&
                    out.timestamp_us - newest <= config_.sensor_wait_us;
  if (!wait) {
    flushPending();   // (their exposures are older than this one's)
    publish(out);
    return;
  }
  if (held_count_ == kMaxHeld) {   // the oldest waited two camera periods: out it goes
    ++counters_.exposure_forced;
    publish(held_[held_head_]);
    held_head_ = (held_head_ + 1) % kMaxHeld;
    --held_count_;
  }
  std::memcpy(&held_[(held_head_ + held_count_) % kMaxHeld], &out, sizeof out);
  ++held_count_;
  ++counters_.exposure_held;
}

}  // namespace hakobu::vision
