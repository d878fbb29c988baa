// The kinematic walk's error model, fitted to the real walkcal measurements:
// per-axis gain errors in proportion to the commanded speeds, fitted only
// from the files that measured each axis, slowly varying (OU, tau).
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include "control/odometry.h"
#include "tools/sim/walk_model.h"

using namespace hakobu;
using namespace hakobu::sim;

namespace {
std::string walkcal() { return std::string(HAKOBU_SHARED_DATA) + "/ers7/walkcal"; }
bool haveWalkcal() { return static_cast<bool>(std::ifstream(walkcal() + "/final3fs.txt")); }

// Walks `cmd` for t_s in 8 ms frames; returns the pose reached from the origin.
control::Pose2D walkFor(WalkModel& m, const control::WalkVelocity& cmd, double t_s) {
  const double dt = 0.008;
  control::Pose2D p{0, 0, 0};
  const int frames = static_cast<int>(std::lround(t_s / dt));
  for (int i = 0; i < frames; ++i) p = control::integrateVelocity(p, m.achieved(cmd, dt), dt);
  return p;
}

// Var of the integral over [0, T] of a stationary unit OU process.
double ouIntegralVariance(double tau, double t) { return 2 * tau * (t - tau * (1 - std::exp(-t / tau))); }

// A temporary walkcal directory written by the test.
struct TempDir {
  std::string path;
  TempDir() {
    char tmpl[] = "/tmp/walkcal_test_XXXXXX";
    path = mkdtemp(tmpl);
  }
  ~TempDir() {
    for (const char* f : {"final3fs.txt", "final3fr.txt", "final3sr.txt", "final3rr.txt", "final3bs.txt", "final3br.txt"})
      std::remove((path + "/" + f).c_str());
    rmdir(path.c_str());
  }
  void write(const char* name, const std::string& text) const { std::ofstream(path + "/" + name) << text; }
};
}  // namespace

TEST(WalkModel, FitsTheRealMeasurements) {
  if (!haveWalkcal()) GTEST_SKIP() << "no walkcal at " << walkcal();
  WalkFit fit = fitWalkcal(walkcal());
  EXPECT_EQ(fit.samples, 114u);
  const char* axes[3] = {"forward mm/s", "strafe mm/s", "turn rad/s"};
  // Rows per axis: only the files that measured it (fs 24 + bs 20 + fr 12 +
  // br 12 forward; fs + bs + sr 25 strafe; fr + br + rr 21 + sr turn).
  const std::size_t rows[3] = {68, 69, 70};
  for (int a = 0; a < 3; ++a) {
    std::printf("walkcal fit %-12s rows %3zu  rms commanded-vs-measured %7.3f  after fit %7.3f  "
                "k per vx %.5f per vy %.5f per omega %.5f\n",
                axes[a], fit.report.rows[a], fit.report.rms_uncalibrated[a], fit.report.rms_calibrated[a],
                fit.k[a][0], fit.k[a][1], fit.k[a][2]);
    EXPECT_EQ(fit.report.rows[a], rows[a]) << axes[a];
    EXPECT_LT(fit.report.rms_calibrated[a], fit.report.rms_uncalibrated[a]) << axes[a];
    for (int b = 0; b < 3; ++b) EXPECT_GE(fit.k[a][b], 0.0);
  }
  // Each axis' own gain error is a few to ten percent of the speed.
  EXPECT_GT(fit.k[0][0], 0.03);
  EXPECT_LT(fit.k[0][0], 0.15);
  EXPECT_GT(fit.k[1][1], 0.03);
  EXPECT_LT(fit.k[1][1], 0.15);
  EXPECT_GT(fit.k[2][2], 0.03);
  EXPECT_LT(fit.k[2][2], 0.15);
  // Walking straight at 120 mm/s: the turn error fitted from fr/br is far
  // below the all-files turn residual (0.074 rad/s) the old model applied.
  double s[3];
  walkErrorSigma(fit, {120, 0, 0}, s);
  std::printf("straight at 120 mm/s: error sigma forward %.2f mm/s, strafe %.2f mm/s, turn %.4f rad/s\n", s[0], s[1],
              s[2]);
  EXPECT_GT(s[2], 0.005);
  EXPECT_LT(s[2], 0.035);
  // The variance model reproduces the residuals' mean square over each
  // axis' rows (within 30 %): the fit is of the right size, not just shape.
  for (int a = 0; a < 3; ++a) {
    double model_ms = 0;
    int n = 0;
    const char* names[6] = {"final3fs.txt", "final3bs.txt", "final3fr.txt", "final3br.txt", "final3sr.txt", "final3rr.txt"};
    for (const char* f : names) {
      const std::string path = walkcal() + "/" + f;
      if (!(control::walkCalMeasuredAxes(path.c_str()) & control::axisBit(static_cast<control::WalkAxis>(a)))) continue;
      std::ifstream in(path);
      double v[6];
      while (in >> v[0] >> v[1] >> v[2] >> v[3] >> v[4] >> v[5]) {
        double sg[3];
        walkErrorSigma(fit, {v[3], v[4], v[5]}, sg);
        model_ms += sg[a] * sg[a];
        ++n;
      }
    }
    ASSERT_EQ(static_cast<std::size_t>(n), rows[a]);
    const double model_rms = std::sqrt(model_ms / n);
    EXPECT_NEAR(model_rms, fit.sigma[a], 0.3 * fit.sigma[a]) << axes[a];
  }
}

