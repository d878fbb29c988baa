// The projection stage: a LineSet's segments (pixels) onto the plane of the
// box top (z = box height, egocentric frame), sorted by role.
#pragma once

#include <Eigen/Geometry>

#include "firmware/msg/LineSet.h"
#include "vision/camera_model.h"
#include "vision/target_model.h"
#include "vision/target_spec.h"

namespace hakobu::vision {

class LineProjector {
 public:
  virtual ~LineProjector() = default;
  // Projects the segments whose colour has a role in `roles` onto z = top_mm
  // using the head and leg angles recorded in `lines`; ends whose rays miss
  // the plane make the segment's end invalid (clipped at the horizon) or
  // drop the segment.  Returns the number of segments added to *out.
  virtual int project(const msg::LineSet& lines, const RoleTable& roles, float top_mm,
                      PlaneView* out) const = 0;
};

// The ERS-7's projection: camera pose from the head angles at exposure
// (control/head_kinematics.h), body height and attitude from the leg angles
// (control/leg_kinematics.h), rays through the calibrated, distorted camera
// (vision/camera_model.h) onto the box-top plane.  An end's uncertainty is
// the plane displacement of a pixel error of max(pixel_sigma, the segment's
// fit residual) at that end: range, viewing angle and pixel quality in one.
class CameraProjector final : public LineProjector {
 public:
  explicit CameraProjector(const CameraModel& camera = CameraModel(), float pixel_sigma = 0.7f)
      : camera_(camera), pixel_sigma_(pixel_sigma) {}
  // Inline, so that the class has no key function: code built with RTTI
  // (tools, sanitizer builds) emits its typeinfo itself.
  int project(const msg::LineSet& lines, const RoleTable& roles, float top_mm,
              PlaneView* out) const override {
    return projectLines(lines, roles, top_mm, out);
  }
  int projectLines(const msg::LineSet& lines, const RoleTable& roles, float top_mm,
                   PlaneView* out) const;
  // The camera's pose in the egocentric frame at the LineSet's exposure.
  static Eigen::Isometry3d egoFromCamera(const msg::LineSet& lines);

 private:
  CameraModel camera_;
  float pixel_sigma_;
};

}  // namespace hakobu::vision
