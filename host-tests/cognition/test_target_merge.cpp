// Merging views into one world-frame model: weighting, validity rules,
// outliers, flips, relabelling, and that merging beats a single view.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "host-tests/cognition/synthetic_box.h"
#include "vision/target_infer.h"
#include "vision/target_merge.h"

using namespace hakobu;
using namespace hakobu::vision;
using control::Pose2D;
using test::Box;
using test::Sight;
using test::Window;

namespace {

constexpr float kInf = 1e4f;
constexpr float kPiF = 3.14159265f;

Window rect(float x0, float x1, float y0, float y1) {
  Window w;
  w.x0 = x0; w.x1 = x1; w.y0 = y0; w.y1 = y1;
  return w;
}

// The world box as the robot at `robot` (world_from_ego) sees it.
Box inEgo(const Box& world, const Pose2D& robot) {
  Box b = world;
  const Eigen::Vector2d c = robot.inverseTransform({world.cx, world.cy});
  b.cx = static_cast<float>(c.x());
  b.cy = static_cast<float>(c.y());
  b.heading = normalizeAngle(world.heading - static_cast<float>(robot.theta));
  return b;
}

TargetEstimate see(const TargetSpec& spec, const Box& world, const Pose2D& robot, const Sight& s,
                   float noise = 0, std::mt19937* rng = nullptr) {
  TargetEstimate e;
  inferTarget(test::render(spec, inEgo(world, robot), s, noise, rng), spec, &e);
  return e;
}

// A robot 600 mm from the box centre at bearing b (from the box), facing it.
Pose2D around(const Box& box, float b, float r = 600) {
  const double x = box.cx + r * std::cos(b), y = box.cy + r * std::sin(b);
  return Pose2D(x, y, b + kPiF);
}

Box worldBox() {
  Box b;
  b.cx = 1000;
  b.cy = 400;
  b.heading = 0.7f;
  b.length = 280;
  b.width = 140;
  return b;
}

float median(std::vector<float> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0f : v[v.size() / 2];
}

}  // namespace

TEST(Merge, ALookAroundBeatsTheMedianSingleView) {
  const TargetSpec spec = test::defaultSpec();
  const Box box = worldBox();
  std::mt19937 rng(7);
  TargetTracker tracker(spec);
  std::vector<float> len_err, wid_err, head_err;
  for (int i = 0; i < 24; ++i) {
    const Pose2D robot = around(box, box.heading + 0.26f * i - 1.5f);
    const TargetEstimate v = see(spec, box, robot, Sight::all(Window{}), 6.0f, &rng);
    ASSERT_TRUE(v.present);
    if (v.length_known) len_err.push_back(std::fabs(v.length_mm - box.length));
    if (v.width_known) wid_err.push_back(std::fabs(v.width_mm - box.width));
    head_err.push_back(test::angleDiff(v.heading_rad + static_cast<float>(robot.theta), box.heading));
    const MergeResult r = tracker.merge(v, robot);
    EXPECT_TRUE(r == MergeResult::kFirst || r == MergeResult::kMerged) << mergeResultName(r);
  }
  const TargetEstimate& m = tracker.model();
  ASSERT_EQ(m.orientation, OrientationState::kResolved);
  const float ml = std::fabs(m.length_mm - box.length), mw = std::fabs(m.width_mm - box.width);
  const float mh = test::angleDiff(m.heading_rad, box.heading);
  std::printf("single-view median error: length %.2f mm, width %.2f mm, heading %.3f deg\n",
              median(len_err), median(wid_err), median(head_err) * 57.2958f);
  std::printf("merged error:             length %.2f mm, width %.2f mm, heading %.3f deg\n", ml, mw,
              mh * 57.2958f);
  EXPECT_LT(ml, median(len_err));
  EXPECT_LT(mw, median(wid_err));
  EXPECT_LT(mh, median(head_err));
  EXPECT_NEAR(m.centre.x, box.cx, 5);
  EXPECT_NEAR(m.centre.y, box.cy, 5);
  EXPECT_EQ(tracker.views(), 24u);
  for (const Feature& f : m.points) {
    EXPECT_TRUE(f.valid);
    EXPECT_GT(f.observations, 10);
    EXPECT_LT(f.sigma_mm, 5.0f / std::sqrt(10.0f));
  }
}

