// View planning for the box model: which feature point to look at next and
// the head angles to look at it (thesis II.C.3, figure 5).
//
// Order: points never seen, then points seen only as far as the image
// border or an occluder (invalid), then valid points still less certain
// than wanted.  Each point's position is predicted from the model (a cut
// end: a little beyond where its line was last seen).  The planner stops
// when all six points are valid (and certain enough), or when what is
// missing cannot be seen from here: out of the head's joint range, too
// close, too far, or looked at several times without being seen (hidden,
// occluded, in the robot's shadow); it reports which points and why.
//
// The side line runs across the box, so from a low camera far away it is
// foreshortened into a stub that the line extractor (vision/lines.h:
// min_aspect_q8, min_length_q8) cannot tell from a blob, and the two
// intersections cannot be seen.  The planner predicts the side line's
// length and width in the image from the camera position of the look; a
// point whose side line comes out too short or too stubby is reported as
// too foreshortened (at once when far below the limits, else after one look
// that did not find it) instead of being looked at again and again.
#pragma once

#include <cstdint>

#include "control/pose2d.h"
#include "firmware/msg/TargetModel.h"
#include "vision/lines.h"
#include "vision/target_model.h"
#include "vision/target_spec.h"

namespace hakobu::vision {

struct AimAngles {
  float tilt_rad = 0, pan_rad = 0, nod_rad = 0;
};

enum class AimStatus : std::uint8_t {
  kOk,           // the angles centre the point, within the joint limits
  kOutOfRange,   // no angles within the joint limits can look at it
  kTooClose,     // the point is inside or below the head's reach (too near)
};

// Head angles that look at a point given in the egocentric frame (mm).
// cognition/ provides one over the head kinematics; tests may use others.
class HeadAimer {
 public:
  virtual ~HeadAimer() = default;
  virtual AimStatus aim(float x_mm, float y_mm, float z_mm, AimAngles* out) const = 0;
  // Where the camera is (egocentric, mm) with the head at `a`; false when
  // the aimer does not know (the foreshortening check is then skipped).
  virtual bool cameraAt(const AimAngles& a, float* x_mm, float* y_mm, float* z_mm) const {
    (void)a, (void)x_mm, (void)y_mm, (void)z_mm;
    return false;
  }
};

enum class Unseeable : std::uint8_t {
  kNo = 0,
  kOutOfHeadRange,   // the head cannot turn to it
  kTooClose,         // nearer than the head can look (or than min_range_mm)
  kTooFar,           // farther than max_range_mm: the lines would be too thin
  kNotFound,         // looked at max_looks times and not seen: hidden or occluded
  kTooForeshortened, // an intersection: the side line would be too short or stubby in the image
  kSeenOnlyCut,      // looked at max_looks times: seen, but only cut (its end never judged real)
};
const char* unseeableName(Unseeable u);

struct ViewPlanParams {
  int max_looks = 3;            // looks at one point before it counts as hidden
  float look_ahead_mm = 60;     // beyond a cut end, where the real end is looked for
  float guess_length_mm = 250;  // box size assumed where the model has not measured it
  float guess_width_mm = 150;
  float min_range_mm = 120;     // nearer than this (egocentric, in plan) cannot be seen
  float max_range_mm = 1500;
  float sigma_goal_mm = 0;      // > 0: also look again at valid points less certain than this
  // The side line in the image must be this much longer than wide and this
  // long for the extractor to find it (LineParams' defaults).
  float min_side_aspect = static_cast<float>(LineParams{}.min_aspect_q8) / 256.0f;
  float min_side_px = static_cast<float>(LineParams{}.min_length_q8) / 256.0f;
  // Predicted below this fraction of those limits: too foreshortened
  // without looking (between it and 1: after one look that did not find it).
  float foreshortened_margin = 0.7f;
};

struct ViewPlan {
  enum class Status : std::uint8_t {
    kNoModel,    // nothing to plan from
    kLook,       // look at `point` with `head`
    kComplete,   // all six points valid (and certain enough)
    kStuck,      // points are missing but none can be seen from here (see reason)
  };
  Status status = Status::kNoModel;
  FeatureId point = kFrontLeft;   // kLook: the point to look at
  Vec2 target_world;              // its predicted position (mm)
  Vec2 target_ego;                // the same in the egocentric frame (mm)
  AimAngles head;                 // kLook: the head angles
  std::uint8_t missing = 0;       // bit per FeatureId not yet valid
  std::uint8_t unseeable = 0;     // bit per FeatureId that cannot be seen from here
  Unseeable reason[kNumFeatures] = {};
  // The side line as the planner predicts it in the image from the camera
  // of the last intersection it considered: length / width and length in
  // pixels (0: not predicted, no intersection missing or no camera known).
  float side_aspect = 0, side_px = 0;
};
const char* viewStatusName(ViewPlan::Status s);

// The plan's state into a TargetModel: status, missing and unseeable bits,
// the point looked at with its predicted position and head angles, each
// point's reason and the side line's predicted aspect.
void describePlan(const ViewPlan& p, msg::TargetModel* out);

class ViewPlanner {
 public:
  explicit ViewPlanner(const TargetSpec& spec, const ViewPlanParams& params = {})
      : spec_(spec), params_(params) {}

  // The next look, for a model in the world frame and the robot at
  // world_from_ego.  Does not change the planner's state.
  ViewPlan plan(const TargetEstimate& model_world, const control::Pose2D& world_from_ego,
                const HeadAimer& aimer) const;
  // A look at `id` has ended (the head held the plan's angles for a few
  // frames); counts towards max_looks until the point becomes valid.
  void looked(FeatureId id, bool now_valid);
  void reset();   // e.g. after the robot moved: every point may be visible again
  int looks(FeatureId id) const { return looks_[id]; }

  // Where the model puts `id` now (world frame), seen or predicted.
  Vec2 predict(const TargetEstimate& model_world, FeatureId id) const;
  // The side line's length / width and length (px) in the image for a
  // camera at cam_ego (egocentric, z above the floor) looking near `id`
  // (the model's heading in the ego frame: heading_ego_rad); false when it
  // cannot be predicted (camera below the box top).
  bool sideInImage(const TargetEstimate& model_world, Vec2 point_ego, float heading_ego_rad, float cam_x,
                   float cam_y, float cam_z, float* aspect, float* px) const;

 private:
  TargetSpec spec_;
  ViewPlanParams params_;
  std::uint8_t looks_[kNumFeatures] = {};
};

}  // namespace hakobu::vision
