// The view planner's head aimer over the real head kinematics: planned
// looks put the point on the optical axis, always within the joint limits.
#include <gtest/gtest.h>

#include <cmath>

#include "control/frames.h"
#include "control/head_kinematics.h"
#include "host-tests/cognition/fake_head.h"
#include "host-tests/cognition/synthetic_box.h"
#include "vision/target_aim.h"
#include "vision/target_infer.h"
#include "vision/target_merge.h"

using namespace hakobu;
using namespace hakobu::vision;

TEST(KinematicAimer, LooksAtPointsOnTheBoxTop) {
  KinematicAimer aim;
  aim.setBody(110, 0.05f, 0);
  const Eigen::Isometry3d body_from_ego = control::egoFromBody(110, 0.05, 0).inverse();
  int ok = 0;
  for (float x = 150; x <= 1000; x += 85) {
    for (float y = -600; y <= 600; y += 150) {
      AimAngles a;
      const AimStatus s = aim.aim(x, y, 90, &a);
      const control::HeadAngles h{a.tilt_rad, a.pan_rad, a.nod_rad};
      EXPECT_TRUE(control::headWithinLimits(h, 1e-6)) << x << "," << y;
      if (s != AimStatus::kOk) continue;
      ++ok;
      EXPECT_LT(control::pointingError(h, body_from_ego * Eigen::Vector3d(x, y, 90)), 2e-3) << x << "," << y;
    }
  }
  EXPECT_GT(ok, 80);
  AimAngles a;
  EXPECT_EQ(aim.aim(-500, 0, 90, &a), AimStatus::kOutOfRange);   // behind the robot
}

TEST(KinematicAimer, PlansWithinLimitsForAModel) {
  const TargetSpec spec = test::defaultSpec();
  test::Box box;
  box.cx = 350;
  box.cy = -100;
  box.heading = 2.5f;
  test::Window w;
  w.y0 = -20;   // only part of the box seen so far
  TargetEstimate e;
  ASSERT_TRUE(inferTarget(test::render(spec, box, test::Sight::all(w)), spec, &e));
  TargetTracker t(spec);
  t.merge(e, control::Pose2D());
  KinematicAimer aim;
  aim.setBody(110, 0, 0);
  ViewPlanner planner(spec);
  const ViewPlan p = planner.plan(t.model(), control::Pose2D(), aim);
  ASSERT_EQ(p.status, ViewPlan::Status::kLook);
  const control::HeadAngles h{p.head.tilt_rad, p.head.pan_rad, p.head.nod_rad};
  EXPECT_TRUE(control::headWithinLimits(h, 1e-6));
  EXPECT_FALSE(t.model().points[p.point].valid);
}

// The camera the aimer would have for given angles: the head kinematics'
// camera, carried into the egocentric frame by the body pose.
TEST(KinematicAimer, CameraPositionFollowsTheHeadAndTheBody) {
  KinematicAimer aim;
  aim.setBody(110, 0.05f, 0);
  AimAngles a;
  a.tilt_rad = -0.35f;
  a.pan_rad = 0.4f;
  a.nod_rad = 0.1f;
  float x = 0, y = 0, z = 0;
  ASSERT_TRUE(aim.cameraAt(a, &x, &y, &z));
  const Eigen::Vector3d want =
      (control::egoFromBody(110, 0.05, 0) * control::bodyFromCamera(control::HeadAngles{-0.35, 0.4, 0.1})).translation();
  EXPECT_NEAR(x, want.x(), 1e-3);
  EXPECT_NEAR(y, want.y(), 1e-3);
  EXPECT_NEAR(z, want.z(), 1e-3);
  EXPECT_GT(z, 150);   // above the body, below the head's top
  EXPECT_LT(z, 260);
}

namespace {

// A model from one view with the side line not seen (both intersections
// missing), the rest of the box in view.
TargetTracker modelWithoutSide(const TargetSpec& spec, const test::Box& box) {
  test::Window all;
  TargetEstimate e;
  EXPECT_TRUE(inferTarget(test::render(spec, box, test::Sight::all(all).hide(LineRole::kSide)), spec, &e));
  TargetTracker t(spec);
  t.merge(e, control::Pose2D());
  return t;
}

}  // namespace

