#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "control/head_kinematics.h"
#include "control/leg_kinematics.h"
#include "control/walk_engine.h"

using namespace hakobu;
using namespace hakobu::control;

namespace {

constexpr std::uint64_t kFrameUs = ers7::kMotionFramePeriodUs;

struct GaitRun {
  WalkEngine engine;
  double q[ers7::kNumJoints] = {};
  double prev[ers7::kNumJoints] = {};
  std::uint64_t t = 0;
  double max_speed_ratio = 0;   // fastest joint move / its speed limit
  double max_fk_error = 0;      // |FK(angles) - paw target|
  bool in_limits = true;

  explicit GaitRun(const WalkParams& p = WalkParams{}) : engine(p) {
    engine.step(t, q);
    for (int j = 0; j < ers7::kNumJoints; ++j) prev[j] = q[j];
  }
  void frames(int n, const WalkVelocity* cmd) {
    for (int i = 0; i < n; ++i) {
      t += kFrameUs;
      if (cmd) engine.setCommand(*cmd, t);
      engine.step(t, q);
      for (int j = ers7::kLFRotator; j < ers7::kNumJoints; ++j) {
        const ers7::JointInfo& info = ers7::kJoints[j];
        if (q[j] < info.min_rad - 1e-12 || q[j] > info.max_rad + 1e-12) in_limits = false;
        const double r = std::fabs(q[j] - prev[j]) / (info.max_speed_rad_s * WalkEngine::kFrameS);
        if (r > max_speed_ratio) max_speed_ratio = r;
        prev[j] = q[j];
      }
      for (int l = 0; l < static_cast<int>(ers7::kNumLegs); ++l) {
        const ers7::Leg leg = static_cast<ers7::Leg>(l);
        const int j0 = ers7::legJoint(leg, 0);
        LegAngles a;
        a.rotator = q[j0];
        a.elevator = q[j0 + 1];
        a.knee = q[j0 + 2];
        const double e = (pawInBody(leg, a) - engine.pawTarget(leg)).norm();
        if (e > max_fk_error) max_fk_error = e;
      }
    }
  }
  void walk(const WalkVelocity& v, double seconds) { frames(static_cast<int>(seconds / WalkEngine::kFrameS), &v); }
};

bool noClipping(const WalkCounters& c) {
  return c.clipped_strokes == 0 && c.ik_failures == 0 && c.clipped_joints == 0 && c.rate_limited == 0;
}

}  // namespace

TEST(WalkEngine, StanceIsReachableAndTheCameraSeesPastThePaws) {
  WalkEngine e;
  LegSet legs;
  for (int l = 0; l < static_cast<int>(ers7::kNumLegs); ++l) {
    const ers7::Leg leg = static_cast<ers7::Leg>(l);
    const LegIkResult r = legIk(leg, e.neutral(leg));
    EXPECT_EQ(r.status, LegIkStatus::kOk) << l;
    EXPECT_LT((pawInBody(leg, e.stanceAngles(leg)) - e.neutral(leg)).norm(), 1e-6);
    legs.legs[l] = e.stanceAngles(leg);
  }
  const BodyPosture posture = bodyPosture(legs);
  ASSERT_EQ(posture.status, PostureStatus::kOk);
  EXPECT_NEAR(posture.height_mm, 112, 6);
  EXPECT_LT(posture.pitch_rad, 0);                // nose down ...
  EXPECT_GT(posture.pitch_rad, ers7::deg(-10));   // ... a little
  // The head can centre floor points from 200 mm to 1.5 m ahead, and no paw
  // is then inside the field of view.
  const Eigen::Isometry3d body_from_ego = egoFromBody(posture).inverse();
  for (double ahead : {200.0, 400.0, 800.0, 1500.0}) {
    for (double side : {-300.0, 0.0, 300.0}) {
      const Eigen::Vector3d target = body_from_ego * Eigen::Vector3d(ahead, side, 0);
      const HeadIkResult head = lookAt(target, -0.3);
      EXPECT_EQ(head.status, HeadIkStatus::kOk) << ahead << " " << side;
      for (const Eigen::Vector3d& paw : posture.paws_body)
        EXPECT_GT(pointingError(head.angles, paw), 0.5 * std::hypot(ers7::kHorizontalFov, ers7::kVerticalFov))
            << ahead << " " << side;
    }
  }
}

