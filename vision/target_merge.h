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
//
// Odometry drift.  The odometry frame itself drifts against the floor as the
// robot walks, so a box standing still moves in it.  The shape (points
// relative to each other, heading sums) is accumulated in an "anchor" frame;
// the model is published in the odometry frame through a correction pose
// (odometry_from_anchor) kept by a small Kalman filter on (x, y, heading)
// about the box centre: between views its uncertainty grows by what the
// odometry's own uncertainty grew since the previous view (Odometry's
// sigma_xy_mm and sigma_theta_rad; a heading error turns the box about the
// robot), and each view measures it (the lines' offsets across, valid ends
// along, an end seen beyond a model end).  So the box's position relative
// to the body comes from the latest views, with the weight the odometry's
// growth since the older ones gives them, while length and width keep the
// long-run merge (each view is registered onto the model before it is
// averaged in).  Standing still (sigma unchanged) the correction stays put.
//
// A box that moved (pushed, nudged): views that disagree with the model but
// fit its shape at a displaced pose, several in a row and agreeing on that
// pose, re-base the model there (the shape is kept).  Views that fit
// neither rebuild it only when they agree with each other.  A box the robot
// itself pushed is expected where the push put it (expectMoved: the model
// moves there and the correction's uncertainty grows by the push's), so the
// views after the push measure it as they measure drift.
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
  int rebase_views = 3;          // consecutive views agreeing on a displaced box that re-base the model
  float rebase_agree_mm = 30;    // ... their box centres this close to each other
  float rebase_agree_rad = 0.12f;// ... and their headings
  float drift_gate_mm = 100;     // a drift correction beyond max(this, 4 sigma) is not believed
  float drift_gate_rad = 0.35f;  // ... in heading
  float odometry_sigma_scale = 1;// the odometry's sigmas are taken times this
  // The merged front and back lines' real ends at one side of the box
  // farther apart than this: the shorter was cut (deriveOutline: 15 mm in
  // one view).
  float merged_end_disagree_mm = 9;
};

// The odometry's 1-sigma uncertainty at a view's exposure (Odometry message).
struct PoseSigma {
  float xy_mm = 0;
  float theta_rad = 0;
};

enum class MergeResult : std::uint8_t {
  kEmpty,            // the view had no box: nothing changed
  kFirst,            // the model started from this view
  kMerged,
  kRelabelled,       // merged after flipping the unresolved side's labels
  kRejectedOutlier,  // the view disagreed with the model and was dropped
  kRejectedFlip,     // a resolved view flipped against a resolved model, dropped
  kRebuilt,          // the model was rebuilt from this view
  kRebased,          // the box moved: the model (its shape kept) was moved to this view's pose
};
const char* mergeResultName(MergeResult r);

class TargetTracker {
 public:
  explicit TargetTracker(const TargetSpec& spec, const MergeParams& params = {});

  void reset();   // forget the model (e.g. after a push moved the box)
  // Merges one view (egocentric) taken with the robot at world_from_ego,
  // whose uncertainty was `odometry` then (without it: the previous view's,
  // no drift).
  MergeResult merge(const TargetEstimate& view_ego, const control::Pose2D& world_from_ego,
                    const PoseSigma& odometry);
  MergeResult merge(const TargetEstimate& view_ego, const control::Pose2D& world_from_ego) {
    return merge(view_ego, world_from_ego, last_sigma_);
  }

  // The box was moved by the robot (a push): it is expected at
  // moved * model (odometry frame), within sigma_mm and sigma_rad (1 sigma,
  // about its centre).  The shape is kept; the next views measure the
  // correction from there as they measure odometry drift, so a box pushed
  // along its own lines does not slide along them into its old views.
  void expectMoved(const control::Pose2D& moved, float sigma_mm, float sigma_rad);

  const TargetEstimate& model() const { return published_; }  // world (odometry) frame
  bool present() const { return model_.present; }
  // odometry_from_anchor: how far drift corrections and re-bases moved the
  // model since it was started; and the 1-sigma of its position (mm) and
  // heading (rad) in the odometry frame.
  const control::Pose2D& correction() const { return anchor_; }
  float positionSigma() const;
  float headingSigma() const;
  std::uint32_t rebases() const { return rebases_; }   // times moved after the box moved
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
  void start(const TargetEstimate& view, const PoseSigma& sigma);
  void publish();
  MergeResult outlier(const TargetEstimate& v_odo, const PoseSigma& sigma);
  void mergeAligned(const TargetEstimate& v_anchor);
  void addMeasures(const TargetEstimate& v);
  void mergePoint(FeatureId id, const Feature& f);
  void flipModel();
  void finish();

  TargetSpec spec_;
  MergeParams params_;
  TargetEstimate model_;        // anchor frame
  TargetEstimate published_;    // odometry frame: anchor_ * model_
  control::Pose2D anchor_;      // odometry_from_anchor
  float cov_[3][3] = {};        // of the correction: x, y (mm), heading (rad) about the box centre
  PoseSigma last_sigma_;        // the odometry's uncertainty at the previous view
  // Outlier views in a row: the box pose the latest implied (odometry
  // frame), how many agreed on it, and whether they fit the model's shape.
  TargetEstimate last_outlier_;
  bool have_outlier_ = false;
  Vec2 displaced_centre_;
  float displaced_heading_ = 0;
  int displaced_in_row_ = 0;
  std::uint32_t rebases_ = 0;
  Acc acc_[kNumFeatures];
  float heading_c_ = 0, heading_s_ = 0;   // weighted sum of heading unit vectors
  // Weighted sum of the widths views measured (in one image).
  float width_sum_ = 0, width_w_ = 0;
  std::uint32_t views_ = 0, rebuilds_ = 0, rejected_ = 0, rejected_points_ = 0;
  int flips_in_row_ = 0, outliers_in_row_ = 0;
  std::uint8_t point_rejects_[kNumFeatures] = {};   // consecutive outliers per point
  bool resolved_views_ = false;           // some resolved view went into the model
};

// An estimate moved by a planar transform (points, heading, centre).
TargetEstimate transformEstimate(const TargetEstimate& e, const control::Pose2D& to_from);

}  // namespace hakobu::vision