TEST(Merge, ValidReplacesInvalidAndInvalidNeverShrinks) {
  const TargetSpec spec = test::defaultSpec();
  const Box box = worldBox();
  const Pose2D robot = around(box, box.heading);
  TargetTracker t(spec);
  // Left part of the box out of view: the left ends are cut at y = 40.
  t.merge(see(spec, box, robot, Sight::all(rect(-kInf, kInf, -kInf, 40))), robot);
  ASSERT_TRUE(t.present());
  const Vec2 yh = rot90(unitFromAngle(box.heading));
  const auto along = [&](FeatureId id) {
    return dot(t.model().points[id].p - Vec2{box.cx, box.cy}, yh);
  };
  EXPECT_FALSE(t.model().points[kFrontLeft].valid);
  EXPECT_NEAR(along(kFrontLeft), 40, 0.5f);
  EXPECT_FALSE(t.model().length_known);
  // A view that saw less of the line does not shrink it.
  t.merge(see(spec, box, robot, Sight::all(rect(-kInf, kInf, -kInf, -10))), robot);
  EXPECT_NEAR(along(kFrontLeft), 40, 0.5f);
  // One that saw farther extends it.
  t.merge(see(spec, box, robot, Sight::all(rect(-kInf, kInf, -kInf, 90))), robot);
  EXPECT_NEAR(along(kFrontLeft), 90, 0.5f);
  EXPECT_FALSE(t.model().points[kFrontLeft].valid);
  // The real end replaces the extent.
  t.merge(see(spec, box, robot, Sight::all(rect(-kInf, kInf, -20, kInf))), robot);
  EXPECT_TRUE(t.model().points[kFrontLeft].valid);
  EXPECT_NEAR(along(kFrontLeft), box.length / 2 - spec.end_inset_mm, 0.5f);
  EXPECT_TRUE(t.model().length_known);
  EXPECT_NEAR(t.model().length_mm, box.length, 0.5f);
  // And a later cut view leaves the valid end alone.
  t.merge(see(spec, box, robot, Sight::all(rect(-kInf, kInf, -kInf, 0))), robot);
  EXPECT_NEAR(along(kFrontLeft), box.length / 2 - spec.end_inset_mm, 0.5f);
}

TEST(Merge, WeightsByUncertainty) {
  const TargetSpec spec = test::defaultSpec();
  const Box box = worldBox();
  const Pose2D robot = around(box, box.heading);
  TargetTracker t(spec);
  TargetEstimate good = see(spec, box, robot, Sight::all(Window{}));
  TargetEstimate poor = good;
  for (Feature& f : good.points) f.sigma_mm = 2;
  for (Feature& f : poor.points) {
    f.sigma_mm = 20;
    f.p = f.p + Vec2{15, 0};
  }
  t.merge(good, robot);
  t.merge(poor, robot);
  // 1/4 against 1/400: the poor view moves the points by 15/101 mm.
  const Vec2 truth = transformEstimate(good, robot).points[kFrontLeft].p;
  EXPECT_LT(norm(t.model().points[kFrontLeft].p - truth), 0.5f);
  EXPECT_GT(norm(t.model().points[kFrontLeft].p - truth), 0.05f);
}

TEST(Merge, RejectsOutlierPoints) {
  const TargetSpec spec = test::defaultSpec();
  const Box box = worldBox();
  const Pose2D robot = around(box, box.heading);
  TargetTracker t(spec);
  const TargetEstimate v = see(spec, box, robot, Sight::all(Window{}));
  t.merge(v, robot);
  t.merge(v, robot);
  const Vec2 before = t.model().points[kBackRight].p;
  TargetEstimate bad = v;
  const Vec2 yh = rot90(unitFromAngle(bad.heading_rad));
  bad.points[kBackRight].p = bad.points[kBackRight].p + 100.0f * yh;   // a noisy end
  EXPECT_EQ(t.merge(bad, robot), MergeResult::kMerged);
  EXPECT_EQ(t.rejectedPoints(), 1u);
  EXPECT_LT(norm(t.model().points[kBackRight].p - before), 0.01f);
}