TEST(WalkEngine, DiagonalLegsSwingTogetherAndStancePawsMoveWithTheGround) {
  GaitRun r;
  const WalkVelocity v{120, 0, 0};
  r.walk(v, 2.0);
  double worst_pair = 0, opposite = 0;
  Eigen::Vector3d last[ers7::kNumLegs];
  for (int l = 0; l < 4; ++l) last[l] = r.engine.pawTarget(static_cast<ers7::Leg>(l));
  int stance_samples = 0;
  for (int i = 0; i < 125; ++i) {
    r.frames(1, &v);
    const double lf = r.engine.pawTarget(ers7::kLeftFront).z() - r.engine.neutral(ers7::kLeftFront).z();
    const double rr = r.engine.pawTarget(ers7::kRightRear).z() - r.engine.neutral(ers7::kRightRear).z();
    const double rf = r.engine.pawTarget(ers7::kRightFront).z() - r.engine.neutral(ers7::kRightFront).z();
    worst_pair = std::max(worst_pair, std::fabs(lf - rr));
    opposite = std::max(opposite, std::min(lf, rf));   // never both lifted
    for (int l = 0; l < 4; ++l) {
      const ers7::Leg leg = static_cast<ers7::Leg>(l);
      const Eigen::Vector3d now = r.engine.pawTarget(leg);
      if (now.z() == r.engine.neutral(leg).z() && last[l].z() == r.engine.neutral(leg).z()) {
        EXPECT_NEAR((now.x() - last[l].x()) / WalkEngine::kFrameS, -120, 1e-6);
        ++stance_samples;
      }
      last[l] = now;
    }
  }
  EXPECT_LT(worst_pair, 1e-9);
  EXPECT_LT(opposite, 1e-9);
  EXPECT_GT(stance_samples, 200);
  EXPECT_NEAR(r.engine.executed().vx_mm_s, 120, 1e-9);
}

TEST(WalkEngine, IkOfThePawLocusMatchesFk) {
  for (WalkParams::Locus locus : {WalkParams::kHalfEllipse, WalkParams::kRectangle}) {
    WalkParams p;
    p.locus = locus;
    GaitRun r(p);
    r.walk({150, 40, 0.3}, 1.5);
    r.walk({-100, -60, -0.6}, 1.5);
    r.walk({0, 0, 1.5}, 1.5);
    EXPECT_LT(r.max_fk_error, 1e-3) << int(locus);
    EXPECT_TRUE(noClipping(r.engine.counters())) << int(locus);
  }
}

