// Scoring the box model against the ground truth of simulator logs, view by
// view and merged, over a spread of scenes (tools/sim/spread.h): what
// `hakobu cogeval` prints and the cognition bench and tests assert.
//
// Each log is replayed through the Vision and Cognition objects exactly as
// `hakobu replay` does.  Every camera frame with a fresh LineSet whose
// single-view inference (CognitionObject::lastView, egocentric) found the box
// is one single view; the model the Cognition object publishes after the
// log's last frame (merged over the log's look-around) is one merged model.
// Both are scored in the egocentric frame against the truth (box pose and
// size from the GroundTruth records, the robot's true pose):
//   length  |model length - box extent along the lines| where measured
//   width   |model width  - box extent across the lines| where measured
//   orientation  where resolved: the heading error (0..180 deg); a resolved
//           heading more than 90 deg off is CONFIDENTLY WRONG; unresolved
//           views count in the axis error (modulo 180 deg) only
//   centre  where located
// Bins come from the truth: range (robot to box centre), the direction the
// box is seen from, the box's length, width and height, and close views
// (behind the box's back, its back face nearer than 300 mm: push positions).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "tools/replay/replay.h"

namespace hakobu::replay {

struct ModelScore {
  int log = 0;                   // index of the log (scene)
  std::uint32_t frame = 0;
  // The scene, from the truth.
  double range_mm = 0, view_deg = 0;   // view: where the robot is, box frame (0 front, 90 left end)
  double length_true_mm = 0, width_true_mm = 0, height_true_mm = 0;
  double near_face_mm = 0;       // robot origin to the box face it sees best
  bool close = false;            // behind the box, back face < 300 mm (a push position)
  // The model.
  bool length_known = false, width_known = false, centre_known = false, resolved = false;
  double length_err_mm = 0, width_err_mm = 0;   // model - truth (signed)
  double heading_err_deg = 0;    // 0..180 (resolved), else modulo 180: 0..90
  double axis_err_deg = 0;       // modulo 180: 0..90
  double centre_err_mm = 0;
  bool wrong = false;            // resolved and more than 90 deg off
  double measured_height_mm = 0; // 0 if not measured
};

struct Summary {
  std::size_t n = 0, resolved = 0, wrong = 0, length_n = 0, width_n = 0, centre_n = 0;
  std::size_t length_bad = 0, width_bad = 0;   // measured and more than 20 mm off: a confident wrong size
  double length_med = 0, length_p95 = 0, width_med = 0, width_p95 = 0;
  double heading_med = 0, heading_p95 = 0, axis_med = 0, centre_med = 0, centre_p95 = 0;
  std::size_t height_n = 0;
  double height_med = 0;         // |measured - true| height
};
Summary summarize(const std::vector<ModelScore>& s);

// Each look-around's merged model against that look-around's own single
// views (the same scene, box and robot pose): per log with both, the merged
// |error| and the median single-view |error|; the medians of both over the
// logs, and in how many logs merged was at least as good.
struct Paired {
  std::size_t n = 0, wins = 0;
  double merged_med = 0, single_med = 0;
};
struct PairedSummary {
  Paired length, width, heading;
};
PairedSummary comparePerLog(const std::vector<ModelScore>& views, const std::vector<ModelScore>& merged);

class CogEval {
 public:
  // Replays one log; throws std::runtime_error naming it.
  void addLog(const std::vector<std::uint8_t>& bytes, const std::string& name, const ReplayOptions& options = {});
  void addLogFile(const std::string& path, const ReplayOptions& options = {});

  const std::vector<ModelScore>& views() const { return views_; }
  const std::vector<ModelScore>& merged() const { return merged_; }
  std::size_t logs() const { return logs_; }
  std::uint32_t frames() const { return frames_; }

  // Overall and per-bin tables (text), and the overall figures as one JSON object.
  std::string report() const;
  std::string json() const;
  // One line per single view and merged model that is off: a measured size
  // more than 20 mm, or a resolved orientation more than 5 deg.
  std::string outliers() const;
  // Every score as CSV (kind,log,frame,... one line each).
  std::string csv() const;

 private:
  std::vector<ModelScore> views_, merged_;
  std::size_t logs_ = 0;
  std::uint32_t frames_ = 0;
};

// The .hlog files in a directory, sorted.
std::vector<std::string> logsIn(const std::string& dir);

}  // namespace hakobu::replay
