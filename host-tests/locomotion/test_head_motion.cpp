#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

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
  h.hold();
  const double held = h.current().pan;
  for (int i = 0; i < 10; ++i) h.step(q);
  EXPECT_EQ(h.current().pan, held);
}

// A scan looks at the near floor too: after the command's row, one sweep in
// each lower row, then the command's row again; each row sweeps the whole pan.
TEST(HeadMotion, ScanSweepsEachRowInTurn) {
  HeadMotion h;
  msg::HeadCommand c = angles(-0.1, 0, 0.05, 0.0);
  c.mode = msg::HeadCommand::kScan;
  ASSERT_TRUE(h.command(c));
  const HeadMotionParams p;
  // The head (tilt, nod) as the pan crosses the middle of each sweep.
  std::vector<std::pair<double, double>> rows;
  double q[ers7::kNumJoints] = {};
  double lo = 0, hi = 0;
  for (int i = 0; i < 3000 && rows.size() < 4; ++i) {
    const double before = h.current().pan;
    h.step(q);
    const double now = h.current().pan;
    lo = std::min(lo, now);
    hi = std::max(hi, now);
    if (i > 0 && (before < 0) != (now < 0)) rows.emplace_back(h.current().tilt, h.current().nod);
  }
  ASSERT_EQ(rows.size(), 4u);
  // From pan 0 the first sweep runs out to one end at the command's row;
  // the sweeps crossing the middle after it are the lower rows in order,
  // then the command's row, then the first lower row again.
  EXPECT_NEAR(rows[0].first, p.scan_rows[0][0], 1e-6);
  EXPECT_NEAR(rows[0].second, p.scan_rows[0][1], 1e-6);
  EXPECT_NEAR(rows[1].first, p.scan_rows[1][0], 1e-6);
  EXPECT_NEAR(rows[1].second, p.scan_rows[1][1], 1e-6);
  EXPECT_NEAR(rows[2].first, -0.1, 1e-6);
  EXPECT_NEAR(rows[2].second, 0.05, 1e-6);
  EXPECT_NEAR(rows[3].first, p.scan_rows[0][0], 1e-6);
  EXPECT_NEAR(hi, p.scan_pan_rad, 1e-9);
  EXPECT_NEAR(lo, -p.scan_pan_rad, 1e-9);
}
