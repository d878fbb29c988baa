// The Vision object: camera frames in, line segments out.
//
//   subject   Lines   LineSet      (Cognition, Console)       one per processed frame
//   observes  Image   CameraFrame  (OVirtualRobotComm)        newest wins, depth 2
//   observes  Sensor  SensorFrame  (OVirtualRobotComm)        newest wins, depth 4
//
// Per camera frame: classify (colour table) -> runs -> regions -> lines
// (vision/), then a LineSet with the frame's number and exposure time, the
// head and leg joint angles at exposure (linear interpolation between the
// two motion frames around it, from the sensor history), per-stage costs,
// and up to LineSet::kMaxSegments segments (most pixels first).
//
// Exposure newer than the newest joint sample (the sensor frame that holds
// it has not arrived yet): with VisionConfig::sensor_wait_us 0 the newest
// sample's angles are used (stale while the head moves; counted as
// extrapolated).  With sensor_wait_us > 0 a frame whose exposure is at most
// that far past the newest sample is held (its lines already extracted, at
// most kMaxHeld frames, no copy of the image) and published as soon as a
// sensor frame reaches its exposure, with the interpolated angles; a held
// frame that a newer one pushes out of the hold, or flushPending(), goes
// out with the newest angles (counted).  Publication order is frame order.
//
// Costs come from a CostMeter: any running counter (host ns, or guest
// instructions in a benchmark); by default the runtime clock in ns (us
// resolution).  Without a colour table, frames are counted and dropped.
// All buffers are members: nothing is allocated per frame.
#pragma once

#include <cstdint>

#include "firmware/msg/CameraFrame.h"
#include "firmware/msg/LineSet.h"
#include "firmware/msg/SensorFrame.h"
#include "hal/ers7/robot.h"
#include "hal/object.h"
#include "vision/color_table.h"
#include "vision/lines.h"
#include "vision/segment.h"

namespace hakobu::vision {

struct VisionConfig {
  LineParams lines;
  // How far (us) an exposure may be past the newest joint sample for its
  // LineSet to wait for the sensor frame covering it; 0: never wait.  The
  // OPEN-R Vision object (hal/openr/Vision.cc) and the simulator's stack
  // set kSensorWaitUs; the replay harness reads each
  // frame's lines synchronously and keeps 0.
  std::uint32_t sensor_wait_us = 0;
};

// Two sensor messages: the one holding the exposure arrives within one.
constexpr std::uint32_t kSensorWaitUs = 2 * ers7::kFramesPerSensorMessage * ers7::kMotionFramePeriodUs;


struct VisionCounters {
  std::uint32_t frames = 0;               // camera frames processed
  std::uint32_t frames_without_table = 0; // dropped: no colour table yet
  std::uint32_t lines_refused = 0;        // LineSets an observer refused
  std::uint32_t sensor_frames = 0;        // motion frames taken into the history
  std::uint32_t sensor_out_of_order = 0;  // motion frames older than the newest (ignored)
  std::uint32_t exposure_extrapolated = 0;// exposure outside the history: nearest frame used
  std::uint32_t exposure_without_sensor = 0;  // no sensor frame yet: zero angles
  std::uint32_t exposure_held = 0;        // frames held for the sensor frame of their exposure
  std::uint32_t exposure_forced = 0;      // held frames sent before it came (newest angles)
  std::uint32_t runs_dropped = 0;         // segmentation capacity overflows (runs)
  std::uint32_t regions_dropped = 0;
  std::uint32_t segments_dropped = 0;     // beyond LineSet::kMaxSegments or line capacity
};

// Copies lines into a LineSet's segments: the kMaxSegments with most pixels
// when there are more (in their original order); returns how many were left out.
std::uint32_t fillSegments(const LineBuffers& lines, msg::LineSet& out);

// Joint angles over time from the sensor frames, for looking up the pose
// at an exposure time.
class JointHistory {
 public:
  static constexpr std::size_t kCapacity = 32;   // motion frames (256 ms)
  // False for a frame not newer than the newest held.
  bool add(std::uint64_t t_us, const std::int32_t (&joints)[ers7::kNumJoints]);
  enum class Fit : std::uint8_t { kInterpolated, kExtrapolated, kEmpty };
  Fit at(std::uint64_t t_us, std::int32_t (&joints)[ers7::kNumJoints]) const;
  std::size_t size() const { return size_; }
  // Time of the newest sample (0 when empty).
  std::uint64_t newestUs() const { return size_ ? get(size_ - 1).t_us : 0; }

 private:
  struct Sample {
    std::uint64_t t_us;
    std::int32_t joints[ers7::kNumJoints];
  };
  Sample samples_[kCapacity] = {};
  std::size_t head_ = 0;   // index of the oldest
  std::size_t size_ = 0;
  const Sample& get(std::size_t i) const { return samples_[(head_ + i) % kCapacity]; }   // 0 oldest
};

class VisionObject : public hal::Object {
 public:
  static constexpr const char* kName = "Vision";
  using CostMeter = std::uint32_t (*)(void* ctx);

  explicit VisionObject(const VisionConfig& config = VisionConfig{});

  // A table the caller keeps alive, or one loaded into the object's own storage.
  void setColorTable(const ColorTable* table) { table_ = table; }
  const ColorTable* colorTable() const { return table_; }   // null: none, nothing is segmented
  bool loadColorTable(const char* tm_path, const char* col_path, LoadError& err);
  void setCostMeter(CostMeter meter, void* ctx) {
    meter_ = meter;
    meter_ctx_ = ctx;
  }
  VisionConfig& config() { return config_; }

  const VisionCounters& counters() const { return counters_; }
  const SegmentBuffers& segmentation() const { return seg_; }
  const LineBuffers& lineBuffers() const { return lines_buf_; }
  // The last LineSet published (held frames are not in it yet).
  const msg::LineSet& lastLineSet() const { return last_; }
  const JointHistory& jointHistory() const { return history_; }
  std::size_t heldFrames() const { return held_count_; }
  // Publishes the held frames now, with the newest angles (end of a stream).
  void flushPending();

  static constexpr std::size_t kMaxHeld = 2;

 private:
  void onImage(const msg::CameraFrame& frame);
  void onSensor(const msg::SensorFrame& frame);
  std::uint32_t cost();
  // Stamps the joint angles at the exposure and publishes.
  void publish(msg::LineSet& out);
  // Publishes the held frames whose exposure the history now covers.
  void releaseCovered();

  // Ports in stub.cfg order.
  hal::Subject<msg::LineSet> lines_{this, "Lines"};
  hal::Observer<msg::CameraFrame> image_{this, "Image", &VisionObject::onImage,
                                         hal::Overflow::kNewestWins, 2};
  hal::Observer<msg::SensorFrame> sensor_{this, "Sensor", &VisionObject::onSensor,
                                          hal::Overflow::kNewestWins, 4};

  VisionConfig config_;
  const ColorTable* table_ = nullptr;
  ColorTable own_table_;
  CostMeter meter_ = nullptr;
  void* meter_ctx_ = nullptr;
  JointHistory history_;
  SegmentBuffers seg_;
  LineBuffers lines_buf_;
  msg::LineSet work_{};
  msg::LineSet last_{};
  msg::LineSet held_[kMaxHeld] = {};   // ring, oldest at held_head_
  std::size_t held_head_ = 0;
  std::size_t held_count_ = 0;
  VisionCounters counters_;
};

}  // namespace hakobu::vision