// Far away and narrow, the side line is a stub from the robot's low camera:
// the planner says the intersections are too foreshortened from here,
// without looking, and predicts how stubby the line is.  Near and wide, it
// looks at them.
TEST(ViewPlanning, IntersectionsTooForeshortenedFromHereAreReported) {
  const TargetSpec spec = test::defaultSpec();
  KinematicAimer aim;
  aim.setBody(105, 0, 0);
  ViewPlanParams prm;
  prm.min_side_aspect = 1.6f;
  prm.min_side_px = 8;
  {
    test::Box far;
    far.cx = 900;
    far.width = 90;
    const TargetTracker t = modelWithoutSide(spec, far);
    ViewPlanner planner(spec, prm);
    const ViewPlan p = planner.plan(t.model(), control::Pose2D(), aim);
    EXPECT_EQ(p.status, ViewPlan::Status::kStuck) << viewStatusName(p.status);
    for (FeatureId f : {kFrontIntersection, kBackIntersection}) {
      EXPECT_TRUE(p.unseeable & (1u << f)) << featureName(f);
      EXPECT_EQ(p.reason[f], Unseeable::kTooForeshortened) << featureName(f);
    }
    EXPECT_GT(p.side_aspect, 0.05f);
    EXPECT_LT(p.side_aspect, 0.7f * prm.min_side_aspect);
    // The same with an aimer that does not know its camera: looked at.
    test::PanTiltHead head;
    EXPECT_EQ(planner.plan(t.model(), control::Pose2D(), head).status, ViewPlan::Status::kLook);
  }
  {
    test::Box near;
    near.cx = 330;
    near.width = 200;
    const TargetTracker t = modelWithoutSide(spec, near);
    ViewPlanner planner(spec, prm);
    const ViewPlan p = planner.plan(t.model(), control::Pose2D(), aim);
    ASSERT_EQ(p.status, ViewPlan::Status::kLook) << viewStatusName(p.status);
    EXPECT_TRUE(p.point == kFrontIntersection || p.point == kBackIntersection) << featureName(p.point);
    EXPECT_GT(p.side_aspect, prm.min_side_aspect);
    EXPECT_GT(p.side_px, prm.min_side_px);
  }
}

// A side line predicted a little too stubby is looked at once; when that
// look did not find it, the point is too foreshortened rather than hidden.
TEST(ViewPlanning, ABorderlineSideLineGetsOneLook) {
  const TargetSpec spec = test::defaultSpec();
  KinematicAimer aim;
  aim.setBody(105, 0, 0);
  test::Box box;
  box.cx = 500;
  box.width = 150;
  const TargetTracker t = modelWithoutSide(spec, box);
  ViewPlanParams prm;
  prm.min_side_aspect = 0.01f;
  prm.min_side_px = 0.01f;
  const float aspect = ViewPlanner(spec, prm).plan(t.model(), control::Pose2D(), aim).side_aspect;
  ASSERT_GT(aspect, 0);
  prm.min_side_aspect = aspect * 1.2f;   // between the margin and the limit
  ViewPlanner planner(spec, prm);
  const ViewPlan first = planner.plan(t.model(), control::Pose2D(), aim);
  ASSERT_EQ(first.status, ViewPlan::Status::kLook);
  ASSERT_TRUE(first.point == kFrontIntersection || first.point == kBackIntersection);
  planner.looked(first.point, false);
  const ViewPlan second = planner.plan(t.model(), control::Pose2D(), aim);
  EXPECT_EQ(second.reason[first.point], Unseeable::kTooForeshortened);
}

