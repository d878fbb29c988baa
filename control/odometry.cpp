#include "control/odometry.h"

#include <cmath>

namespace hakobu::control {

Pose2D integrateVelocity(const Pose2D& p, const WalkVelocity& v, double dt) {
  const double dth = v.omega_rad_s * dt;
  double dx, dy;
  if (std::fabs(dth) < 1e-9) {
    dx = v.vx_mm_s * dt;
    dy = v.vy_mm_s * dt;
  } else {
    // Constant body velocity: the body-frame displacement is the integral of
    // R(w t) (vx, vy) over the frame.
    const double s = std::sin(dth) / v.omega_rad_s, c = (1 - std::cos(dth)) / v.omega_rad_s;
    dx = s * v.vx_mm_s - c * v.vy_mm_s;
    dy = c * v.vx_mm_s + s * v.vy_mm_s;
  }
  return p * Pose2D(dx, dy, dth);
}

OdometryNoise noiseFromFit(const WalkCalFitReport& r) {
  OdometryNoise n;
  const double fwd = r.mean_abs_measured[kAxisForward] > 0
                         ? r.rms_calibrated[kAxisForward] / r.mean_abs_measured[kAxisForward] : n.xy_per_mm;
  const double side = r.mean_abs_measured[kAxisStrafe] > 0
                          ? r.rms_calibrated[kAxisStrafe] / r.mean_abs_measured[kAxisStrafe] : n.xy_per_mm;
  n.xy_per_mm = fwd > side ? fwd : side;
  if (r.mean_abs_measured[kAxisTurn] > 0)
    n.theta_per_rad = r.rms_calibrated[kAxisTurn] / r.mean_abs_measured[kAxisTurn];
  return n;
}

DeadReckoning::DeadReckoning(const WalkCalibration& cal, const OdometryNoise& noise) : cal_(cal), noise_(noise) {}

void DeadReckoning::reset(const Pose2D& start) {
  pose_ = start;
  vel_ = WalkVelocity{};
  distance_mm_ = turned_rad_ = sigma_xy_ = sigma_theta_ = 0;
}

void DeadReckoning::setPosture(double height_mm, double pitch_rad, double roll_rad) {
  height_mm_ = height_mm;
  pitch_rad_ = pitch_rad;
  roll_rad_ = roll_rad;
}

void DeadReckoning::update(const WalkVelocity& executed, double dt) {
  if (!(dt > 0)) return;
  vel_ = isZero(executed) ? WalkVelocity{} : cal_.predict(executed);
  pose_ = integrateVelocity(pose_, vel_, dt);
  const double ds = std::hypot(vel_.vx_mm_s, vel_.vy_mm_s) * dt;
  const double dth = std::fabs(vel_.omega_rad_s * dt);
  distance_mm_ += ds;
  turned_rad_ += dth;
  sigma_theta_ += noise_.theta_per_rad * dth + noise_.theta_per_mm * ds;
  sigma_xy_ += noise_.xy_per_mm * ds + sigma_theta_ * ds;
}

void DeadReckoning::fill(msg::Odometry* out, std::uint64_t timestamp_us) const {
  *out = msg::Odometry{};
  out->timestamp_us = timestamp_us;
  out->x_mm = static_cast<float>(pose_.x);
  out->y_mm = static_cast<float>(pose_.y);
  out->theta_rad = static_cast<float>(pose_.theta);
  out->vx_mm_s = static_cast<float>(vel_.vx_mm_s);
  out->vy_mm_s = static_cast<float>(vel_.vy_mm_s);
  out->omega_rad_s = static_cast<float>(vel_.omega_rad_s);
  out->sigma_xy_mm = static_cast<float>(sigma_xy_);
  out->sigma_theta_rad = static_cast<float>(sigma_theta_);
  out->distance_mm = static_cast<float>(distance_mm_);
  out->body_height_mm = static_cast<float>(height_mm_);
  out->body_pitch_rad = static_cast<float>(pitch_rad_);
  out->body_roll_rad = static_cast<float>(roll_rad_);
}

}  // namespace hakobu::control
