#include <gtest/gtest.h>

#include <cmath>

#include "control/odometry.h"
#include "hal/ers7/robot.h"

using namespace hakobu;
using namespace hakobu::control;

namespace {
constexpr double kDt = ers7::kMotionFramePeriodUs * 1e-6;
}

TEST(Odometry, IntegrationIsExactForConstantVelocity) {
  // Forward at v while turning at w traces a circle of radius v / w.
  const WalkVelocity v{100, 0, 0.5};
  Pose2D p;
  for (int i = 0; i < 1000; ++i) p = integrateVelocity(p, v, kDt);   // 8 s
  const double th = 0.5 * 8.0, r = 100 / 0.5;
  EXPECT_NEAR(p.x, r * std::sin(th), 1e-6);
  EXPECT_NEAR(p.y, r * (1 - std::cos(th)), 1e-6);
  EXPECT_NEAR(angleDiff(p.theta, th), 0, 1e-9);
  // One big step equals many small ones (exact arc, not Euler).
  const Pose2D q = integrateVelocity(Pose2D(), {50, 30, -0.8}, 2.0);
  Pose2D r2;
  for (int i = 0; i < 250; ++i) r2 = integrateVelocity(r2, {50, 30, -0.8}, kDt);
  EXPECT_TRUE(nearlyEqual(q, r2, 1e-6, 1e-9));
  // Sideways in the body frame after a quarter turn is -x in the world.
  const Pose2D s = integrateVelocity(Pose2D(0, 0, 1.5707963267948966), {0, 100, 0}, 1.0);
  EXPECT_NEAR(s.x, -100, 1e-9);
  EXPECT_NEAR(s.y, 0, 1e-9);
}

TEST(Odometry, CalibrationIsAppliedToTheExecutedWalk) {
  // A walk that achieves 80 % of forward commands.
  WalkCalSample rows[24];
  for (int i = 0; i < 24; ++i) {
    const double c = (20.0 + 10 * (i / 6)) * (i % 2 ? -1 : 1);
    const int axis = (i / 2) % 3;
    WalkCalSample& r = rows[i];
    r = WalkCalSample{{0, 0, 0}, {0, 0, 0}, 7};
    const double scale = axis == 2 ? 0.01 : 1.0, gain = axis == 0 ? 0.8 : (axis == 1 ? 0.9 : 0.7);
    r.commanded[axis] = c * scale;
    r.measured[axis] = gain * c * scale;
  }
  WalkCalibration cal;
  WalkCalFitReport rep;
  ASSERT_TRUE(cal.fit(rows, 24, &rep));
  EXPECT_NEAR(cal.gain(kAxisForward, 0), 0.8, 0.02);
  DeadReckoning raw, calibrated(cal);
  for (int i = 0; i < 125; ++i) {
    raw.update({100, 0, 0}, kDt);
    calibrated.update({100, 0, 0}, kDt);
  }
  EXPECT_NEAR(raw.pose().x, 100, 1e-6);
  EXPECT_NEAR(calibrated.pose().x, 80, 2);
  EXPECT_NEAR(calibrated.velocity().vx_mm_s, 80, 2);
  EXPECT_NEAR(calibrated.distance(), calibrated.pose().x, 1.0);
}

TEST(Odometry, UncertaintyGrowsWithDistanceAndTurning) {
  DeadReckoning d;
  double last_xy = 0, last_th = 0;
  for (int i = 0; i < 500; ++i) {
    d.update({150, 0, i < 250 ? 0.0 : 0.6}, kDt);
    EXPECT_GE(d.sigmaXy(), last_xy);
    EXPECT_GE(d.sigmaTheta(), last_th);
    last_xy = d.sigmaXy();
    last_th = d.sigmaTheta();
  }
  EXPECT_NEAR(d.distance(), 150 * 4.0, 1e-6);
  EXPECT_GT(d.sigmaXy(), OdometryNoise{}.xy_per_mm * d.distance());
  EXPECT_GT(d.sigmaTheta(), OdometryNoise{}.theta_per_rad * 0.6 * 2.0);
  // Standing still adds nothing.
  const double s = d.sigmaXy();
  for (int i = 0; i < 100; ++i) d.update({0, 0, 0}, kDt);
  EXPECT_EQ(d.sigmaXy(), s);
  msg::Odometry m;
  d.fill(&m, 1234);
  EXPECT_EQ(m.timestamp_us, 1234u);
  EXPECT_FLOAT_EQ(m.sigma_xy_mm, static_cast<float>(s));
  EXPECT_FLOAT_EQ(m.x_mm, static_cast<float>(d.pose().x));
  EXPECT_EQ(m.vx_mm_s, 0.0f);
  d.reset(Pose2D(5, 6, 0.1));
  EXPECT_EQ(d.sigmaXy(), 0);
  EXPECT_EQ(d.pose().x, 5);
}

TEST(Odometry, NoiseFractionsComeFromTheFitResiduals) {
  WalkCalFitReport r;
  r.rms_calibrated[kAxisForward] = 10;
  r.mean_abs_measured[kAxisForward] = 100;
  r.rms_calibrated[kAxisStrafe] = 12;
  r.mean_abs_measured[kAxisStrafe] = 80;
  r.rms_calibrated[kAxisTurn] = 0.07;
  r.mean_abs_measured[kAxisTurn] = 0.7;
  const OdometryNoise n = noiseFromFit(r);
  EXPECT_NEAR(n.xy_per_mm, 0.15, 1e-12);
  EXPECT_NEAR(n.theta_per_rad, 0.1, 1e-12);
}