TEST(Merge, AFlippedViewIsNotBelievedAndRepeatedFlipsRebuild) {
  const TargetSpec spec = test::defaultSpec();
  const Box box = worldBox();
  TargetTracker t(spec);
  for (int i = 0; i < 3; ++i) {
    const Pose2D robot = around(box, box.heading + 0.2f * i);
    t.merge(see(spec, box, robot, Sight::all(Window{})), robot);
  }
  ASSERT_EQ(t.model().orientation, OrientationState::kResolved);
  const float heading = t.model().heading_rad;
  const Pose2D robot = around(box, box.heading);
  TargetEstimate flipped = see(spec, box, robot, Sight::all(Window{}));
  flipEstimate(spec, &flipped);   // a confident but wrong left/right
  ASSERT_EQ(flipped.orientation, OrientationState::kResolved);
  EXPECT_EQ(t.merge(flipped, robot), MergeResult::kRejectedFlip);
  EXPECT_EQ(t.merge(flipped, robot), MergeResult::kRejectedFlip);
  EXPECT_LT(test::angleDiff(t.model().heading_rad, heading), 1e-3f);
  // A good view in between resets the count.
  EXPECT_EQ(t.merge(see(spec, box, robot, Sight::all(Window{})), robot), MergeResult::kMerged);
  EXPECT_EQ(t.merge(flipped, robot), MergeResult::kRejectedFlip);
  EXPECT_EQ(t.merge(flipped, robot), MergeResult::kRejectedFlip);
  EXPECT_EQ(t.rebuilds(), 0u);
  EXPECT_EQ(t.merge(flipped, robot), MergeResult::kRebuilt);
  EXPECT_EQ(t.rebuilds(), 1u);
  EXPECT_EQ(t.views(), 1u);
}

TEST(Merge, AnUnresolvedModelIsRelabelledByAResolvedView) {
  const TargetSpec spec = test::defaultSpec();
  const Box box = worldBox();
  // From behind the box the front line alone is in view: the guess (box
  // beyond the line) is wrong here.
  const Pose2D robot = around(box, box.heading + kPiF, 500);
  const Sight front_only = Sight::all(Window{}).hide(LineRole::kBack).hide(LineRole::kSide);
  TargetTracker t(spec);
  t.merge(see(spec, box, robot, front_only), robot);
  ASSERT_EQ(t.model().orientation, OrientationState::kUnresolved);
  EXPECT_GT(test::angleDiff(t.model().heading_rad, box.heading), 3.0f);
  const Pose2D r2 = around(box, box.heading + 0.3f);
  EXPECT_EQ(t.merge(see(spec, box, r2, Sight::all(Window{})), r2), MergeResult::kRelabelled);
  EXPECT_EQ(t.model().orientation, OrientationState::kResolved);
  EXPECT_LT(test::angleDiff(t.model().heading_rad, box.heading), 0.01f);
  EXPECT_NEAR(t.model().length_mm, box.length, 0.5f);
  EXPECT_NEAR(t.model().centre.x, box.cx, 0.5f);
}

TEST(Merge, LinesFromDifferentViewsResolveTheOrientation) {
  const TargetSpec spec = test::defaultSpec();
  const Box box = worldBox();
  const Pose2D robot = around(box, box.heading + 0.4f);
  TargetTracker t(spec);
  t.merge(see(spec, box, robot, Sight::all(Window{}).hide(LineRole::kBack).hide(LineRole::kSide)), robot);
  EXPECT_EQ(t.model().orientation, OrientationState::kUnresolved);
  const MergeResult r =
      t.merge(see(spec, box, robot, Sight::all(Window{}).hide(LineRole::kFront).hide(LineRole::kSide)), robot);
  EXPECT_TRUE(r == MergeResult::kMerged || r == MergeResult::kRelabelled) << mergeResultName(r);
  EXPECT_EQ(t.model().orientation, OrientationState::kResolved) << t.model().why;
  EXPECT_LT(test::angleDiff(t.model().heading_rad, box.heading), 0.01f);
  EXPECT_NEAR(t.model().width_mm, box.width, 0.5f);
}

