#include <gtest/gtest.h>

#include <cmath>

#include "control/head_motion.h"

using namespace hakobu;
using namespace hakobu::control;

namespace {

constexpr double kDt = ers7::kMotionFramePeriodUs * 1e-6;

msg::HeadCommand angles(double tilt, double pan, double nod, double speed = 0) {
  msg::HeadCommand c{};
  c.mode = msg::HeadCommand::kAngles;
  c.tilt_rad = static_cast<float>(tilt);
  c.pan_rad = static_cast<float>(pan);
  c.nod_rad = static_cast<float>(nod);
  c.speed_rad_s = static_cast<float>(speed);
  return c;
}

// Steps n frames; false if any joint moved faster than `limit(j)` allows.
template <class Limit>
bool run(HeadMotion& h, int n, Limit limit) {
  double q[ers7::kNumJoints] = {};
  bool ok = true;
  HeadAngles last = h.current();
  for (int i = 0; i < n; ++i) {
    h.step(q);
    const HeadAngles& c = h.current();
    if (std::fabs(c.tilt - last.tilt) > limit(ers7::kHeadTilt) * kDt + 1e-12) ok = false;
    if (std::fabs(c.pan - last.pan) > limit(ers7::kHeadPan) * kDt + 1e-12) ok = false;
    if (std::fabs(c.nod - last.nod) > limit(ers7::kHeadNod) * kDt + 1e-12) ok = false;
    if (!headWithinLimits(c)) ok = false;
    if (q[ers7::kHeadTilt] != c.tilt || q[ers7::kHeadPan] != c.pan || q[ers7::kHeadNod] != c.nod) ok = false;
    last = c;
  }
  return ok;
}

}  // namespace

TEST(HeadMotion, ReachesAnglesAtTheCommandedSpeed) {
  HeadMotion h;
  ASSERT_TRUE(h.command(angles(-0.5, 1.0, 0.2, 1.0)));
  EXPECT_TRUE(run(h, 60, [](ers7::Joint) { return 1.0; }));
  EXPECT_LT(h.current().pan, 1.0);   // 1 rad at 1 rad/s takes a second
  EXPECT_TRUE(run(h, 80, [](ers7::Joint) { return 1.0; }));
  EXPECT_NEAR(h.current().tilt, -0.5, 1e-6);
  EXPECT_NEAR(h.current().pan, 1.0, 1e-6);
  EXPECT_NEAR(h.current().nod, 0.2, 1e-6);
  // Speed 0: each joint at its own limit (times the margin).
  ASSERT_TRUE(h.command(angles(0, -1.0, 0)));
  const double margin = HeadMotionParams{}.speed_margin;
  EXPECT_TRUE(run(h, 100, [&](ers7::Joint j) { return ers7::kJoints[j].max_speed_rad_s * margin; }));
  EXPECT_NEAR(h.current().pan, -1.0, 1e-9);
  EXPECT_EQ(h.clipped(), 0u);
}

TEST(HeadMotion, OutOfLimitTargetsAreClippedAndCounted) {
  HeadMotion h;
  ASSERT_TRUE(h.command(angles(0.5, 3.0, -1.0)));
  EXPECT_EQ(h.clipped(), 1u);
  EXPECT_TRUE(run(h, 200, [](ers7::Joint j) { return ers7::kJoints[j].max_speed_rad_s; }));
  EXPECT_DOUBLE_EQ(h.current().pan, ers7::kJoints[ers7::kHeadPan].max_rad);
  EXPECT_DOUBLE_EQ(h.current().tilt, ers7::kJoints[ers7::kHeadTilt].max_rad);
  EXPECT_DOUBLE_EQ(h.current().nod, ers7::kJoints[ers7::kHeadNod].min_rad);
  msg::HeadCommand bad = angles(NAN, 0, 0);
  EXPECT_FALSE(h.command(bad));
  bad = angles(0, 0, 0);
  bad.mode = 9;
  EXPECT_FALSE(h.command(bad));
  bad = angles(0, 0, 0, -1);
  EXPECT_FALSE(h.command(bad));
  EXPECT_EQ(h.rejected(), 3u);
}

TEST(HeadMotion, LooksAtAPointAndReportsUnreachableOnes) {
  HeadMotion h;
  msg::HeadCommand c{};
  c.mode = msg::HeadCommand::kLookAtPoint;
  c.point_mm[0] = 500;
  c.point_mm[1] = 150;
  c.point_mm[2] = -110;
  ASSERT_TRUE(h.command(c));
  EXPECT_TRUE(run(h, 200, [](ers7::Joint j) { return ers7::kJoints[j].max_speed_rad_s; }));
  EXPECT_LT(pointingError(h.current(), Eigen::Vector3d(500, 150, -110)), 1e-4);
  EXPECT_EQ(h.unreachable(), 0u);
  c.point_mm[0] = -400;   // behind the robot
  c.point_mm[1] = 0;
  c.point_mm[2] = 0;
  ASSERT_TRUE(h.command(c));
  EXPECT_EQ(h.unreachable(), 1u);
  EXPECT_TRUE(run(h, 200, [](ers7::Joint j) { return ers7::kJoints[j].max_speed_rad_s; }));
  EXPECT_TRUE(headWithinLimits(h.current()));
}

TEST(HeadMotion, ScanSweepsThePanBetweenItsLimits) {
  HeadMotion h;
  msg::HeadCommand c = angles(-0.3, 0, 0.1, 2.0);
  c.mode = msg::HeadCommand::kScan;
  ASSERT_TRUE(h.command(c));
  double lo = 0, hi = 0;
  double q[ers7::kNumJoints] = {};
  for (int i = 0; i < 800; ++i) {
    h.step(q);
    lo = std::min(lo, h.current().pan);
    hi = std::max(hi, h.current().pan);
  }
  EXPECT_NEAR(hi, HeadMotionParams{}.scan_pan_rad, 1e-9);
  EXPECT_NEAR(lo, -HeadMotionParams{}.scan_pan_rad, 1e-9);
  EXPECT_NEAR(h.current().tilt, -0.3, 1e-6);
  h.hold();
  const double held = h.current().pan;
  for (int i = 0; i < 10; ++i) h.step(q);
  EXPECT_EQ(h.current().pan, held);
}
