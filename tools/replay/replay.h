// Replay: a hakobu log (or an imported image sequence) through the Vision
// and Cognition objects, deterministically (host::SimLoop, the records'
// own timestamps): same log, same build, same output, bit for bit.
//
// The log's camera and sensor frames come from a replay OVirtualRobotComm;
// its Odometry (pose only) from a stand-in Locomotion object.  Each camera
// frame is processed to the end (LineSet, TargetModel) before the next
// record is sent, so no frame is dropped.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "firmware/log/GroundTruth.h"
#include "firmware/msg/LineSet.h"
#include "firmware/msg/Odometry.h"
#include "firmware/msg/TargetModel.h"
#include "tools/sim/stack.h"

namespace hakobu::replay {

struct ReplayOptions {
  std::string tm_path, col_path;   // empty: the shared ERS-7 table
  std::string target_spec_path;    // empty: the log's "target_spec" text, else the default spec
  // View planning in the Cognition object.  A replay cannot move the head,
  // so the planner's looks never arrive; scoring tools turn it off so that
  // the log's own head moves are the look-around.
  bool plan_views = true;
};

struct FrameResult {
  std::uint32_t index;           // camera frames replayed before this one (count)
  std::uint64_t t_us;            // exposure time (us)
  const msg::CameraFrame* frame; // the frame (valid during the callback)
  msg::LineSet lines;
  bool has_target;
  msg::TargetModel target;       // world (odometry) frame
  msg::Odometry odometry;        // latest pose before the exposure (zero if none)
  bool has_truth;
  msg::GroundTruth truth;        // latest truth at or before the exposure
};

class Replayer {
 public:
  // Throws std::runtime_error naming the file at fault.
  Replayer(const std::vector<std::uint8_t>& log_bytes, const ReplayOptions& options);
  ~Replayer();
  // Calls fn for every camera frame, in order; returns the frame count.
  std::uint32_t run(const std::function<void(const FrameResult&)>& fn);
  const sim::Stack& stack() const;
  std::uint32_t logErrors() const { return log_errors_; }
  const char* colourName(int index) const;

 private:
  struct Impl;
  Impl* impl_;
  const std::vector<std::uint8_t>& bytes_;
  std::uint32_t log_errors_ = 0;
};

// The target in the body (egocentric) frame of pose (x, y, theta): what
// --json prints.
struct BodyTarget {
  double x_mm, y_mm, orientation_rad;
  double points[msg::TargetModel::kNumPoints][2];
};
BodyTarget toBody(const msg::TargetModel& t, double x_mm, double y_mm, double theta_rad);

// One JSON line for a frame (the layout).
std::string frameJson(const FrameResult& r, const Replayer& rp);

// Error statistics of the model against the truth, in the body frame.
struct TruthStats {
  std::vector<double> pos_mm, angle_deg, length_mm, width_mm;
  std::uint32_t frames = 0, with_target = 0, box_visible = 0;
  void add(const FrameResult& r);
  std::string report() const;
};

// Writes frame r as an RGB PNG with its line segments drawn.
bool writeAnnotatedFrame(const FrameResult& r, const Replayer& rp, const std::string& path, std::string* err);

}  // namespace hakobu::replay