TEST(Merge, ABoxThatMovedIsReBasedWithItsShape) {
  const TargetSpec spec = test::defaultSpec();
  Box box = worldBox();
  const Pose2D robot = around(box, box.heading);
  TargetTracker t(spec);
  t.merge(see(spec, box, robot, Sight::all(Window{})), robot);
  t.merge(see(spec, box, robot, Sight::all(Window{})), robot);
  box.cx += 150 * std::cos(box.heading);   // pushed along its +x
  box.cy += 150 * std::sin(box.heading);
  // Seen close up: only the near line and part of the far one; the views
  // fit the model's shape 150 mm on.
  const Sight part = Sight::all(rect(-kInf, kInf, -60, kInf));
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(t.merge(see(spec, box, robot, part), robot), MergeResult::kRejectedOutlier);
  }
  EXPECT_EQ(t.merge(see(spec, box, robot, part), robot), MergeResult::kRebased);
  EXPECT_EQ(t.rebases(), 1u);
  EXPECT_EQ(t.rebuilds(), 0u);
  EXPECT_NEAR(t.model().centre.x, box.cx, 1.0f);
  EXPECT_NEAR(t.model().centre.y, box.cy, 1.0f);
  EXPECT_TRUE(t.model().length_known);   // the shape came along
  EXPECT_NEAR(t.model().length_mm, box.length, 0.5f);
  EXPECT_EQ(t.views(), 3u);
  // Pushed on along its lines: the valid ends say where.  Just re-based,
  // the model may still move a little: it follows.
  box.cx += 80 * -std::sin(box.heading);
  box.cy += 80 * std::cos(box.heading);
  for (int i = 0; i < 3; ++i) {
    const MergeResult r = t.merge(see(spec, box, robot, Sight::all(Window{})), robot);
    EXPECT_TRUE(r == MergeResult::kMerged || r == MergeResult::kRebased) << mergeResultName(r);
  }
  EXPECT_NEAR(t.model().centre.x, box.cx, 2.0f);
  EXPECT_NEAR(t.model().centre.y, box.cy, 2.0f);
  EXPECT_NEAR(t.model().length_mm, box.length, 0.5f);
  // A model that has settled (no drift allowed) and a box pushed along its
  // lines: re-based after three views.
  TargetTracker u(spec);
  u.merge(see(spec, box, robot, Sight::all(Window{})), robot);
  box.cx += 80 * -std::sin(box.heading);
  box.cy += 80 * std::cos(box.heading);
  EXPECT_EQ(u.merge(see(spec, box, robot, Sight::all(Window{})), robot), MergeResult::kRejectedOutlier);
  EXPECT_EQ(u.merge(see(spec, box, robot, Sight::all(Window{})), robot), MergeResult::kRejectedOutlier);
  EXPECT_EQ(u.merge(see(spec, box, robot, Sight::all(Window{})), robot), MergeResult::kRebased);
  EXPECT_NEAR(u.model().centre.x, box.cx, 1.0f);
  EXPECT_NEAR(u.model().centre.y, box.cy, 1.0f);
  t.reset();
  EXPECT_FALSE(t.present());
}

