#include <gtest/gtest.h>

#include <cmath>

#include "control/head_kinematics.h"
#include "hal/ers7/robot.h"

using namespace hakobu::control;
namespace ers7 = hakobu::ers7;

namespace {

void expectVec(const Eigen::Vector3d& got, const Eigen::Vector3d& want, double tol) {
  EXPECT_LT((got - want).norm(), tol) << "got " << got.transpose() << " want " << want.transpose();
}

// By hand from the DH table in robot.h at tilt = pan = nod = 0:
//   fixed link: Tz 19.5, Tx 67.5      -> tilt axis at (67.5, 0, 19.5), along body y
//   pan link:   Tz 80 along body z    -> pan/nod joint at (67.5, 0, 99.5)
//   nod link:   a = 14.6, turned so its x points down -> (67.5, 0, 84.9)
//   camera:     d = 81.06 along the nod link's z = body +x -> (148.56, 0, 84.9)
// with camera x (image right) = body -y, camera y (image down) = body -z,
// camera z (optical axis) = body +x.
TEST(HeadFk, ZeroAnglesHandComputed) {
  const Eigen::Isometry3d c = bodyFromCamera(HeadAngles{});
  expectVec(c.translation(), {148.56, 0.0, 84.9}, 1e-9);
  expectVec(c.linear().col(0), {0, -1, 0}, 1e-12);
  expectVec(c.linear().col(1), {0, 0, -1}, 1e-12);
  expectVec(c.linear().col(2), {1, 0, 0}, 1e-12);
  expectVec(bodyFromHeadLink(HeadAngles{}, 0).translation(), {67.5, 0, 19.5}, 1e-9);
  expectVec(bodyFromHeadLink(HeadAngles{}, 2).translation(), {67.5, 0, 99.5}, 1e-9);
  expectVec(bodyFromHeadLink(HeadAngles{}, 3).translation(), {67.5, 0, 84.9}, 1e-9);
}

// One joint at a time, by hand: each joint turns the camera about its axis.
//   tilt a: about body y through (67.5, 0, 19.5); the camera is (81.06, 65.4)
//           ahead/above it in x-z; looking up by a turns (x, z) to
//           (x cos a - z sin a, x sin a + z cos a).
//   pan a:  about body z through x = 67.5; camera 81.06 ahead of it.
//   nod a:  about body y through (67.5, 0, 99.5); camera at (81.06, -14.6).
struct OneJointCase { int joint; double angle; };
// Readable test parameters (gtest prints unknown structs as raw bytes).
static void PrintTo(const OneJointCase& c, std::ostream* os) { *os << "joint " << c.joint << " at " << c.angle << " rad"; }
class HeadFkOneJoint : public ::testing::TestWithParam<OneJointCase> {};

TEST_P(HeadFkOneJoint, MatchesHandComputedRotation) {
  const OneJointCase k = GetParam();
  HeadAngles a;
  const double ca = std::cos(k.angle), sa = std::sin(k.angle);
  Eigen::Vector3d want, axis;
  if (k.joint == 0) {
    a.tilt = k.angle;
    want = {67.5 + 81.06 * ca - 65.4 * sa, 0.0, 19.5 + 81.06 * sa + 65.4 * ca};
    axis = {ca, 0.0, sa};
  } else if (k.joint == 1) {
    a.pan = k.angle;
    want = {67.5 + 81.06 * ca, 81.06 * sa, 84.9};
    axis = {ca, sa, 0.0};
  } else {
    a.nod = k.angle;
    want = {67.5 + 81.06 * ca + 14.6 * sa, 0.0, 99.5 + 81.06 * sa - 14.6 * ca};
    axis = {ca, 0.0, sa};
  }
  const Eigen::Isometry3d c = bodyFromCamera(a);
  expectVec(c.translation(), want, 1e-9);
  expectVec(c.linear().col(2), axis, 1e-12);
}

INSTANTIATE_TEST_SUITE_P(Table, HeadFkOneJoint, ::testing::Values(
    OneJointCase{0, -0.3}, OneJointCase{0, -1.309}, OneJointCase{1, 0.3}, OneJointCase{1, -1.5},
    OneJointCase{2, 0.3}, OneJointCase{2, -0.262}, OneJointCase{2, 0.785}));

TEST(HeadFk, SignsInWords) {
  // Positive tilt/nod look up, positive pan looks left.
  EXPECT_GT(bodyFromCamera(HeadAngles{0, 0, 0.3}).linear().col(2).z(), 0.0);
  EXPECT_LT(bodyFromCamera(HeadAngles{-0.3, 0, 0}).linear().col(2).z(), 0.0);
  EXPECT_GT(bodyFromCamera(HeadAngles{0, 0.3, 0}).linear().col(2).y(), 0.0);
}

TEST(HeadLimits, ClampAndCheck) {
  EXPECT_TRUE(headWithinLimits(HeadAngles{}));
  EXPECT_FALSE(headWithinLimits(HeadAngles{0.1, 0, 0}));
  const HeadAngles c = clampHead(HeadAngles{0.1, -3.0, 2.0});
  EXPECT_EQ(c.tilt, ers7::kJoints[ers7::kHeadTilt].max_rad);
  EXPECT_EQ(c.pan, ers7::kJoints[ers7::kHeadPan].min_rad);
  EXPECT_EQ(c.nod, ers7::kJoints[ers7::kHeadNod].max_rad);
}

// IK -> FK round trips over a grid spanning the three joint ranges: a point
// on the optical axis at several distances is centred again; with the true
// tilt preferred the very same angles come back.
class HeadRoundTrip : public ::testing::TestWithParam<std::tuple<int, int, int>> {};

TEST_P(HeadRoundTrip, LookAtRecoversAngles) {
  auto at = [](ers7::Joint j, int i) {
    return ers7::kJoints[j].min_rad + (ers7::kJoints[j].max_rad - ers7::kJoints[j].min_rad) * i / 4.0;
  };
  const HeadAngles truth{at(ers7::kHeadTilt, std::get<0>(GetParam())),
                         at(ers7::kHeadPan, std::get<1>(GetParam())),
                         at(ers7::kHeadNod, std::get<2>(GetParam()))};
  const Eigen::Isometry3d cam = bodyFromCamera(truth);
  for (double dist : {30.0, 250.0, 1000.0, 5000.0}) {
    const Eigen::Vector3d p = cam * Eigen::Vector3d(0, 0, dist);
    const HeadIkResult r = lookAt(p, truth.tilt);
    ASSERT_EQ(r.status, HeadIkStatus::kOk) << "dist " << dist;
    EXPECT_NEAR(r.angles.tilt, truth.tilt, 1e-9);
    EXPECT_NEAR(r.angles.pan, truth.pan, 1e-7);
    EXPECT_NEAR(r.angles.nod, truth.nod, 1e-7);
    EXPECT_LT(pointingError(r.angles, p), 1e-9);
    EXPECT_LT(r.error_rad, 1e-9);
    // With another preferred tilt the point is still centred, within limits.
    const HeadIkResult r2 = lookAt(p, 0.0);
    ASSERT_EQ(r2.status, HeadIkStatus::kOk);
    EXPECT_TRUE(headWithinLimits(r2.angles));
    EXPECT_LT(pointingError(r2.angles, p), 1e-8);
    const Eigen::Vector3d v = bodyFromCamera(r2.angles).inverse() * p;
    EXPECT_GT(v.z(), 0.0);   // in front of the lens
  }
}

INSTANTIATE_TEST_SUITE_P(Grid, HeadRoundTrip,
                         ::testing::Combine(::testing::Range(0, 5), ::testing::Range(0, 5),
                                            ::testing::Range(0, 5)));

// When the preferred tilt cannot centre the point, the nearest tilt that can
// is used: a point on the floor just ahead of the paws needs the neck down.
TEST(HeadIk, FallsBackToNearestFeasibleTilt) {
  const Eigen::Vector3d floor_near(200.0, 0.0, -140.0);
  const HeadIkResult r = lookAt(floor_near, 0.0);
  ASSERT_EQ(r.status, HeadIkStatus::kOk);
  EXPECT_LT(r.angles.tilt, 0.0);
  EXPECT_LT(r.error_rad, 1e-8);
  // It is the boundary: a slightly higher tilt cannot do it with nod in range.
  const HeadIkResult higher = lookAt(floor_near, r.angles.tilt + 0.01);
  EXPECT_NEAR(higher.angles.tilt, r.angles.tilt, 1e-6);
}

// Brute-force smallest pointing error over a grid of reachable angles.
double bruteForceBest(const Eigen::Vector3d& p) {
  double best = 1e9;
  const int n = 12;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j)
      for (int k = 0; k <= n; ++k) {
        auto at = [n](ers7::Joint jt, int s) {
          return ers7::kJoints[jt].min_rad + (ers7::kJoints[jt].max_rad - ers7::kJoints[jt].min_rad) * s / n;
        };
        best = std::min(best, pointingError(HeadAngles{at(ers7::kHeadTilt, i), at(ers7::kHeadPan, j),
                                                       at(ers7::kHeadNod, k)}, p));
      }
  return best;
}

