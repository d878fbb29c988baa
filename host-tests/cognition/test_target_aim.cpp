// The view planner's head aimer over the real head kinematics: planned
// looks put the point on the optical axis, always within the joint limits.
#include <gtest/gtest.h>

#include <cmath>

#include "control/frames.h"
#include "control/head_kinematics.h"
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
