#include <gtest/gtest.h>

#include <cmath>

#include "control/leg_kinematics.h"
#include "hal/ers7/robot.h"

using namespace hakobu::control;
namespace ers7 = hakobu::ers7;
using ers7::Leg;

namespace {

constexpr Leg kLegs[4] = {ers7::kLeftFront, ers7::kRightFront, ers7::kLeftRear, ers7::kRightRear};

void expectVec(const Eigen::Vector3d& got, const Eigen::Vector3d& want, double tol) {
  EXPECT_LT((got - want).norm(), tol) << "got " << got.transpose() << " want " << want.transpose();
}

double lo(Leg l, int j) { return ers7::kJoints[ers7::legJoint(l, j)].min_rad; }
double hi(Leg l, int j) { return ers7::kJoints[ers7::legJoint(l, j)].max_rad; }

// By hand from the left-front DH rows at all-zero angles:
//   fixed  Tx 65, then z turns to body -y         -> (65, 0, 0)
//   rotator d = -62.5 along body -y               -> (65, 62.5, 0)   (shoulder)
//   elevator d = 9 along body +x, a = 69.5 down   -> (74, 62.5, -69.5) (knee)
//   knee   d = -4.7 along body -y: y = 67.2; a = 70.1646 at theta = -0.07122
//          from straight down, toward the rear    -> (74 - a sin 0.07122, 67.2, -69.5 - a cos 0.07122)
//                                                  = (69.007, 67.2, -139.487)
// Left rear likewise with theta = -0.26686 turned toward the front:
//          (-74 + a sin 0.26686, 67.2, -69.5 - a cos 0.26686) = (-55.497, 67.2, -137.181).
// Right legs: y negated.  ERS7.md rounds these to (69.0, 67.2, -139.5) and
// (-55.5, 67.2, -137.2).
TEST(LegFk, AllZeroHandComputed) {
  const double a3 = 70.1646;
  const Eigen::Vector3d lf(74.0 - a3 * std::sin(0.07122), 67.2, -69.5 - a3 * std::cos(0.07122));
  const Eigen::Vector3d lr(-74.0 + a3 * std::sin(0.26686), 67.2, -69.5 - a3 * std::cos(0.26686));
  const Eigen::Vector3d flip(1, -1, 1);
  expectVec(pawInBody(ers7::kLeftFront, {}), lf, 1e-9);
  expectVec(pawInBody(ers7::kRightFront, {}), lf.cwiseProduct(flip), 1e-9);
  expectVec(pawInBody(ers7::kLeftRear, {}), lr, 1e-9);
  expectVec(pawInBody(ers7::kRightRear, {}), lr.cwiseProduct(flip), 1e-9);
  expectVec(pawInBody(ers7::kLeftFront, {}), {69.0, 67.2, -139.5}, 0.02);
  expectVec(pawInBody(ers7::kLeftRear, {}), {-55.5, 67.2, -137.2}, 0.02);
  expectVec(bodyFromLegLink(ers7::kLeftFront, {}, 1).translation(), {65, 62.5, 0}, 1e-9);
  expectVec(bodyFromLegLink(ers7::kLeftFront, {}, 2).translation(), {74, 62.5, -69.5}, 1e-9);
  expectVec(bodyFromLegLink(ers7::kRightRear, {}, 2).translation(), {-74, -62.5, -69.5}, 1e-9);
}

// One joint at a time, by hand for the left front leg:
//   rotator q: the leg turns about the shoulder's y axis through (65, 62.5, 0);
//              the zero-pose paw (4.007, -, -139.487) relative to it swings forward:
//              x = 65 + 4.007 cos q + 139.487 sin q, z = 4.007 sin q - 139.487 cos q.
//   elevator q: about the x axis through the shoulder at height 0; the paw's
//              (y - 62.5, z) = (4.7, -139.487) turns out: y = 62.5 + 4.7 cos q + 139.487 sin q.
TEST(LegFk, OneJointHandComputed) {
  const Eigen::Vector3d zero = pawInBody(ers7::kLeftFront, {});
  const double dx = zero.x() - 65.0, dz = zero.z();
  for (double q : {-1.0, -0.3, 0.4, 1.2, 2.0}) {
    const Eigen::Vector3d p = pawInBody(ers7::kLeftFront, {q, 0, 0});
    EXPECT_NEAR(p.x(), 65.0 + dx * std::cos(q) - dz * std::sin(q), 1e-9);
    EXPECT_NEAR(p.y(), 67.2, 1e-9);
    EXPECT_NEAR(p.z(), dx * std::sin(q) + dz * std::cos(q), 1e-9);
  }
  for (double q : {-0.17, 0.5, 1.5}) {
    const Eigen::Vector3d p = pawInBody(ers7::kLeftFront, {0, q, 0});
    EXPECT_NEAR(p.x(), zero.x(), 1e-9);
    EXPECT_NEAR(p.y(), 62.5 + 4.7 * std::cos(q) - dz * std::sin(q), 1e-9);
    EXPECT_NEAR(p.z(), 4.7 * std::sin(q) + dz * std::cos(q), 1e-9);
  }
}

TEST(LegFk, SignsAndMirror) {
  for (Leg l : kLegs) {
    const Eigen::Vector3d z = pawInBody(l, {});
    // Positive rotator swings the paw out along x, away from the body's
    // middle: forward for the front legs, backward for the rear legs (the DH
    // table's rotator axes: body -y in front, +y at the rear).
    const double dx = pawInBody(l, {0.3, 0, 0}).x() - z.x();
    EXPECT_GT(ers7::isFront(l) ? dx : -dx, 20.0) << "rotator swings out";
    EXPECT_GT(std::abs(pawInBody(l, {0, 0.3, 0}).y()), std::abs(z.y())) << "elevator lifts out";
    EXPECT_GT(pawInBody(l, {0, 0, 0.8}).z(), z.z()) << "knee bend raises the paw";
  }
  const LegAngles a{0.4, 0.3, 0.9};
  const Eigen::Vector3d flip(1, -1, 1);
  expectVec(pawInBody(ers7::kRightFront, a), pawInBody(ers7::kLeftFront, a).cwiseProduct(flip), 1e-9);
  expectVec(pawInBody(ers7::kRightRear, a), pawInBody(ers7::kLeftRear, a).cwiseProduct(flip), 1e-9);
}

// IK -> FK round trips over a 6x6x6 grid spanning each leg's joint ranges.
class LegRoundTrip : public ::testing::TestWithParam<int> {};

TEST_P(LegRoundTrip, GridOverJointRanges) {
  const Leg leg = kLegs[GetParam()];
  const int n = 5;
  int checked = 0;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j)
      for (int k = 0; k <= n; ++k) {
        const LegAngles truth{lo(leg, 0) + (hi(leg, 0) - lo(leg, 0)) * i / n,
                              lo(leg, 1) + (hi(leg, 1) - lo(leg, 1)) * j / n,
                              lo(leg, 2) + (hi(leg, 2) - lo(leg, 2)) * k / n};
        const Eigen::Vector3d p = pawInBody(leg, truth);
        const LegIkResult seeded = legIk(leg, p, truth);
        ASSERT_EQ(seeded.status, LegIkStatus::kOk) << i << j << k;
        EXPECT_LT(seeded.error_mm, 1e-6);
        EXPECT_NEAR(seeded.angles.rotator, truth.rotator, 1e-6) << i << j << k;
        EXPECT_NEAR(seeded.angles.elevator, truth.elevator, 1e-6) << i << j << k;
        EXPECT_NEAR(seeded.angles.knee, truth.knee, 1e-6) << i << j << k;
        const LegIkResult unseeded = legIk(leg, p);
        ASSERT_EQ(unseeded.status, LegIkStatus::kOk);
        EXPECT_TRUE(legWithinLimits(leg, unseeded.angles, 0.0));
        EXPECT_LT((pawInBody(leg, unseeded.angles) - p).norm(), 1e-6);
        ++checked;
      }
  EXPECT_EQ(checked, 216);
}

