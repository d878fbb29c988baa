#include "vision/target_aim.h"

#include "control/frames.h"
#include "control/head_kinematics.h"
#include "control/head_motion.h"

namespace hakobu::vision {

AimStatus KinematicAimer::aimAt(float x_mm, float y_mm, float z_mm, AimAngles* out) const {
  const Eigen::Isometry3d ego_from_body = control::egoFromBody(height_mm_, pitch_rad_, roll_rad_);
  const Eigen::Vector3d p_body = ego_from_body.inverse() * Eigen::Vector3d(x_mm, y_mm, z_mm);
  const control::HeadIkResult r = control::lookAt(p_body, control::HeadMotionParams{}.look_at_tilt_rad);
  out->tilt_rad = static_cast<float>(r.angles.tilt);
  out->pan_rad = static_cast<float>(r.angles.pan);
  out->nod_rad = static_cast<float>(r.angles.nod);
  switch (r.status) {
    case control::HeadIkStatus::kOk: return AimStatus::kOk;
    case control::HeadIkStatus::kTooClose: return AimStatus::kTooClose;
    default: return AimStatus::kOutOfRange;
  }
}

bool KinematicAimer::cameraPosition(const AimAngles& a, float* x_mm, float* y_mm, float* z_mm) const {
  control::HeadAngles h;
  h.tilt = a.tilt_rad;
  h.pan = a.pan_rad;
  h.nod = a.nod_rad;
  const Eigen::Vector3d c =
      (control::egoFromBody(height_mm_, pitch_rad_, roll_rad_) * control::bodyFromCamera(h)).translation();
  *x_mm = static_cast<float>(c.x());
  *y_mm = static_cast<float>(c.y());
  *z_mm = static_cast<float>(c.z());
  return true;
}

}  // namespace hakobu::vision