// What the planner decided goes into the TargetModel for the console and
// the replay: the look (point, predicted position, head angles) or, when
// stopped, each point's reason and the side line's predicted aspect.
TEST(ViewPlanning, PlanIsDescribedInTheTargetModel) {
  ViewPlan look;
  look.status = ViewPlan::Status::kLook;
  look.point = kBackLeft;
  look.target_world = {570, 141};
  look.head = {-0.35f, 0.29f, 0.18f};
  msg::TargetModel t{};
  describePlan(look, &t);
  EXPECT_EQ(t.view_status, 1);
  EXPECT_EQ(t.view_point, kBackLeft);
  EXPECT_FLOAT_EQ(t.look_x_mm, 570);
  EXPECT_FLOAT_EQ(t.look_y_mm, 141);
  EXPECT_FLOAT_EQ(t.head_pan_rad, 0.29f);
  EXPECT_STREQ(msg::viewStatusText(t.view_status), "looking");
  ViewPlan stuck;
  stuck.status = ViewPlan::Status::kStuck;
  stuck.missing = stuck.unseeable = (1u << kFrontIntersection) | (1u << kBackRight);
  stuck.reason[kFrontIntersection] = Unseeable::kTooForeshortened;
  stuck.reason[kBackRight] = Unseeable::kOutOfHeadRange;
  stuck.side_aspect = 1.23f;
  describePlan(stuck, &t);
  EXPECT_EQ(t.view_status, 3);
  EXPECT_EQ(t.view_point, msg::TargetModel::kNoPoint);
  EXPECT_EQ(t.unseeable, stuck.unseeable);
  EXPECT_EQ(t.side_aspect_x10, 12);
  EXPECT_FLOAT_EQ(t.head_pan_rad, 0);
  EXPECT_STREQ(msg::viewWhyText(t.why[kFrontIntersection]), "too foreshortened from here");
  EXPECT_STREQ(msg::viewWhyText(t.why[kBackRight]), unseeableName(Unseeable::kOutOfHeadRange));
  EXPECT_STREQ(msg::viewWhyText(t.why[kFrontLeft]), "visible");
}

// Looked at again and again without becoming valid: a point seen only cut
// (its end never judged real) is told apart from one never seen at all.
TEST(ViewPlanning, PointsSeenOnlyCutAreToldApartFromPointsNeverSeen) {
  const TargetSpec spec = test::defaultSpec();
  test::Box box;
  box.cx = 450;
  box.width = 160;
  test::Window w;
  w.y0 = -40;   // the right ends cut by the window: seen, invalid
  TargetEstimate e;
  ASSERT_TRUE(inferTarget(test::render(spec, box, test::Sight::all(w).hide(LineRole::kSide)), spec, &e));
  TargetTracker t(spec);
  t.merge(e, control::Pose2D());
  KinematicAimer aim;
  aim.setBody(105, 0, 0);
  ViewPlanParams prm;
  prm.min_side_aspect = 0.01f;   // the side line counts as visible: its points get looked at too
  prm.min_side_px = 0.01f;
  ViewPlanner planner(spec, prm);
  ViewPlan p;
  for (int i = 0; i < 40; ++i) {
    p = planner.plan(t.model(), control::Pose2D(), aim);
    if (p.status != ViewPlan::Status::kLook) break;
    planner.looked(p.point, false);   // the looks never show anything new
  }
  ASSERT_EQ(p.status, ViewPlan::Status::kStuck) << viewStatusName(p.status);
  int cut = 0, unseen = 0;
  for (int i = 0; i < kNumFeatures; ++i) {
    const Feature& f = t.model().points[i];
    if (f.valid) continue;
    ASSERT_TRUE(p.unseeable & (1u << i)) << featureName(static_cast<FeatureId>(i));
    EXPECT_EQ(p.reason[i], f.seen ? Unseeable::kSeenOnlyCut : Unseeable::kNotFound)
        << featureName(static_cast<FeatureId>(i));
    (f.seen ? cut : unseen) += 1;
  }
  EXPECT_GT(cut, 0);      // the cut right ends
  EXPECT_GT(unseen, 0);   // the intersections (side line hidden)
  EXPECT_STREQ(msg::viewWhyText(static_cast<std::uint8_t>(Unseeable::kSeenOnlyCut)),
               unseeableName(Unseeable::kSeenOnlyCut));
}