INSTANTIATE_TEST_SUITE_P(EachLeg, LegRoundTrip, ::testing::Range(0, 4));

// The default seed picks the standing branch: a paw a little above its
// zero-angle position is reached with the knee bent positively.
TEST(LegIk, DefaultSeedPrefersStandingBranch) {
  for (Leg l : kLegs) {
    const LegAngles stand{0.1, 0.05, 0.6};
    const LegIkResult r = legIk(l, pawInBody(l, stand));
    ASSERT_EQ(r.status, LegIkStatus::kOk);
    EXPECT_NEAR(r.angles.knee, stand.knee, 1e-6);
    EXPECT_NEAR(r.angles.rotator, stand.rotator, 1e-6);
  }
}

double bruteForceNearest(Leg leg, const Eigen::Vector3d& p) {
  double best = 1e300;
  const int n = 14;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j)
      for (int k = 0; k <= n; ++k) {
        const LegAngles a{lo(leg, 0) + (hi(leg, 0) - lo(leg, 0)) * i / n,
                          lo(leg, 1) + (hi(leg, 1) - lo(leg, 1)) * j / n,
                          lo(leg, 2) + (hi(leg, 2) - lo(leg, 2)) * k / n};
        best = std::min(best, (pawInBody(leg, a) - p).norm());
      }
  return best;
}

