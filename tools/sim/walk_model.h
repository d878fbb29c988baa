// How the simulated body really moves for a commanded walk (kinematic
// mode): the mean response fitted to the real ERS-7 measurements in
// walkcal/final3*.txt (control::WalkCalibration), plus an error that is
// proportional to the commanded speeds and zero when standing.
//
// What the data are.  Each walkcal row is one hand-timed run (Tekkotsu's
// interactive WalkCalibration: the walk runs at one command, the operator
// measures the displacement): columns 1-3 the run's mean forward, strafe and
// turn speed, 4-6 the command.  A file measures only the axes in its name
// (fs/bs forward+strafe, fr/br forward+turn, sr strafe+turn, rr turn); the
// operator tuned the command's third component to cancel drift on the
// unmeasured axis, which then reads 0.  So the turn column of fs/bs is not
// a measurement of the turn error (it is 0 by construction).
//
// The error model.  For each achieved axis a (forward, strafe, turn) and
// each command axis b (vx, vy, omega) a random gain error k_ab z_ab(t):
//   achieved_a = predict_a(cmd) + scale * sum_b k_ab * cmd_b * z_ab(t)
// where z_ab are independent unit Ornstein-Uhlenbeck processes with
// correlation time tau_s.  For a held command the error's variance is
// sum_b (k_ab cmd_b)^2: zero at rest, growing in proportion to the speeds.
// k_ab is fitted per axis a by non-negative least squares of the squared
// calibration residuals r_a^2 on cmd_b^2, over the rows of the files that
// measured axis a only (each axis' RMS residual is in `sigma` for the
// report), with the residuals' degrees of freedom corrected (n / (n - 4):
// the calibration fitted 4 gains per axis on the same rows).
//
// The cross terms are measured: forward error while strafing from fs/bs,
// turn error while walking forward from fr/br (turn measured, forward speed
// 50-174 mm/s, turn commands as small as 0.08 rad/s), turn while strafing
// from sr.  Fitted on the real files (hakobu sim --fit prints the RMS;
// host-tests/sim prints k):
//   forward:  0.060 per mm/s of vx, 0.113 per mm/s of vy, 0 per rad/s
//   strafe:   0.059 per mm/s of vx, 0.092 per mm/s of vy, 0 per rad/s
//   turn:     0.00016 rad/s per mm/s of vx (0.020 rad/s, 1.1 deg/s, walking
//             straight at 120 mm/s), 0.00053 per mm/s of vy, 0.079 per rad/s
// Translational error while turning in place fits to 0: the rr runs had
// forward and strafe tuned to keep the rotation centred (so they measure
// none) and fr/br/sr show none beyond their own axes' terms.  The earlier
// model applied the all-files turn RMS (0.074 rad/s) to every walk; the
// data put straight walking at about a quarter of that.  The residuals also
// hold the measurement's own errors (hand-started and stopped timing, the
// displacement and bearing read by eye: three fs rows read exactly 0
// forward), which scale with the speed like a gain error: the fitted k are
// an upper bound on the walk's own error.
//
// Correlation time.  The residuals are per-run means and vary smoothly with
// the command (e.g. forward at 81/108/139/170 mm/s: -10.7, -1.0, -0.1,
// +16.8 mm/s): they are mostly a systematic mismatch of the linear response,
// which persists for as long as the command is held, not per-step jitter.
// For the run means to scatter with the fitted spread, the error must stay
// correlated over at least one run (hand-timed walks over 1-2 m at
// 80-180 mm/s: several seconds; the files do not record the durations).
// An OU process with a tau shorter than the run would need a larger
// instantaneous spread for its run means to scatter as much (the earlier
// model, tau 2 s with the RMS as the spread, understated the drift over a
// run). The default tau is therefore 10 s (kDefaultWalkErrorTauS): the
// fitted spread holds for run-length walks; over much longer walks the
// error decorrelates (an extrapolation beyond the data).
//
// Deterministic: the same seed gives the same error sequence (xorshift64 +
// Box-Muller, no library random engines).
#pragma once

#include <cstdint>
#include <string>

#include "control/walk_calibration.h"
#include "control/walk_velocity.h"

namespace hakobu::sim {

constexpr double kDefaultWalkErrorTauS = 10.0;

struct WalkFit {
  control::WalkCalibration calibration;     // commanded -> mean achieved
  control::WalkCalFitReport report;
  // Residual RMS per axis over the files that measured it (mm/s, mm/s, rad/s).
  double sigma[control::kNumWalkAxes] = {0, 0, 0};
  // Error gain k[a][b]: standard deviation of the error on achieved axis a
  // per unit of command on axis b (a, b: forward, strafe, turn).
  double k[control::kNumWalkAxes][control::kNumWalkAxes] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
  std::size_t samples = 0;
  std::string source;                       // where it came from
};

// Fits every final3*.txt in dir; throws std::runtime_error naming the file
// and line on bad input, or when the directory holds none.
WalkFit fitWalkcal(const std::string& dir);
// When no measurements are at hand: the identity response with the error
// gains of the walkcal fit, rounded (the report says "built-in").
WalkFit defaultWalkFit();

// The error's standard deviation on each axis for a command held still.
void walkErrorSigma(const WalkFit& fit, const control::WalkVelocity& commanded, double out[control::kNumWalkAxes]);

class WalkModel {
 public:
  WalkModel(const WalkFit& fit, double noise_scale, std::uint64_t seed, double tau_s = kDefaultWalkErrorTauS);
  // The body velocity achieved over the next dt_s for this command.
  control::WalkVelocity achieved(const control::WalkVelocity& commanded, double dt_s);
  const WalkFit& fit() const { return fit_; }
  double tauS() const { return tau_s_; }

 private:
  double gauss();
  WalkFit fit_;
  double scale_;
  double tau_s_;
  std::uint64_t rng_;
  // Current gain errors, in units of k (unit stationary variance).
  double z_[control::kNumWalkAxes][control::kNumWalkAxes] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
};

}  // namespace hakobu::sim