// GIVEN walkcal files whose unmeasured columns hold nonsense WHEN fitted
// THEN each axis' error comes only from the files that measured it: a
// known 10 % forward gain error is found, and the straight/sideways file's
// (unmeasured) turn column does not leak into the turn error.
TEST(WalkModel, FitUsesOnlyTheFilesThatMeasureAnAxis) {
  TempDir dir;
  std::string fs, fr, sr, rr;
  char line[200];
  for (int i = 0; i < 24; ++i) {
    // Each command twice, 10 % over and 10 % under: the mean response is
    // exact, the residual is +-10 % of vx.
    const int j = i / 2;
    const double vx = 40 + 10 * j, vy = (j % 2 ? 1 : -1) * (20 + 6 * j), s = (i % 2 ? 1 : -1);
    // fs: forward 10 % error, strafe exact, turn column 9.9 (not measured).
    std::snprintf(line, sizeof line, "%g %g 9.9 %g %g 0.05\n", vx * (1 + 0.1 * s), vy, vx, vy);
    fs += line;
    const double om = 0.1 + 0.1 * j;
    // fr: forward 10 % error, turn exact, strafe column 999 (not measured).
    std::snprintf(line, sizeof line, "%g 999 %g %g 0 %g\n", vx * (1 - 0.1 * s), om, vx, om);
    fr += line;
    std::snprintf(line, sizeof line, "555 %g %g 0 %g %g\n", vy, om, vy, om);
    sr += line;
    std::snprintf(line, sizeof line, "777 777 %g 0 0 %g\n", -om, -om);
    rr += line;
  }
  dir.write("final3fs.txt", fs);
  dir.write("final3fr.txt", fr);
  dir.write("final3sr.txt", sr);
  dir.write("final3rr.txt", rr);
  WalkFit fit = fitWalkcal(dir.path);
  EXPECT_NEAR(fit.k[0][0], 0.1 * std::sqrt(48.0 / 44.0), 0.01);   // the 10 %, dof-corrected
  EXPECT_LT(fit.k[2][0], 1e-6);   // no turn error: the 9.9 in fs was not a measurement
  EXPECT_LT(fit.k[2][1], 1e-6);
  EXPECT_LT(fit.k[2][2], 1e-6);
  EXPECT_LT(fit.k[1][1], 1e-6);   // strafe exact where measured (the 999 and 555 ignored)
  EXPECT_LT(fit.k[1][0], 1e-6);
}

// GIVEN the fitted model WHEN the robot stands still (also after walking)
// THEN it does not drift at all.
TEST(WalkModel, StandingStillDoesNotDrift) {
  WalkFit fit = haveWalkcal() ? fitWalkcal(walkcal()) : defaultWalkFit();
  WalkModel m(fit, 1.0, 7);
  control::Pose2D p = walkFor(m, {}, 30.0);
  EXPECT_EQ(p.x, 0.0);
  EXPECT_EQ(p.y, 0.0);
  EXPECT_EQ(p.theta, 0.0);
  walkFor(m, {120, 30, 0.3}, 5.0);
  control::WalkVelocity v = m.achieved({}, 0.008);
  EXPECT_TRUE(control::isZero(v));
  p = walkFor(m, {}, 30.0);
  EXPECT_EQ(p.x, 0.0);
  EXPECT_EQ(p.theta, 0.0);
}

