#include <gtest/gtest.h>

#include <cmath>

#include "tools/sim/mjcf.h"
#include "tools/sim/robot_geometry.h"
#include "tools/sim/world.h"

using namespace hakobu;
using namespace hakobu::sim;

TEST(SimWorld, GeneratedModelHasTheRobotAndTheBox) {
  WorldSpec spec;
  World w(spec);
  EXPECT_GE(w.cameraId(), 0);
  PlanePose b = w.boxPose();
  EXPECT_NEAR(b.x_mm, spec.box.x_mm, 1e-6);
  EXPECT_NEAR(std::remainder(b.theta_rad - spec.box.theta_rad, 2 * ers7::kPi), 0.0, 1e-6);
  // Joint limits come from robot.h.
  int j = mj_name2id(w.model(), mjOBJ_JOINT, "head_tilt");
  ASSERT_GE(j, 0);
  EXPECT_NEAR(w.model()->jnt_range[2 * j], ers7::kJoints[ers7::kHeadTilt].min_rad, 1e-5);
}

TEST(SimWorld, BoxSettlesAndStaysPutWithoutContact) {
  WorldSpec spec;
  World w(spec);
  for (int i = 0; i < 500; ++i) w.step();
  PlanePose b = w.boxPose();
  EXPECT_NEAR(b.x_mm, spec.box.x_mm, 1.0);
  EXPECT_NEAR(b.y_mm, spec.box.y_mm, 1.0);
  EXPECT_LT(w.boxTilt(), 0.01);
  EXPECT_EQ(w.robotBoxContacts(), 0);
}

TEST(SimWorld, WalkingIntoTheBoxPushesItByContact) {
  WorldSpec spec;
  spec.box.x_mm = 300;
  spec.box.theta_rad = ers7::kPi;
  World w(spec);
  double j[ers7::kNumJoints] = {-0.3, 0, 0};
  for (int i = 0; i < 12; ++i) j[3 + i] = kDefaultStanceRad[i];
  int contacts = 0;
  for (int i = 0; i < 1500; ++i) {   // 3 s at 100 mm/s
    w.placeRobot(PlanePose{i * kPhysicsStepS * 100.0, 0, 0}, j);
    w.step();
    contacts += w.robotBoxContacts() > 0;
  }
  EXPECT_GT(contacts, 100);
  PlanePose b = w.boxPose();
  EXPECT_GT(b.x_mm, 300 + 60);   // pushed forward
  EXPECT_LT(std::abs(b.y_mm), 40);
  EXPECT_LT(w.boxTilt(), 0.2);    // not tipped over
}

TEST(SimWorld, BadBoxSizeIsReported) {
  WorldSpec spec;
  spec.box.width_mm = 30;
  EXPECT_THROW(World w(spec), std::runtime_error);
}
