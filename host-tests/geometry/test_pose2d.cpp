#include <gtest/gtest.h>

#include <cmath>

#include "control/pose2d.h"
#include "hal/ers7/robot.h"

using hakobu::control::angleDiff;
using hakobu::control::nearlyEqual;
using hakobu::control::normalizeAngle;
using hakobu::control::Pose2D;
using hakobu::ers7::kPi;

namespace {

struct AngleCase { double in, expected; };
// Readable test parameters (gtest prints unknown structs as raw bytes).
static void PrintTo(const AngleCase& c, std::ostream* os) { *os << "normalizeAngle(" << c.in << ") = " << c.expected; }

class NormalizeAngle : public ::testing::TestWithParam<AngleCase> {};

TEST_P(NormalizeAngle, MapsIntoHalfOpenRange) {
  const AngleCase c = GetParam();
  const double r = normalizeAngle(c.in);
  EXPECT_GT(r, -kPi);
  EXPECT_LE(r, kPi);
  EXPECT_NEAR(r, c.expected, 1e-12) << "in " << c.in;
}

INSTANTIATE_TEST_SUITE_P(Table, NormalizeAngle, ::testing::Values(
    AngleCase{0.0, 0.0}, AngleCase{1.0, 1.0}, AngleCase{-1.0, -1.0},
    AngleCase{kPi, kPi}, AngleCase{-kPi, kPi}, AngleCase{3 * kPi, kPi},
    AngleCase{-3 * kPi, kPi}, AngleCase{2 * kPi, 0.0}, AngleCase{-2 * kPi, 0.0},
    AngleCase{2 * kPi + 0.25, 0.25}, AngleCase{-2 * kPi - 0.25, -0.25},
    AngleCase{kPi + 0.1, -kPi + 0.1}, AngleCase{-kPi - 0.1, kPi - 0.1},
    AngleCase{100.0, 100.0 - 32 * kPi}, AngleCase{-100.0, -100.0 + 32 * kPi},
    AngleCase{1e-300, 1e-300}));

TEST(NormalizeAngleEdge, NaNStaysNaN) {
  EXPECT_TRUE(std::isnan(normalizeAngle(std::nan(""))));
  EXPECT_TRUE(std::isnan(normalizeAngle(INFINITY)));
}

TEST(AngleDiff, TakesTheShortWayRound) {
  EXPECT_NEAR(angleDiff(kPi - 0.1, -kPi + 0.1), -0.2, 1e-12);
  EXPECT_NEAR(angleDiff(-kPi + 0.1, kPi - 0.1), 0.2, 1e-12);
  EXPECT_NEAR(angleDiff(0.5, 0.2), 0.3, 1e-12);
}

TEST(Pose2D, ConstructorNormalises) {
  const Pose2D p(1, 2, 2 * kPi + 0.5);
  EXPECT_NEAR(p.theta, 0.5, 1e-12);
}

// Hand-computed: a pose at (100, 50) facing +y (90 deg) maps its own +x axis
// point (10, 0) to (100, 60) and its (0, 10) to (90, 50).
TEST(Pose2D, TransformHandComputed) {
  const Pose2D p(100, 50, kPi / 2);
  const Eigen::Vector2d a = p * Eigen::Vector2d(10, 0);
  const Eigen::Vector2d b = p * Eigen::Vector2d(0, 10);
  EXPECT_NEAR(a.x(), 100, 1e-9); EXPECT_NEAR(a.y(), 60, 1e-9);
  EXPECT_NEAR(b.x(), 90, 1e-9); EXPECT_NEAR(b.y(), 50, 1e-9);
  const Eigen::Vector2d back = p.inverseTransform(a);
  EXPECT_NEAR(back.x(), 10, 1e-9); EXPECT_NEAR(back.y(), 0, 1e-9);
}

// Hand-computed composition: a robot at (0, 100) facing +y walks 50 forward
// and turns left 90 deg (b in its own frame): it ends at (0, 150) facing -x.
TEST(Pose2D, ComposeHandComputed) {
  const Pose2D a(0, 100, kPi / 2);
  const Pose2D b(50, 0, kPi / 2);
  EXPECT_TRUE(nearlyEqual(a * b, Pose2D(0, 150, kPi), 1e-9, 1e-12));
  // And the other order: first the turn-and-walk of b, then a's offset.
  EXPECT_TRUE(nearlyEqual(b * a, Pose2D(-50, 0, kPi), 1e-9, 1e-12));
}

const Pose2D kPoses[] = {
    {0, 0, 0},          {100, 0, 0},        {0, -250, kPi / 2}, {-30.5, 12.25, -kPi / 3},
    {1e4, -2e4, 3.0},   {-7, 7, kPi},       {0.001, 0, -3.1},   {512, 384, 1e-9},
};

class PosePairs : public ::testing::TestWithParam<std::tuple<int, int>> {};

TEST_P(PosePairs, InverseComposeAndPointsAgree) {
  const Pose2D a = kPoses[std::get<0>(GetParam())];
  const Pose2D b = kPoses[std::get<1>(GetParam())];
  EXPECT_TRUE(nearlyEqual(a * a.inverse(), Pose2D(), 1e-9, 1e-12));
  EXPECT_TRUE(nearlyEqual(a.inverse() * a, Pose2D(), 1e-9, 1e-12));
  EXPECT_TRUE(nearlyEqual(a.inverse().inverse(), a, 1e-9, 1e-12));
  // (a*b) applied to a point = a applied to (b applied to it).
  const Eigen::Vector2d p(37.0, -11.0);
  const Eigen::Vector2d lhs = (a * b) * p;
  const Eigen::Vector2d rhs = a * (b * p);
  EXPECT_NEAR((lhs - rhs).norm(), 0.0, 1e-8);
  // relativeTo undoes compose.
  EXPECT_TRUE(nearlyEqual((a * b).relativeTo(a), b, 1e-8, 1e-12));
  // inverse of a product reverses the order.
  EXPECT_TRUE(nearlyEqual((a * b).inverse(), b.inverse() * a.inverse(), 1e-8, 1e-12));
  // The 3-D form agrees with the 2-D one.
  const Eigen::Vector3d q = (a.toIsometry3d() * b.toIsometry3d()) * Eigen::Vector3d(p.x(), p.y(), 5.0);
  EXPECT_NEAR(q.x(), lhs.x(), 1e-8);
  EXPECT_NEAR(q.y(), lhs.y(), 1e-8);
  EXPECT_NEAR(q.z(), 5.0, 1e-12);
  EXPECT_TRUE(nearlyEqual(Pose2D::fromIsometry3d(a.toIsometry3d(42.0)), a, 1e-9, 1e-12));
}

INSTANTIATE_TEST_SUITE_P(AllPairs, PosePairs,
                         ::testing::Combine(::testing::Range(0, 8), ::testing::Range(0, 8)));

TEST(Pose2D, FromIsometryDropsPitchAndRoll) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = (Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(-0.2, Eigen::Vector3d::UnitX())).toRotationMatrix();
  t.translation() = Eigen::Vector3d(5, 6, 7);
  const Pose2D p = Pose2D::fromIsometry3d(t);
  EXPECT_TRUE(nearlyEqual(p, Pose2D(5, 6, 0.7), 1e-12, 1e-12));
}

}  // namespace
