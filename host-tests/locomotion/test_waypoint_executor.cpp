#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "control/odometry.h"
#include "control/walk_engine.h"
#include "control/waypoint_executor.h"

using namespace hakobu;
using namespace hakobu::control;

namespace {

constexpr double kDt = ers7::kMotionFramePeriodUs * 1e-6;

msg::Waypoint wp(std::uint8_t kind, double x, double y, double th, double r = 0, double speed = 0) {
  msg::Waypoint w{};
  w.kind = kind;
  w.x_mm = static_cast<float>(x);
  w.y_mm = static_cast<float>(y);
  w.theta_rad = static_cast<float>(th);
  w.arc_radius_mm = static_cast<float>(r);
  w.speed_mm_s = static_cast<float>(speed);
  return w;
}

msg::WaypointQueue queue(std::uint8_t mode, std::uint32_t id, std::initializer_list<msg::Waypoint> ws) {
  msg::WaypointQueue q{};
  q.mode = mode;
  q.queue_id = id;
  for (const msg::Waypoint& w : ws) q.waypoints[q.num_waypoints++] = w;
  return q;
}

// A simulated body: integrates what the executor commands (optionally through
// a first-order lag, as a real walk responds) and checks the limits per frame.
struct Sim {
  WaypointExecutor ex;
  Pose2D pose;
  WalkVelocity prev, walked;
  double lag_s = 0;
  double max_radial_error = 0;
  double total_turn = 0;
  int frames = 0;
  bool limits_ok = true;

  explicit Sim(Pose2D start = Pose2D{}) : pose(start) {}

  void stepOnce() {
    const WalkVelocity v = ex.step(pose, kDt);
    const ExecutorLimits& L = ex.limits();
    const double eps = 1e-9;
    if (std::fabs(v.vx_mm_s) > L.max_vx_mm_s + eps || std::fabs(v.vy_mm_s) > L.max_vy_mm_s + eps ||
        std::fabs(v.omega_rad_s) > L.max_omega_rad_s + eps)
      limits_ok = false;
    if (std::fabs(v.vx_mm_s - prev.vx_mm_s) > L.accel_mm_s2 * kDt + eps ||
        std::fabs(v.vy_mm_s - prev.vy_mm_s) > L.accel_mm_s2 * kDt + eps ||
        std::fabs(v.omega_rad_s - prev.omega_rad_s) > L.accel_rad_s2 * kDt + eps)
      limits_ok = false;
    prev = v;
    if (lag_s > 0) {
      const double k = kDt / (lag_s + kDt);
      walked.vx_mm_s += k * (v.vx_mm_s - walked.vx_mm_s);
      walked.vy_mm_s += k * (v.vy_mm_s - walked.vy_mm_s);
      walked.omega_rad_s += k * (v.omega_rad_s - walked.omega_rad_s);
    } else {
      walked = v;
    }
    total_turn += walked.omega_rad_s * kDt;
    pose = integrateVelocity(pose, walked, kDt);
    ++frames;
  }
  // Runs until the queue is done (or the time is up); true when done.
  bool run(double seconds) {
    const int n = static_cast<int>(seconds / kDt);
    for (int i = 0; i < n; ++i) {
      stepOnce();
      if (ex.state() == msg::WaypointStatus::kDone && std::fabs(prev.vx_mm_s) + std::fabs(prev.vy_mm_s) < 1e-6 &&
          prev.omega_rad_s == 0)
        return true;
    }
    return ex.state() == msg::WaypointStatus::kDone;
  }
};

struct KindCase {
  const char* name;
  Pose2D start;
  msg::Waypoint w;
  Pose2D expect;
  double expect_turn;   // total signed rotation (rad), NAN to skip
};
// Readable test parameters (gtest prints unknown structs as raw bytes).
static void PrintTo(const KindCase& c, std::ostream* os) { *os << c.name; }

class EachKind : public ::testing::TestWithParam<KindCase> {};

}  // namespace