struct UnreachableLeg { const char* what; int leg; Eigen::Vector3d p; LegIkStatus status; };
// Readable test parameters (gtest prints unknown structs as raw bytes).
static void PrintTo(const UnreachableLeg& c, std::ostream* os) { *os << c.what; }
class LegUnreachable : public ::testing::TestWithParam<UnreachableLeg> {};

TEST_P(LegUnreachable, ReportedWithNearestReachablePose) {
  const UnreachableLeg c = GetParam();
  const Leg leg = kLegs[c.leg];
  const LegIkResult r = legIk(leg, c.p);
  EXPECT_EQ(r.status, c.status) << c.what << ": " << legIkStatusName(r.status);
  EXPECT_TRUE(legWithinLimits(leg, r.angles, 0.0));
  EXPECT_GT(r.error_mm, 0.1);
  EXPECT_NEAR(r.error_mm, (pawInBody(leg, r.angles) - c.p).norm(), 1e-9);
  EXPECT_LE(r.error_mm, bruteForceNearest(leg, c.p) + 1e-3) << c.what;
}

// Points made by FK from angles outside the limits are reachable only there.
Eigen::Vector3d fk(int leg, double q1, double q2, double q3) { return pawInBody(kLegs[leg], {q1, q2, q3}); }

INSTANTIATE_TEST_SUITE_P(Table, LegUnreachable, ::testing::Values(
    UnreachableLeg{"far ahead", 0, {400, 60, -50}, LegIkStatus::kOutOfReach},
    UnreachableLeg{"far below", 3, {-65, -62.5, -300}, LegIkStatus::kOutOfReach},
    UnreachableLeg{"inside the shoulder", 1, {65, -62.5, 0}, LegIkStatus::kOutOfReach},
    UnreachableLeg{"elevator far inward", 0, fk(0, 0.0, -0.9, 0.3), LegIkStatus::kJointLimits},
    UnreachableLeg{"knee bent backwards", 2, fk(2, 0.2, 0.3, -1.6), LegIkStatus::kJointLimits}));

TEST(LegIk, NonFiniteInput) {
  const LegIkResult r = legIk(ers7::kLeftFront, Eigen::Vector3d(NAN, 0, 0));
  EXPECT_EQ(r.status, LegIkStatus::kOutOfReach);
  EXPECT_TRUE(legWithinLimits(ers7::kLeftFront, r.angles, 0.0));
}

LegSet standing() { return LegSet{}; }

// All-zero angles: the four paws are coplanar (front pair at z = -139.487,
// rear pair at -137.181, x = 69.007 and -55.497).  The floor in the body's
// x-z plane has slope m = (-139.487 + 137.181) / (69.007 + 55.497) =
// -0.018522, passing z = -138.209 at x = 0, so the body origin is
// 138.209 * cos(atan m) = 138.185 above it, nose up by atan(0.018522) = 1.061 deg.
TEST(Posture, StandingHandComputed) {
  const BodyPosture p = bodyPosture(standing());
  ASSERT_EQ(p.status, PostureStatus::kOk);
  const Eigen::Vector3d f = pawInBody(ers7::kLeftFront, {}), r = pawInBody(ers7::kLeftRear, {});
  const double m = (f.z() - r.z()) / (f.x() - r.x());
  const double z0 = f.z() - m * f.x();
  EXPECT_NEAR(m, -0.018522, 1e-5);
  EXPECT_NEAR(p.height_mm, -z0 * std::cos(std::atan(m)), 1e-9);
  EXPECT_NEAR(p.height_mm, 138.185, 2e-3);
  EXPECT_NEAR(p.pitch_rad, -std::atan(m), 1e-9);
  EXPECT_NEAR(p.roll_rad, 0.0, 1e-12);
  EXPECT_EQ(p.support_mask, 0x0f);   // all four paws on the plane
}