TEST(Merge, ViewsThatFitNoPoseRebuildOnlyWhenTheyAgree) {
  const TargetSpec spec = test::defaultSpec();
  const Box box = worldBox();
  const Pose2D robot = around(box, box.heading);
  TargetTracker t(spec);
  t.merge(see(spec, box, robot, Sight::all(Window{})), robot);
  t.merge(see(spec, box, robot, Sight::all(Window{})), robot);
  // Two other boxes (much wider: the lines' spacing fits no pose of the
  // model) seen in turn: odd views that do not agree with each other.
  Box wide = box, wider = box;
  wide.width = 260;
  wider.width = 380;
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(t.merge(see(spec, i % 2 ? wider : wide, robot, Sight::all(Window{})), robot),
              MergeResult::kRejectedOutlier);
  }
  EXPECT_EQ(t.rebuilds(), 0u);
  EXPECT_NEAR(t.model().width_mm, box.width, 0.5f);
  // The same wide box again and again: the model was wrong, rebuild.
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(t.merge(see(spec, wide, robot, Sight::all(Window{})), robot), MergeResult::kRejectedOutlier);
  }
  EXPECT_EQ(t.merge(see(spec, wide, robot, Sight::all(Window{})), robot), MergeResult::kRebuilt);
  EXPECT_NEAR(t.model().width_mm, wide.width, 0.5f);
  EXPECT_EQ(t.rebases(), 0u);
}

// The robot walks around a box that stands still while its odometry drifts
// (a heading error that grows, and a position error): the model stays
// where the latest views put it relative to the body, its shape stays the
// long-run merge.
TEST(Merge, FollowsTheBodyWhileOdometryDrifts) {
  const TargetSpec spec = test::defaultSpec();
  const Box box = worldBox();
  std::mt19937 rng(3);
  TargetTracker t(spec);
  float sigma_xy = 0, sigma_th = 0;
  double err_x = 0, err_y = 0, err_th = 0;   // odometry error (odometry from truth)
  Pose2D truth, odo;
  for (int stop = 0; stop < 8; ++stop) {
    truth = around(box, box.heading + 0.25f * stop - 0.8f, 650 - 25 * stop);
    // Walking to the next stop: the odometry drifts, and says it may have.
    err_th += 0.03;
    err_x += 12;
    err_y -= 9;
    sigma_xy += 20;
    sigma_th += 0.035f;
    odo = Pose2D(err_x, err_y, err_th) * truth;
    for (int k = 0; k < 4; ++k) {
      const TargetEstimate v = see(spec, box, truth, Sight::all(Window{}), 2.0f, &rng);
      const MergeResult r = t.merge(v, odo, PoseSigma{sigma_xy, sigma_th});
      EXPECT_TRUE(r == MergeResult::kFirst || r == MergeResult::kMerged) << stop << " " << mergeResultName(r);
    }
  }
  // The model relative to the body (odometry frame to body) against the
  // truth relative to the robot.
  const TargetEstimate body = t.modelIn(odo.inverse());
  const Box want = inEgo(box, truth);
  const float off = std::hypot(body.centre.x - want.cx, body.centre.y - want.cy);
  // Kept in the odometry frame, the model would be off by the drift since
  // the first views.
  const Vec2 kept = transformEstimate(t.model(), t.correction().inverse()).centre;
  const Eigen::Vector2d kb = odo.inverseTransform({kept.x, kept.y});
  const float off_kept = std::hypot(static_cast<float>(kb.x()) - want.cx, static_cast<float>(kb.y()) - want.cy);
  std::printf("body-relative centre error: %.1f mm following the drift, %.1f mm kept in the odometry frame\n", off,
              off_kept);
  EXPECT_LT(off, 8.0f);
  EXPECT_GT(off_kept, 60.0f);
  EXPECT_LT(test::angleDiff(body.heading_rad, want.heading), 0.02f);
  EXPECT_NEAR(t.model().length_mm, box.length, 3.0f);
  EXPECT_NEAR(t.model().width_mm, box.width, 3.0f);
  EXPECT_GT(t.positionSigma(), 0.0f);
  EXPECT_LT(t.positionSigma(), sigma_xy);
}

