// How the simulated body really moves for a commanded walk (kinematic
// mode): the mean response fitted to the real ERS-7 measurements in
// walkcal/final3*.txt (control::WalkCalibration), plus a slowly varying
// error per axis whose spread is the fit's residual RMS.  The residuals of
// walkcal are per-run averages, so the error is an Ornstein-Uhlenbeck
// process (correlation time tau_s) rather than white noise per frame.
#pragma once

#include <cstdint>
#include <string>

#include "control/walk_calibration.h"
#include "control/walk_velocity.h"

namespace hakobu::sim {

struct WalkFit {
  control::WalkCalibration calibration;     // commanded -> mean achieved
  control::WalkCalFitReport report;
  double sigma[control::kNumWalkAxes] = {0, 0, 0};   // residual RMS (mm/s, mm/s, rad/s)
  std::size_t samples = 0;
  std::string source;                       // where it came from
};

// Fits every final3*.txt in dir; throws std::runtime_error naming the file
// and line on bad input, or when the directory holds none.
WalkFit fitWalkcal(const std::string& dir);
// When no measurements are at hand: the identity response with errors of
// the size walkcal shows (documented in the report as "built-in").
WalkFit defaultWalkFit();

class WalkModel {
 public:
  WalkModel(const WalkFit& fit, double noise_scale, std::uint64_t seed, double tau_s = 2.0);
  // The body velocity achieved over the next dt_s for this command.
  control::WalkVelocity achieved(const control::WalkVelocity& commanded, double dt_s);
  const WalkFit& fit() const { return fit_; }

 private:
  double gauss();
  WalkFit fit_;
  double scale_;
  double tau_s_;
  std::uint64_t rng_;
  double err_[control::kNumWalkAxes] = {0, 0, 0};   // current error, in units of sigma
};

}  // namespace hakobu::sim
