// Merging single-view box estimates into one model in the world (odometry)
// frame.
//
//   - each view is moved into the world frame with the robot's pose at its
//     exposure (odometry);
//   - valid points are averaged, weighted by 1/sigma^2 (sigma from the
//     projection: range, viewing angle, pixel uncertainty); a valid point
//     replaces an invalid one; an invalid end (only as far as the line was
//     seen) never shrinks a line: it is kept only if it reaches farther;
//   - a point far from the model's (gate) is rejected as an outlier; a view
//     whose lines lie off the model's lines is rejected whole, and after
//     several such views in a row the model is rebuilt (the box moved);
//   - a resolved view whose heading is ~180 degrees from a resolved model is
//     a flip: it is not believed; several in a row rebuild the model from
//     fresh views.  An unresolved view or model is relabelled instead.
// Robot-side: fixed memory, no heap.
#pragma once

#include <cstdint>

#include "control/pose2d.h"
#include "vision/target_model.h"
#include "vision/target_spec.h"

namespace hakobu::vision {

struct MergeParams {
  float point_gate_mm = 40;      // a valid point farther than this (and 3 sigma) from the model's is an outlier
  float line_gate_mm = 50;       // a view whose lines lie this far off the model's is an outlier
  float flip_rad = 2.36f;        // |heading jump| beyond this (135 deg) is a flip
  float axis_rad = 0.5f;         // |heading jump| below this is the same axis
  int flips_to_rebuild = 3;      // consecutive flipped resolved views that rebuild the model
  int outliers_to_rebuild = 4;   // consecutive outlier views that rebuild the model
  float min_sigma_mm = 0.5f;     // floor on the weights
};

enum class MergeResult : std::uint8_t {
  kEmpty,            // the view had no box: nothing changed
  kFirst,            // the model started from this view
  kMerged,
  kRelabelled,       // merged after flipping the unresolved side's labels
  kRejectedOutlier,  // the view disagreed with the model and was dropped
  kRejectedFlip,     // a resolved view flipped against a resolved model, dropped
  kRebuilt,          // the model was rebuilt from this view
};
const char* mergeResultName(MergeResult r);

class TargetTracker {
 public:
  explicit TargetTracker(const TargetSpec& spec, const MergeParams& params = {});

  void reset();   // forget the model (e.g. after a push moved the box)
  // Merges one view (egocentric) taken with the robot at world_from_ego.
  MergeResult merge(const TargetEstimate& view_ego, const control::Pose2D& world_from_ego);

  const TargetEstimate& model() const { return model_; }  // world frame
  bool present() const { return model_.present; }
  std::uint32_t views() const { return views_; }          // views merged since the last (re)build
  std::uint32_t rebuilds() const { return rebuilds_; }     // times rebuilt after flips/outliers
  std::uint32_t rejectedViews() const { return rejected_; }
  std::uint32_t rejectedPoints() const { return rejected_points_; }
  float confidence() const;                               // 0..1
  const TargetSpec& spec() const { return spec_; }

  // The model moved into another frame (e.g. the egocentric frame of a
  // frame for display): ego_from_world * model.
  TargetEstimate modelIn(const control::Pose2D& frame_from_world) const;

 private:
  struct Acc {
    float sw = 0;          // sum of weights (1/mm^2)
    Vec2 swp;              // weighted sum of positions
  };
  void start(const TargetEstimate& view);
  bool linesAgree(const TargetEstimate& v) const;
  void mergePoint(FeatureId id, const Feature& f);
  void flipModel();
  void finish();

  TargetSpec spec_;
  MergeParams params_;
  TargetEstimate model_;
  Acc acc_[kNumFeatures];
  float heading_c_ = 0, heading_s_ = 0;   // weighted sum of heading unit vectors
  std::uint32_t views_ = 0, rebuilds_ = 0, rejected_ = 0, rejected_points_ = 0;
  int flips_in_row_ = 0, outliers_in_row_ = 0;
  std::uint8_t point_rejects_[kNumFeatures] = {};   // consecutive outliers per point
  bool resolved_views_ = false;           // some resolved view went into the model
};

// An estimate moved by a planar transform (points, heading, centre).
TargetEstimate transformEstimate(const TargetEstimate& e, const control::Pose2D& to_from);

}  // namespace hakobu::vision