TEST_P(EachKind, ReachesTheGoalWithinTolerance) {
  const KindCase& c = GetParam();
  for (double lag : {0.0, 0.08}) {
    Sim s(c.start);
    s.lag_s = lag;
    ASSERT_TRUE(s.ex.apply(queue(msg::WaypointQueue::kReplace, 7, {c.w}), s.pose));
    EXPECT_EQ(s.ex.state(), msg::WaypointStatus::kRunning);
    ASSERT_TRUE(s.run(40)) << c.name << " lag " << lag;
    if (std::getenv("LOCO_VERBOSE")) std::printf("%s lag %.2f: %d frames, end %.1f %.1f %.3f\n", c.name, lag, s.frames, s.pose.x, s.pose.y, s.pose.theta);
    const double tol = s.ex.limits().position_tolerance_mm + (lag > 0 ? 4 : 0);
    EXPECT_NEAR(s.pose.x, c.expect.x, tol) << c.name << " lag " << lag;
    EXPECT_NEAR(s.pose.y, c.expect.y, tol) << c.name << " lag " << lag;
    EXPECT_NEAR(angleDiff(s.pose.theta, c.expect.theta), 0.0, s.ex.limits().heading_tolerance_rad + 0.02)
        << c.name << " lag " << lag;
    if (!std::isnan(c.expect_turn)) {
      EXPECT_NEAR(s.total_turn, c.expect_turn, 0.08) << c.name;
    }
    EXPECT_TRUE(s.limits_ok) << c.name;
    EXPECT_EQ(s.ex.completed(), 1u);
    msg::WaypointStatus st;
    s.ex.fillStatus(&st, 5);
    EXPECT_EQ(st.queue_id, 7u);
    EXPECT_EQ(st.state, msg::WaypointStatus::kDone);
    EXPECT_EQ(st.remaining, 0u);
    EXPECT_FLOAT_EQ(st.progress, 1.0f);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Waypoints, EachKind,
    ::testing::Values(
        KindCase{"ego_forward", Pose2D(), wp(msg::Waypoint::kEgocentric, 500, 0, 0), Pose2D(500, 0, 0), 0.0},
        KindCase{"ego_diagonal_turning", Pose2D(100, -50, 0.5), wp(msg::Waypoint::kEgocentric, 300, 200, -1.0),
                 Pose2D(100, -50, 0.5) * Pose2D(300, 200, -1.0), -1.0},
        KindCase{"ego_backward", Pose2D(0, 0, 3.0), wp(msg::Waypoint::kEgocentric, -250, 0, 0),
                 Pose2D(0, 0, 3.0) * Pose2D(-250, 0, 0), 0.0},
        KindCase{"absolute", Pose2D(50, 50, 0), wp(msg::Waypoint::kAbsolute, -400, 300, 2.5), Pose2D(-400, 300, 2.5),
                 NAN},
        KindCase{"turn_left", Pose2D(10, 20, 0.2), wp(msg::Waypoint::kTurn, 0, 0, 1.5), Pose2D(10, 20, 1.7), 1.5},
        KindCase{"turn_long_way", Pose2D(), wp(msg::Waypoint::kTurn, 0, 0, -4.5), Pose2D(0, 0, -4.5), -4.5},
        KindCase{"sidestep_right", Pose2D(0, 0, 1.0), wp(msg::Waypoint::kSidestep, 0, -200, 0),
                 Pose2D(0, 0, 1.0) * Pose2D(0, -200, 0), 0.0},
        KindCase{"arc_left_forward", Pose2D(), wp(msg::Waypoint::kArc, 0, 0, 1.5707963, 300),
                 Pose2D(300, 300, 1.5707963), 1.5707963},
        KindCase{"arc_right_forward", Pose2D(0, 0, -0.7), wp(msg::Waypoint::kArc, 0, 0, -1.0, -400),
                 Pose2D(0, 0, -0.7) * Pose2D(-400 * std::sin(-1.0), -400 * (1 - std::cos(-1.0)), -1.0), -1.0},
        KindCase{"arc_backward", Pose2D(), wp(msg::Waypoint::kArc, 0, 0, -0.6, 250),
                 Pose2D(250 * std::sin(-0.6), 250 * (1 - std::cos(-0.6)), -0.6), -0.6}),
    [](const ::testing::TestParamInfo<KindCase>& i) { return std::string(i.param.name); });

TEST(WaypointExecutor, ArcStaysOnItsCircle) {
  Sim s;
  ASSERT_TRUE(s.ex.apply(queue(msg::WaypointQueue::kReplace, 1, {wp(msg::Waypoint::kArc, 0, 0, 2.5, 350)}), s.pose));
  const Eigen::Vector2d centre(0, 350);
  double worst = 0;
  for (int i = 0; i < 5000 && s.ex.state() == msg::WaypointStatus::kRunning; ++i) {
    s.stepOnce();
    worst = std::max(worst, std::fabs((s.pose.translation() - centre).norm() - 350));
  }
  EXPECT_EQ(s.ex.state(), msg::WaypointStatus::kDone);
  EXPECT_LT(worst, 10.0);
}

TEST(WaypointExecutor, AbsoluteHoldHeadingKeepsTheHeadingWhileTranslating) {
  Sim s(Pose2D(0, 0, 0.3));
  msg::Waypoint w = wp(msg::Waypoint::kAbsolute, 400, -300, -1.2);
  w.hold_heading = 1;
  ASSERT_TRUE(s.ex.apply(queue(msg::WaypointQueue::kReplace, 1, {w}), s.pose));
  double worst = 0;
  while (s.ex.state() == msg::WaypointStatus::kRunning && s.frames < 5000) {
    s.stepOnce();
    if ((s.pose.translation() - Eigen::Vector2d(400, -300)).norm() > 20)
      worst = std::max(worst, std::fabs(angleDiff(s.pose.theta, 0.3)));
  }
  EXPECT_EQ(s.ex.state(), msg::WaypointStatus::kDone);
  EXPECT_LT(worst, 0.02);
  EXPECT_NEAR(s.pose.theta, -1.2, 0.05);
}

TEST(WaypointExecutor, AppendedWaypointsRunInOrder) {
  Sim s;
  ASSERT_TRUE(s.ex.apply(queue(msg::WaypointQueue::kAppend, 3, {wp(msg::Waypoint::kEgocentric, 200, 0, 0)}), s.pose));
  ASSERT_TRUE(s.ex.apply(queue(msg::WaypointQueue::kAppend, 4,
                               {wp(msg::Waypoint::kTurn, 0, 0, 1.5707963), wp(msg::Waypoint::kEgocentric, 200, 0, 0)}),
                         s.pose));
  EXPECT_EQ(s.ex.remaining(), 3u);
  double last_progress = 0;
  std::size_t last_index = 0;
  while (s.ex.state() == msg::WaypointStatus::kRunning && s.frames < 10000) {
    s.stepOnce();
    msg::WaypointStatus st;
    s.ex.fillStatus(&st, 0);
    if (st.current == last_index && st.state == msg::WaypointStatus::kRunning) {
      EXPECT_GE(st.progress + 1e-6, last_progress);   // progress never goes back
    }
    if (st.current != last_index) {
      EXPECT_EQ(st.current, last_index + 1);
    }
    last_index = st.current;
    last_progress = st.progress;
  }
  EXPECT_EQ(s.ex.completed(), 3u);
  EXPECT_EQ(s.ex.queueId(), 4u);
  EXPECT_NEAR(s.pose.x, 200, 10);
  EXPECT_NEAR(s.pose.y, 200, 10);
  EXPECT_NEAR(s.pose.theta, 1.5707963, 0.05);
}

TEST(WaypointExecutor, ReplaceWalksTheNewPlanFromWhereTheRobotIs) {
  Sim s;
  ASSERT_TRUE(s.ex.apply(queue(msg::WaypointQueue::kReplace, 1, {wp(msg::Waypoint::kEgocentric, 1000, 0, 0)}), s.pose));
  for (int i = 0; i < 125; ++i) s.stepOnce();   // 1 s
  const Pose2D at = s.pose;
  EXPECT_GT(at.x, 100);
  ASSERT_TRUE(s.ex.apply(queue(msg::WaypointQueue::kReplace, 2, {wp(msg::Waypoint::kSidestep, 0, 150, 0)}), s.pose));
  EXPECT_EQ(s.ex.queueId(), 2u);
  EXPECT_EQ(s.ex.remaining(), 1u);
  ASSERT_TRUE(s.run(30));
  EXPECT_TRUE(s.limits_ok);   // the velocity stayed continuous through the replace
  const Pose2D expect = at * Pose2D(0, 150, 0);
  EXPECT_NEAR(s.pose.x, expect.x, 10);
  EXPECT_NEAR(s.pose.y, expect.y, 10);
  EXPECT_LT(s.pose.x, 700);   // the first plan is gone
  EXPECT_EQ(s.ex.completed(), 1u);
}

TEST(WaypointExecutor, AbortDeceleratesToAStandAndDropsThePlan) {
  Sim s;
  ASSERT_TRUE(s.ex.apply(queue(msg::WaypointQueue::kReplace, 1,
                               {wp(msg::Waypoint::kEgocentric, 2000, 0, 0), wp(msg::Waypoint::kTurn, 0, 0, 1)}),
                         s.pose));
  for (int i = 0; i < 150; ++i) s.stepOnce();
  const double v0 = s.prev.vx_mm_s;
  EXPECT_GT(v0, 150);
  msg::WaypointQueue a{};
  a.mode = msg::WaypointQueue::kAbort;
  a.queue_id = 9;
  ASSERT_TRUE(s.ex.apply(a, s.pose));
  EXPECT_EQ(s.ex.state(), msg::WaypointStatus::kAborted);
  EXPECT_EQ(s.ex.remaining(), 0u);
  const int stop_frames = static_cast<int>(std::ceil(v0 / (s.ex.limits().accel_mm_s2 * kDt)));
  for (int i = 0; i < stop_frames; ++i) s.stepOnce();
  EXPECT_EQ(s.prev.vx_mm_s, 0.0);
  EXPECT_TRUE(s.limits_ok);
  for (int i = 0; i < 100; ++i) s.stepOnce();
  EXPECT_EQ(s.ex.state(), msg::WaypointStatus::kAborted);
  EXPECT_EQ(s.ex.completed(), 0u);
}

TEST(WaypointExecutor, EmergencyStopHaltsAtTheNextFrameUntilANewPlan) {
  Sim s;
  ASSERT_TRUE(s.ex.apply(queue(msg::WaypointQueue::kReplace, 1, {wp(msg::Waypoint::kEgocentric, 2000, 0, 0.5)}), s.pose));
  for (int i = 0; i < 150; ++i) s.stepOnce();
  EXPECT_GT(s.prev.vx_mm_s, 100);
  msg::WaypointQueue e{};
  e.mode = msg::WaypointQueue::kEmergencyStop;
  ASSERT_TRUE(s.ex.apply(e, s.pose));
  const WalkVelocity v = s.ex.step(s.pose, kDt);
  EXPECT_TRUE(isZero(v));
  EXPECT_EQ(s.ex.state(), msg::WaypointStatus::kStopped);
  for (int i = 0; i < 10; ++i) EXPECT_TRUE(isZero(s.ex.step(s.pose, kDt)));
  s.prev = WalkVelocity{};
  ASSERT_TRUE(s.ex.apply(queue(msg::WaypointQueue::kAppend, 2, {wp(msg::Waypoint::kTurn, 0, 0, 0.5)}), s.pose));
  EXPECT_EQ(s.ex.state(), msg::WaypointStatus::kRunning);
  EXPECT_TRUE(s.run(10));
}

TEST(WaypointExecutor, BadQueuesAreRefusedWholeAndCounted) {
  WaypointExecutor ex;
  const Pose2D p;
  msg::WaypointQueue q = queue(msg::WaypointQueue::kReplace, 1, {wp(msg::Waypoint::kEgocentric, 100, 0, 0)});
  q.waypoints[0].kind = 9;
  EXPECT_FALSE(ex.apply(q, p));
  q = queue(msg::WaypointQueue::kReplace, 1, {wp(msg::Waypoint::kEgocentric, 100, 0, 0)});
  q.waypoints[0].x_mm = NAN;
  EXPECT_FALSE(ex.apply(q, p));
  q = queue(msg::WaypointQueue::kReplace, 1, {wp(msg::Waypoint::kEgocentric, 100, 0, 0)});
  q.waypoints[0].speed_mm_s = -5;
  EXPECT_FALSE(ex.apply(q, p));
  q.num_waypoints = 17;
  EXPECT_FALSE(ex.apply(q, p));
  q = queue(7, 1, {});
  EXPECT_FALSE(ex.apply(q, p));
  EXPECT_EQ(ex.rejected(), 5u);
  EXPECT_EQ(ex.state(), msg::WaypointStatus::kIdle);
  // Appending beyond the capacity refuses the message, keeps the plan.
  msg::WaypointQueue full{};
  full.mode = msg::WaypointQueue::kAppend;
  full.num_waypoints = msg::WaypointQueue::kMaxWaypoints;
  for (auto& w : full.waypoints) w = wp(msg::Waypoint::kTurn, 0, 0, 0.1);
  EXPECT_TRUE(ex.apply(full, p));
  EXPECT_TRUE(ex.apply(full, p));
  EXPECT_FALSE(ex.apply(full, p));
  EXPECT_EQ(ex.remaining(), WaypointExecutor::kCapacity);
  EXPECT_EQ(ex.rejected(), 6u);
}

TEST(WaypointExecutor, SpeedsAboveTheLimitsAreClippedAndCounted) {
  Sim s;
  msg::Waypoint w = wp(msg::Waypoint::kEgocentric, 800, 0, 0, 0, 900);
  w.turn_speed_rad_s = 20;
  ASSERT_TRUE(s.ex.apply(queue(msg::WaypointQueue::kReplace, 1, {w}), s.pose));
  double vmax = 0;
  while (s.ex.state() == msg::WaypointStatus::kRunning && s.frames < 5000) {
    s.stepOnce();
    vmax = std::max(vmax, s.prev.vx_mm_s);
  }
  EXPECT_EQ(s.ex.clipped(), 2u);
  EXPECT_NEAR(vmax, ers7::kMaxForwardMmS, 1e-9);
  EXPECT_TRUE(s.limits_ok);
  // A slow waypoint keeps its own speed.
  Sim slow;
  ASSERT_TRUE(slow.ex.apply(queue(msg::WaypointQueue::kReplace, 1, {wp(msg::Waypoint::kEgocentric, 400, 0, 0, 0, 60)}),
                            slow.pose));
  double smax = 0;
  while (slow.ex.state() == msg::WaypointStatus::kRunning && slow.frames < 5000) {
    slow.stepOnce();
    smax = std::max(smax, slow.prev.vx_mm_s);
  }
  EXPECT_NEAR(smax, 60, 1e-9);
  EXPECT_EQ(slow.ex.clipped(), 0u);
}

TEST(WaypointExecutor, StaysInsideTheWalkEnginesEnvelope) {
  WalkEngine engine;
  Sim s;
  s.ex.setEnvelope(&WalkEngine::envelope, &engine);
  ASSERT_TRUE(s.ex.apply(queue(msg::WaypointQueue::kReplace, 1,
                               {wp(msg::Waypoint::kEgocentric, 600, 100, 2.0), wp(msg::Waypoint::kTurn, 0, 0, -3.0)}),
                         s.pose));
  int outside = 0, frames = 0;
  while (s.ex.state() == msg::WaypointStatus::kRunning && frames++ < 8000) {
    s.stepOnce();
    bool clipped = false;
    engine.clipToEnvelope(s.prev, &clipped);
    outside += clipped;
  }
  EXPECT_EQ(s.ex.state(), msg::WaypointStatus::kDone);
  EXPECT_EQ(outside, 0);
  EXPECT_TRUE(s.limits_ok);
  EXPECT_NEAR(s.pose.theta, normalizeAngle(-1.0), 0.05);
}