TEST(Merge, StandingStillTheCorrectionStaysPut) {
  const TargetSpec spec = test::defaultSpec();
  const Box box = worldBox();
  std::mt19937 rng(4);
  TargetTracker t(spec);
  const Pose2D robot = around(box, box.heading + 0.3f);
  for (int k = 0; k < 10; ++k) {
    t.merge(see(spec, box, robot, Sight::all(Window{}), 3.0f, &rng), robot, PoseSigma{40, 0.1f});
  }
  EXPECT_EQ(t.correction().x, 0.0);
  EXPECT_EQ(t.correction().y, 0.0);
  EXPECT_EQ(t.correction().theta, 0.0);
}

TEST(Merge, AFalselyValidEndDoesNotShortenTheBox) {
  const TargetSpec spec = test::defaultSpec();
  const Box box = worldBox();
  const Pose2D robot = around(box, box.heading);
  TargetTracker t(spec);
  TargetEstimate v = see(spec, box, robot, Sight::all(Window{}));
  // A shadow cut the back line 70 mm short, and vision took the cut for its end.
  const Vec2 yh = rot90(unitFromAngle(v.heading_rad));
  v.points[kBackLeft].p = v.points[kBackLeft].p - 70.0f * yh;
  t.merge(v, robot);
  EXPECT_NEAR(t.model().length_mm, box.length, 0.5f);
  EXPECT_TRUE(t.model().length_known);
}

// The robot pushed the box 180 mm along its own length (the push-stroke
// prediction from the Pilot, control::BoxMotion): the model goes there and
// the views after it correct the prediction's error as they correct drift,
// the box's shape unchanged.  Without the prediction the same views are
// outliers of the model where the box stood.
TEST(Merge, APushedBoxIsExpectedWhereThePushPutIt) {
  const TargetSpec spec = test::defaultSpec();
  Box box = worldBox();
  const Pose2D robot = around(box, box.heading);
  TargetTracker t(spec), without(spec);
  for (int i = 0; i < 6; ++i) {
    t.merge(see(spec, box, robot, Sight::all(Window{})), robot);
    without.merge(see(spec, box, robot, Sight::all(Window{})), robot);
  }
  t.expectMoved(Pose2D(), 10, 0.01f);   // nothing moved: nothing changes
  EXPECT_NEAR(t.model().centre.x, box.cx, 0.5f);
  const Pose2D before(box.cx, box.cy, box.heading);
  const Vec2 along{-std::sin(box.heading), std::cos(box.heading)};   // the box's own y: its length
  box.cx += 180 * along.x;
  box.cy += 180 * along.y;
  // The pushing model expected 140 mm and a slight turn.
  const Pose2D predicted = before * Pose2D(0, 140, 0.03) * before.inverse();
  t.expectMoved(predicted, 15 + 0.3f * 140, 0.06f);
  const float expected_off = std::hypot(t.model().centre.x - box.cx, t.model().centre.y - box.cy);
  EXPECT_NEAR(expected_off, 40.0f, 3.0f);
  std::mt19937 rng(5);
  for (int i = 0; i < 6; ++i) {
    const TargetEstimate v = see(spec, box, robot, Sight::all(Window{}), 2.0f, &rng);
    EXPECT_EQ(t.merge(v, robot), MergeResult::kMerged) << i;
    if (i == 0) {
      EXPECT_EQ(without.merge(v, robot), MergeResult::kRejectedOutlier);
    }
  }
  EXPECT_LT(std::hypot(t.model().centre.x - box.cx, t.model().centre.y - box.cy), 4.0f);
  EXPECT_LT(std::fabs(test::angleDiff(t.model().heading_rad, box.heading)), 0.01f);
  EXPECT_NEAR(t.model().length_mm, box.length, 3.0f);
  EXPECT_NEAR(t.model().width_mm, box.width, 3.0f);
  EXPECT_EQ(t.rebases(), 0u);
  EXPECT_EQ(t.rebuilds(), 0u);
  // An empty tracker has nothing to move.
  TargetTracker empty(spec);
  empty.expectMoved(predicted, 50, 0.1f);
  EXPECT_FALSE(empty.present());
}