void expectOnGround(const BodyPosture& p) {
  const Eigen::Isometry3d e = egoFromBody(p);
  for (int l = 0; l < 4; ++l) {
    const double z = (e * p.paws_body[l]).z();
    if (p.support_mask & (1u << l)) {
      EXPECT_NEAR(z, 0.0, 1e-9) << "support leg " << l;
    } else {
      EXPECT_GT(z, -1e-6) << "leg " << l << " below the ground";
    }
  }
  EXPECT_NEAR((e.linear() * Eigen::Vector3d::UnitX()).y(), 0.0, 1e-12);
  EXPECT_NEAR((e * Eigen::Vector3d::Zero()).z(), p.height_mm, 1e-9);
}

struct PostureCase { const char* what; LegAngles lf, rf, lr, rr; int pitch_sign, roll_sign; };
// Readable test parameters (gtest prints unknown structs as raw bytes).
static void PrintTo(const PostureCase& c, std::ostream* os) { *os << c.what; }
class PostureTable : public ::testing::TestWithParam<PostureCase> {};

TEST_P(PostureTable, SignsAndGroundContact) {
  const PostureCase c = GetParam();
  LegSet s;
  s.legs[ers7::kLeftFront] = c.lf; s.legs[ers7::kRightFront] = c.rf;
  s.legs[ers7::kLeftRear] = c.lr; s.legs[ers7::kRightRear] = c.rr;
  const BodyPosture p = bodyPosture(s);
  ASSERT_EQ(p.status, PostureStatus::kOk) << c.what;
  expectOnGround(p);
  const BodyPosture ref = bodyPosture(standing());
  if (c.pitch_sign) {
    EXPECT_EQ((p.pitch_rad - ref.pitch_rad) > 0, c.pitch_sign > 0) << c.what;
  }
  if (c.roll_sign) {
    EXPECT_EQ(p.roll_rad > 0, c.roll_sign > 0) << c.what;
  }
  EXPECT_GT(p.height_mm, 50.0);
}

INSTANTIATE_TEST_SUITE_P(Table, PostureTable, ::testing::Values(
    PostureCase{"front knees bent: nose down", {0, 0, 0.6}, {0, 0, 0.6}, {}, {}, -1, 0},
    PostureCase{"rear knees bent: nose up", {}, {}, {0, 0, 0.6}, {0, 0, 0.6}, 1, 0},
    PostureCase{"right knees bent: left side up", {}, {0, 0, 0.5}, {}, {0, 0, 0.5}, 0, 1},
    PostureCase{"left knees bent: left side down", {0, 0, 0.5}, {}, {0, 0, 0.5}, {}, 0, -1},
    PostureCase{"one paw lifted", {0.2, 0, 1.5}, {}, {}, {}, 0, 0},
    PostureCase{"walk-like", {0.3, 0.1, 0.9}, {-0.1, 0.05, 0.7}, {-0.4, 0.1, 1.0}, {0.1, 0.2, 0.8}, 0, 0}));

TEST(Posture, LiftedPawIsNotSupport) {
  LegSet s;
  s.legs[ers7::kLeftFront] = {0.2, 0.0, 1.5};
  const BodyPosture p = bodyPosture(s);
  ASSERT_EQ(p.status, PostureStatus::kOk);
  EXPECT_EQ(p.support_mask & (1u << ers7::kLeftFront), 0u);
  EXPECT_EQ(p.support_mask, 0x0e);
}

TEST(Posture, ContactMask) {
  LegSet s;
  s.legs[ers7::kLeftFront] = {0.0, 0.0, 1.0};
  // Three named feet define the plane even when the fourth is "below" it.
  const BodyPosture p = bodyPosture(s, 0x0e);
  ASSERT_EQ(p.status, PostureStatus::kOk);
  EXPECT_EQ(p.support_mask, 0x0e);
  EXPECT_EQ(bodyPosture(s, 0x03).status, PostureStatus::kTooFewContacts);
  EXPECT_EQ(bodyPosture(s, 0x00).status, PostureStatus::kTooFewContacts);
}

TEST(Posture, FromJointVector) {
  double q[ers7::kNumJoints] = {};
  q[ers7::kRRKnee] = 0.7;
  q[ers7::kLFRotator] = 0.2;
  const LegSet s = LegSet::fromJoints(q);
  EXPECT_EQ(s.legs[ers7::kRightRear].knee, 0.7);
  EXPECT_EQ(s.legs[ers7::kLeftFront].rotator, 0.2);
  EXPECT_EQ(s.legs[ers7::kRightFront].rotator, 0.0);
}

}  // namespace