// Every command in the speed envelope (a grid over forward, sideways and
// turn, including the corners, scaled into the envelope by the engine),
// walked from a stand and stopped again: joints stay inside their limits
// and under their speed limits without the engine ever having to clip.
TEST(WalkEngine, SweepOfTheSpeedEnvelopeStaysInsideJointAndSpeedLimits) {
  for (WalkParams::Locus locus : {WalkParams::kHalfEllipse, WalkParams::kRectangle}) {
    WalkParams p;
    p.locus = locus;
    const int n = locus == WalkParams::kHalfEllipse ? 5 : 3;   // corners and mid-points
    double worst = 0;
    int commands = 0;
    for (int ix = 0; ix < n; ++ix)
      for (int iy = 0; iy < n; ++iy)
        for (int iw = 0; iw < n; ++iw) {
          const double f = 2.0 / (n - 1);
          const WalkVelocity v{(ix * f - 1) * ers7::kMaxForwardMmS, (iy * f - 1) * ers7::kMaxSidewaysMmS,
                               (iw * f - 1) * ers7::kMaxTurnRadS};
          GaitRun r(p);
          r.walk(v, 1.0);   // accelerate, then a full cycle at speed
          r.walk(WalkVelocity{}, 1.1);
          ++commands;
          EXPECT_TRUE(r.in_limits);
          EXPECT_TRUE(noClipping(r.engine.counters()))
              << "locus " << int(locus) << " cmd " << v.vx_mm_s << " " << v.vy_mm_s << " " << v.omega_rad_s
              << " strokes " << r.engine.counters().clipped_strokes << " ik " << r.engine.counters().ik_failures
              << " rate " << r.engine.counters().rate_limited;
          EXPECT_LE(r.max_speed_ratio, p.speed_margin + 1e-9);
          EXPECT_FALSE(r.engine.walking()) << "did not come to a stand";
          worst = std::max(worst, r.max_speed_ratio);
        }
    std::printf("gait sweep locus %d: %d commands, fastest joint at %.1f %% of its speed limit\n", int(locus),
                commands, 100 * worst);
  }
}

TEST(WalkEngine, RandomCommandChangesStaySmoothAndInsideLimits) {
  GaitRun r;
  std::srand(7);
  auto uni = [] { return 2.0 * std::rand() / RAND_MAX - 1.0; };
  for (int k = 0; k < 40; ++k) {
    const WalkVelocity v{uni() * 200, uni() * 160, uni() * 2.0};
    r.walk(v, 0.25 + 0.25 * (k % 3));
  }
  EXPECT_TRUE(r.in_limits);
  const WalkCounters& c = r.engine.counters();
  EXPECT_TRUE(noClipping(c)) << "strokes " << c.clipped_strokes << " ik " << c.ik_failures << " joints "
                             << c.clipped_joints << " rate " << c.rate_limited;
  EXPECT_LE(r.max_speed_ratio, r.engine.params().speed_margin + 1e-9);
  EXPECT_GT(c.clipped_commands, 0u);   // some were outside the envelope
}

TEST(WalkEngine, StartsAndStopsSmoothly) {
  GaitRun r;
  EXPECT_FALSE(r.engine.walking());
  r.frames(10, nullptr);
  EXPECT_FALSE(r.engine.walking());
  const WalkVelocity v{150, 0, 0};
  r.frames(1, &v);
  EXPECT_TRUE(r.engine.walking());
  EXPECT_NEAR(r.engine.executed().vx_mm_s, r.engine.params().accel_mm_s2 * WalkEngine::kFrameS, 1e-9);
  r.walk(v, 2.0);
  EXPECT_NEAR(r.engine.executed().vx_mm_s, 150, 1e-9);
  r.walk(WalkVelocity{}, 1.2);
  EXPECT_FALSE(r.engine.walking());
  for (int l = 0; l < 4; ++l) {
    const ers7::Leg leg = static_cast<ers7::Leg>(l);
    EXPECT_LT((r.engine.pawTarget(leg) - r.engine.neutral(leg)).norm(), 0.3) << l;
  }
  EXPECT_TRUE(noClipping(r.engine.counters()));
}

TEST(WalkEngine, OutOfEnvelopeCommandsAreClippedAndCounted) {
  WalkEngine e;
  e.setCommand({500, 0, 0}, 0);
  EXPECT_EQ(e.counters().clipped_commands, 1u);
  EXPECT_LE(e.target().vx_mm_s, ers7::kMaxForwardMmS);
  e.setCommand({NAN, 0, 0}, 0);
  EXPECT_EQ(e.counters().clipped_commands, 2u);
  EXPECT_TRUE(isZero(e.target()));
  e.setCommand({100, 0, 0}, 0);
  EXPECT_EQ(e.counters().clipped_commands, 2u);
  EXPECT_EQ(e.target().vx_mm_s, 100);
  // Forward at full speed while turning fast exceeds the paws' speed: scaled
  // down keeping the direction.
  bool clipped = false;
  const WalkVelocity c = e.clipToEnvelope({180, 0, 1.8}, &clipped);
  EXPECT_TRUE(clipped);
  EXPECT_NEAR(c.omega_rad_s / c.vx_mm_s, 0.01, 1e-12);
}