struct UnreachableCase { const char* what; Eigen::Vector3d p; HeadIkStatus status; };
// Readable test parameters (gtest prints unknown structs as raw bytes).
static void PrintTo(const UnreachableCase& c, std::ostream* os) { *os << c.what; }
class HeadUnreachable : public ::testing::TestWithParam<UnreachableCase> {};

TEST_P(HeadUnreachable, ReportedWithNearestReachablePose) {
  const UnreachableCase c = GetParam();
  const HeadIkResult r = lookAt(c.p, 0.0);
  EXPECT_EQ(r.status, c.status) << c.what << ": " << headIkStatusName(r.status);
  EXPECT_TRUE(headWithinLimits(r.angles, 0.0)) << c.what;
  EXPECT_GT(r.error_rad, 1e-3) << c.what;
  EXPECT_NEAR(r.error_rad, pointingError(r.angles, c.p), 1e-12);
  // Nearest: no grid pose is clearly better.
  EXPECT_LE(r.error_rad, bruteForceBest(c.p) + 1e-4) << c.what;
}

INSTANTIATE_TEST_SUITE_P(Table, HeadUnreachable, ::testing::Values(
    UnreachableCase{"behind the robot", {-600.0, 0.0, 100.0}, HeadIkStatus::kUnreachable},
    UnreachableCase{"behind and to the right", {-300.0, -400.0, 0.0}, HeadIkStatus::kUnreachable},
    UnreachableCase{"straight up", {150.0, 0.0, 2000.0}, HeadIkStatus::kUnreachable},
    UnreachableCase{"under the chin", {120.0, 0.0, -20.0}, HeadIkStatus::kUnreachable},
    UnreachableCase{"on the tilt axis", {67.5, 0.0, 19.5}, HeadIkStatus::kTooClose},
    UnreachableCase{"at the lens", {148.56, 0.0, 84.9}, HeadIkStatus::kTooClose}));

TEST(HeadIk, NonFiniteInputIsUnreachableNotNaN) {
  const HeadIkResult r = lookAt(Eigen::Vector3d(NAN, 0, 0), -0.5);
  EXPECT_EQ(r.status, HeadIkStatus::kUnreachable);
  EXPECT_TRUE(headWithinLimits(r.angles, 0.0));
  EXPECT_FALSE(std::isnan(r.error_rad));
}

}  // namespace
