// View planning on synthetic scenes: a pan/tilt camera whose view is the set
// of box-top points within the ERS-7's field of view, the box's lines
// clipped to it (an end is valid only if it is in view), inference, merging,
// and the planner choosing the next look, until complete or stuck.
#include <gtest/gtest.h>

#include <cmath>

#include "hal/ers7/robot.h"
#include "host-tests/cognition/fake_head.h"
#include "host-tests/cognition/synthetic_box.h"
#include "vision/target_infer.h"
#include "vision/target_merge.h"
#include "vision/target_view.h"

using namespace hakobu;
using namespace hakobu::vision;
using control::Pose2D;
using test::Box;
using test::PanTiltHead;
using test::look;

namespace {

struct LoopResult {
  ViewPlan last;
  int looks = 0;
  bool within_limits = true;
  TargetEstimate model;
};

LoopResult closeTheLoop(const TargetSpec& spec, const Box& box, AimAngles start, std::uint8_t hide = 0,
                 int max_steps = 30) {
  PanTiltHead head;
  TargetTracker tracker(spec);
  ViewPlanner planner(spec);
  const Pose2D robot;   // world = egocentric here
  LoopResult run;
  AimAngles a = start;
  for (int step = 0; step < max_steps; ++step) {
    TargetEstimate e;
    inferTarget(look(spec, box, head, a, hide), spec, &e);
    tracker.merge(e, robot);
    if (step > 0) planner.looked(run.last.point, tracker.model().points[run.last.point].valid);
    run.last = planner.plan(tracker.model(), robot, head);
    if (run.last.status != ViewPlan::Status::kLook) break;
    a = run.last.head;
    ++run.looks;
    const auto& j = ers7::kJoints;
    for (int k = 0; k < 3; ++k) {
      const float v = k == 0 ? a.tilt_rad : (k == 1 ? a.pan_rad : a.nod_rad);
      if (v < j[k].min_rad - 1e-6 || v > j[k].max_rad + 1e-6) run.within_limits = false;
    }
  }
  run.model = tracker.model();
  return run;
}

}  // namespace

TEST(ViewPlanning, CompletesAModelFromAPartialStart) {
  const TargetSpec spec = test::defaultSpec();
  Box box;
  // Close and long: no single look shows the whole box top.
  box.cx = 240;
  box.cy = 40;
  box.heading = 3.0f;
  box.length = 350;
  box.width = 150;
  PanTiltHead head;
  // The head starts turned to the right: only the box's right part is in view.
  AimAngles start;
  ASSERT_EQ(head.aim(240, -200, spec.height_mm, &start), AimStatus::kOk);
  {
    TargetEstimate e;
    inferTarget(look(spec, box, head, start), spec, &e);
    ASSERT_TRUE(e.present);
    int valid = 0;
    for (const Feature& f : e.points) valid += f.valid;
    ASSERT_LT(valid, 6) << "the start must show only part of the box";
  }
  const LoopResult run = closeTheLoop(spec, box, start);
  EXPECT_EQ(run.last.status, ViewPlan::Status::kComplete) << viewStatusName(run.last.status);
  EXPECT_TRUE(run.within_limits);
  EXPECT_GE(run.looks, 2);
  EXPECT_LE(run.looks, 10);
  EXPECT_EQ(run.model.orientation, OrientationState::kResolved);
  EXPECT_NEAR(run.model.length_mm, box.length, 1.0f);
  EXPECT_NEAR(run.model.width_mm, box.width, 1.0f);
  std::printf("completed after %d looks\n", run.looks);
}

TEST(ViewPlanning, ReportsPointsThatStayHidden) {
  const TargetSpec spec = test::defaultSpec();
  Box box;
  box.cx = 400;
  PanTiltHead head;
  AimAngles start;
  ASSERT_EQ(head.aim(400, 0, spec.height_mm, &start), AimStatus::kOk);
  // The back line is never segmented (say, in the robot's shadow).
  const LoopResult run = closeTheLoop(spec, box, start, 1u << 1);
  ASSERT_EQ(run.last.status, ViewPlan::Status::kStuck);
  for (FeatureId f : {kBackLeft, kBackRight, kBackIntersection}) {
    EXPECT_TRUE(run.last.unseeable & (1u << f)) << featureName(f);
    EXPECT_EQ(run.last.reason[f], Unseeable::kNotFound) << featureName(f);
  }
  for (FeatureId f : {kFrontLeft, kFrontRight, kFrontIntersection}) {
    EXPECT_TRUE(run.model.points[f].valid) << featureName(f);
  }
}

TEST(ViewPlanning, ReportsPointsOutOfTheHeadsRange) {
  const TargetSpec spec = test::defaultSpec();
  Box box;
  box.cx = 400;
  PanTiltHead head;
  TargetTracker tracker(spec);
  AimAngles a;
  ASSERT_EQ(head.aim(400, 60, spec.height_mm, &a), AimStatus::kOk);
  TargetEstimate e;
  // A partial first view, then the robot turns its back on the box.
  test::Window w;
  w.y0 = -40;
  inferTarget(test::render(spec, box, test::Sight::all(w)), spec, &e);
  tracker.merge(e, Pose2D());
  ViewPlanner planner(spec);
  const ViewPlan p = planner.plan(tracker.model(), Pose2D(0, 0, 3.14159), head);
  EXPECT_EQ(p.status, ViewPlan::Status::kStuck);
  EXPECT_NE(p.unseeable, 0);
  EXPECT_EQ(p.unseeable, p.missing);
  for (int f = 0; f < kNumFeatures; ++f) {
    if (p.missing & (1u << f)) {
      EXPECT_EQ(p.reason[f], Unseeable::kOutOfHeadRange);
    }
  }
}

TEST(ViewPlanning, NothingToDoWhenComplete) {
  const TargetSpec spec = test::defaultSpec();
  Box box;
  TargetTracker tracker(spec);
  TargetEstimate e;
  inferTarget(test::render(spec, box, test::Sight::all(test::Window{})), spec, &e);
  tracker.merge(e, Pose2D());
  ViewPlanner planner(spec);
  PanTiltHead head;
  EXPECT_EQ(planner.plan(tracker.model(), Pose2D(), head).status, ViewPlan::Status::kComplete);
  EXPECT_EQ(planner.plan(TargetEstimate{}, Pose2D(), head).status, ViewPlan::Status::kNoModel);
}
