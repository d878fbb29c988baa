// Dead reckoning from the executed walk, corrected by a walk calibration.
//
// The walk engine reports the body velocity it actually executed each
// motion frame (after its own slew and clipping; zero while standing).
// DeadReckoning maps it through the calibration (what that command really
// achieves) and integrates it in the odometry frame.  The uncertainty is a
// systematic-error model: a calibrated walk's speed error is a fraction of
// the speed, so position sigma grows linearly with the distance walked
// (plus what the heading sigma does to it), heading sigma with the angle
// turned and the distance walked.  Fractions come from the calibration
// residuals (noiseFromFit) or defaults.
#pragma once

#include <cstdint>

#include "control/pose2d.h"
#include "control/walk_calibration.h"
#include "control/walk_velocity.h"
#include "firmware/msg/Odometry.h"

namespace hakobu::control {

// The pose after walking body velocity v for dt seconds from p (exact for
// a constant body-frame velocity: a circular arc).
Pose2D integrateVelocity(const Pose2D& p, const WalkVelocity& v, double dt_s);

struct OdometryNoise {
  double xy_per_mm = 0.07;        // position sigma per mm walked (fraction)
  double theta_per_rad = 0.09;    // heading sigma per rad turned (fraction)
  double theta_per_mm = 0.0002;   // heading sigma per mm walked (rad/mm)
};

// Noise fractions from a calibration's residuals: residual RMS over mean speed.
OdometryNoise noiseFromFit(const WalkCalFitReport& report);

class DeadReckoning {
 public:
  explicit DeadReckoning(const WalkCalibration& cal = WalkCalibration{}, const OdometryNoise& noise = OdometryNoise{});

  void reset(const Pose2D& start = Pose2D{});
  void setCalibration(const WalkCalibration& cal) { cal_ = cal; }
  // One motion frame: `executed` is the walk engine's executed command.
  void update(const WalkVelocity& executed, double dt_s);
  void setPosture(double height_mm, double pitch_rad, double roll_rad);

  const Pose2D& pose() const { return pose_; }
  const WalkVelocity& velocity() const { return vel_; }   // calibrated (achieved) velocity
  double distance() const { return distance_mm_; }         // mm walked since reset
  double turned() const { return turned_rad_; }            // |rad| turned since reset
  double sigmaXy() const { return sigma_xy_; }             // mm
  double sigmaTheta() const { return sigma_theta_; }       // rad

  void fill(msg::Odometry* out, std::uint64_t timestamp_us) const;

 private:
  WalkCalibration cal_;
  OdometryNoise noise_;
  Pose2D pose_;
  WalkVelocity vel_;
  double distance_mm_ = 0, turned_rad_ = 0, sigma_xy_ = 0, sigma_theta_ = 0;
  double height_mm_ = 0, pitch_rad_ = 0, roll_rad_ = 0;
};

}  // namespace hakobu::control
