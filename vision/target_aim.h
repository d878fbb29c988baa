// The view planner's head aimer over the ERS-7's head kinematics
// (control/head_kinematics.h): egocentric point -> body frame (body height,
// pitch and roll) -> head angles within the joint limits, the neck tilted as
// the head motion tilts it for a look-at (control/head_motion.h, -0.35 rad)
// so that the nod keeps range to look down at near points.
#pragma once

#include "vision/target_view.h"

namespace hakobu::vision {

class KinematicAimer final : public HeadAimer {
 public:
  // The body's pose above the floor (from odometry / leg kinematics).
  void setBody(float height_mm, float pitch_rad, float roll_rad) {
    height_mm_ = height_mm;
    pitch_rad_ = pitch_rad;
    roll_rad_ = roll_rad;
  }
  // Inline, so that the class has no key function: code built with RTTI
  // (tools, sanitizer builds) emits its typeinfo itself.
  AimStatus aim(float x_mm, float y_mm, float z_mm, AimAngles* out) const override {
    return aimAt(x_mm, y_mm, z_mm, out);
  }
  bool cameraAt(const AimAngles& a, float* x_mm, float* y_mm, float* z_mm) const override {
    return cameraPosition(a, x_mm, y_mm, z_mm);
  }

 private:
  AimStatus aimAt(float x_mm, float y_mm, float z_mm, AimAngles* out) const;
  bool cameraPosition(const AimAngles& a, float* x_mm, float* y_mm, float* z_mm) const;
  float height_mm_ = 105, pitch_rad_ = 0, roll_rad_ = 0;
};

}  // namespace hakobu::vision