TEST(WalkEngine, EmergencyStopHoldsTheJointsFromTheNextFrame) {
  GaitRun r;
  const WalkVelocity v{160, 30, 0.4};
  r.walk(v, 1.37);
  double held[ers7::kNumJoints];
  for (int j = 0; j < ers7::kNumJoints; ++j) held[j] = r.q[j];
  r.engine.emergencyStop();
  r.frames(25, &v);   // commands keep coming: ignored
  for (int j = ers7::kLFRotator; j < ers7::kNumJoints; ++j) EXPECT_EQ(r.q[j], held[j]) << j;
  EXPECT_TRUE(isZero(r.engine.executed()));
  EXPECT_TRUE(r.engine.stopped());
  r.engine.release();
  r.walk(WalkVelocity{}, 1.5);
  EXPECT_FALSE(r.engine.walking());
  EXPECT_TRUE(r.in_limits);
  EXPECT_LE(r.max_speed_ratio, r.engine.params().speed_margin + 1e-9);
}

TEST(WalkEngine, WatchdogStopsAWalkWhoseCommandsStop) {
  GaitRun r;
  const WalkVelocity v{150, 0, 0};
  r.frames(1, &v);                         // one command, then silence
  r.frames(25, nullptr);                   // 200 ms: still walking
  EXPECT_NEAR(r.engine.target().vx_mm_s, 150, 1e-9);
  EXPECT_EQ(r.engine.counters().watchdog_stops, 0u);
  r.frames(10, nullptr);                   // past 250 ms
  EXPECT_EQ(r.engine.counters().watchdog_stops, 1u);
  EXPECT_TRUE(isZero(r.engine.target()));
  r.frames(150, nullptr);
  EXPECT_FALSE(r.engine.walking());
  EXPECT_EQ(r.engine.counters().watchdog_stops, 1u);
  // Configurable: with the watchdog off the walk goes on.
  WalkParams p;
  p.watchdog_us = 0;
  GaitRun q(p);
  q.frames(1, &v);
  q.frames(200, nullptr);
  EXPECT_TRUE(q.engine.walking());
  EXPECT_NEAR(q.engine.executed().vx_mm_s, 150, 1e-9);
}

TEST(WalkEngine, FromAnyPostureTheLegsReachTheStanceAtTheirSpeedLimits) {
  GaitRun r;
  double lying[ers7::kNumJoints] = {};
  for (int l = 0; l < 4; ++l) {
    lying[ers7::legJoint(static_cast<ers7::Leg>(l), 0)] = ers7::isFront(static_cast<ers7::Leg>(l)) ? 1.2 : -1.2;
    lying[ers7::legJoint(static_cast<ers7::Leg>(l), 2)] = 0.3;
  }
  r.engine.reset(lying);
  for (int j = 0; j < ers7::kNumJoints; ++j) r.prev[j] = lying[j];
  r.frames(150, nullptr);
  EXPECT_GT(r.engine.counters().rate_limited, 0u);
  EXPECT_LE(r.max_speed_ratio, r.engine.params().speed_margin + 1e-9);
  for (int l = 0; l < 4; ++l) {
    const ers7::Leg leg = static_cast<ers7::Leg>(l);
    const int j0 = ers7::legJoint(leg, 0);
    EXPECT_NEAR(r.q[j0], r.engine.stanceAngles(leg).rotator, 1e-9);
    EXPECT_NEAR(r.q[j0 + 2], r.engine.stanceAngles(leg).knee, 1e-9);
  }
}
