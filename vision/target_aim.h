// The view planner's head aimer over the ERS-7's head kinematics
// (control/head_kinematics.h): egocentric point -> body frame (body height,
// pitch and roll) -> head angles within the joint limits.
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
  AimStatus aim(float x_mm, float y_mm, float z_mm, AimAngles* out) const override;

 private:
  float height_mm_ = 105, pitch_rad_ = 0, roll_rad_ = 0;
};

}  // namespace hakobu::vision
