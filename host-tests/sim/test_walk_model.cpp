// The kinematic walk's error model, fitted to the real walkcal measurements.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>

#include "tools/sim/walk_model.h"

using namespace hakobu;
using namespace hakobu::sim;

namespace {
std::string walkcal() { return std::string(HAKOBU_SHARED_DATA) + "/ers7/walkcal"; }
bool haveWalkcal() { return static_cast<bool>(std::ifstream(walkcal() + "/final3fs.txt")); }
}  // namespace

TEST(WalkModel, FitsTheRealMeasurements) {
  if (!haveWalkcal()) GTEST_SKIP() << "no walkcal at " << walkcal();
  WalkFit fit = fitWalkcal(walkcal());
  EXPECT_GT(fit.samples, 100u);
  const char* axes[3] = {"forward mm/s", "strafe mm/s", "turn rad/s"};
  for (int a = 0; a < 3; ++a) {
    std::printf("walkcal fit %-12s rows %3zu  rms commanded-vs-measured %7.3f  rms after fit %7.3f  max %7.3f\n",
                axes[a], fit.report.rows[a], fit.report.rms_uncalibrated[a], fit.report.rms_calibrated[a],
                fit.report.max_calibrated[a]);
    EXPECT_GT(fit.report.rows[a], 10u);
    EXPECT_LT(fit.report.rms_calibrated[a], fit.report.rms_uncalibrated[a]) << axes[a];
    EXPECT_GT(fit.sigma[a], 0.0);
  }
}

// GIVEN the fitted model WHEN the same command runs for many 2 s segments
// THEN the achieved speeds scatter around the fitted mean with the fitted RMS.
TEST(WalkModel, ErrorStatisticsMatchTheFit) {
  WalkFit fit = haveWalkcal() ? fitWalkcal(walkcal()) : defaultWalkFit();
  WalkModel m(fit, 1.0, 11, 0.5);
  control::WalkVelocity cmd{120, 0, 0};
  control::WalkVelocity mean = fit.calibration.predict(cmd);
  double sum = 0, sum2 = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    double e = m.achieved(cmd, 0.008).vx_mm_s - mean.vx_mm_s;
    sum += e;
    sum2 += e * e;
  }
  double rms = std::sqrt(sum2 / n);
  EXPECT_NEAR(sum / n, 0.0, 0.25 * fit.sigma[0]);
  EXPECT_NEAR(rms, fit.sigma[0], 0.2 * fit.sigma[0]);
  // Standing still stays still.
  control::WalkVelocity zero;
  EXPECT_TRUE(control::isZero(m.achieved(zero, 0.008)));
}

TEST(WalkModel, MissingDirectoryIsReported) {
  EXPECT_THROW(fitWalkcal("/nonexistent/walkcal"), std::runtime_error);
}