// GIVEN one command at two speeds WHEN run over many seeds THEN the error's
// spread doubles with the speed (in proportion), on each axis it touches.
TEST(WalkModel, ErrorScalesWithSpeed) {
  WalkFit fit = haveWalkcal() ? fitWalkcal(walkcal()) : defaultWalkFit();
  auto spread = [&](double speed) {
    double sx = 0, st = 0;
    const int n = 300;
    for (int seed = 0; seed < n; ++seed) {
      WalkModel m(fit, 1.0, 1000 + seed);
      control::WalkVelocity cmd{speed, 0, 0};
      control::WalkVelocity v = m.achieved(cmd, 0.008), mean = fit.calibration.predict(cmd);
      sx += (v.vx_mm_s - mean.vx_mm_s) * (v.vx_mm_s - mean.vx_mm_s);
      st += (v.omega_rad_s - mean.omega_rad_s) * (v.omega_rad_s - mean.omega_rad_s);
    }
    return std::make_pair(std::sqrt(sx / n), std::sqrt(st / n));
  };
  auto slow = spread(50), fast = spread(100);
  EXPECT_NEAR(fast.first / slow.first, 2.0, 1e-9);    // same seeds, same z: exactly proportional
  EXPECT_NEAR(fast.second / slow.second, 2.0, 1e-9);
  double s[3];
  walkErrorSigma(fit, {100, 0, 0}, s);
  EXPECT_NEAR(fast.first, s[0], 0.15 * s[0]);          // and of the fitted size
  EXPECT_NEAR(fast.second, s[2], 0.15 * s[2]);
  // A noise scale of 0 makes the walk exact (the eval's --walk-noise 0).
  WalkModel exact(fit, 0.0, 3);
  control::WalkVelocity v = exact.achieved({100, 20, 0.2}, 0.008), mean = fit.calibration.predict({100, 20, 0.2});
  EXPECT_EQ(v.vx_mm_s, mean.vx_mm_s);
  EXPECT_EQ(v.omega_rad_s, mean.omega_rad_s);
}

// GIVEN a fixed walk (forward 120 mm/s for 10 s, then a 90 deg turn in
// place) WHEN run with 400 seeds THEN the spread of the drift at the end is
// the fitted sigma integrated through the OU process (within 12 %).
TEST(WalkModel, DriftOverAFixedWalkMatchesTheFit) {
  WalkFit fit = haveWalkcal() ? fitWalkcal(walkcal()) : defaultWalkFit();
  const double tau = kDefaultWalkErrorTauS, t = 10.0, v = 120.0;
  double s[3];
  walkErrorSigma(fit, {v, 0, 0}, s);
  const control::WalkVelocity straight{v, 0, 0};
  const control::WalkVelocity mean = fit.calibration.predict(straight);
  const int n = 400;
  double sx = 0, sth = 0, sturn = 0;
  for (int seed = 0; seed < n; ++seed) {
    WalkModel m(fit, 1.0, 5000 + seed, tau);
    control::Pose2D p = walkFor(m, straight, t);
    sx += (p.x - mean.vx_mm_s * t) * (p.x - mean.vx_mm_s * t);
    sth += (p.theta - mean.omega_rad_s * t) * (p.theta - mean.omega_rad_s * t);
    // The turn: 1 rad/s for 1.5 s.
    WalkModel r(fit, 1.0, 9000 + seed, tau);
    const control::WalkVelocity turn{0, 0, 1.0};
    const double want = fit.calibration.predict(turn).omega_rad_s * 1.5;
    const double got = walkFor(r, turn, 1.5).theta;
    sturn += (got - want) * (got - want);
  }
  const double expect_x = s[0] * std::sqrt(ouIntegralVariance(tau, t));
  const double expect_th = s[2] * std::sqrt(ouIntegralVariance(tau, t));
  double st[3];
  walkErrorSigma(fit, {0, 0, 1.0}, st);
  const double expect_turn = st[2] * std::sqrt(ouIntegralVariance(tau, 1.5));
  const double got_x = std::sqrt(sx / n), got_th = std::sqrt(sth / n), got_turn = std::sqrt(sturn / n);
  std::printf("10 s straight at 120 mm/s: forward drift %.1f mm (expected %.1f), heading %.2f deg (expected %.2f); "
              "1.5 rad turn: %.2f deg (expected %.2f)\n",
              got_x, expect_x, got_th * 57.29578, expect_th * 57.29578, got_turn * 57.29578, expect_turn * 57.29578);
  EXPECT_NEAR(got_x, expect_x, 0.12 * expect_x);
  EXPECT_NEAR(got_th, expect_th, 0.12 * expect_th);
  EXPECT_NEAR(got_turn, expect_turn, 0.12 * expect_turn);
}

TEST(WalkModel, SameSeedSameWalk) {
  WalkFit fit = defaultWalkFit();
  WalkModel a(fit, 1.0, 42), b(fit, 1.0, 42), c(fit, 1.0, 43);
  control::Pose2D pa = walkFor(a, {100, 10, 0.1}, 3.0), pb = walkFor(b, {100, 10, 0.1}, 3.0),
                  pc = walkFor(c, {100, 10, 0.1}, 3.0);
  EXPECT_EQ(pa.x, pb.x);
  EXPECT_EQ(pa.y, pb.y);
  EXPECT_EQ(pa.theta, pb.theta);
  EXPECT_NE(pa.x, pc.x);
}

TEST(WalkModel, MissingDirectoryIsReported) {
  EXPECT_THROW(fitWalkcal("/nonexistent/walkcal"), std::runtime_error);
  EXPECT_THROW(WalkModel(defaultWalkFit(), 1.0, 1, 0.0), std::invalid_argument);
}
