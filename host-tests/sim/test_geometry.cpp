#include <gtest/gtest.h>

#include "control/leg_kinematics.h"
#include "tools/sim/robot_geometry.h"

using namespace hakobu;
using namespace hakobu::sim;

TEST(SimGeometry, PawsAtZeroMatchTheRobotDescription) {
  // ERS7.md: front paws at (69.0, +-67.2, -139.5), rear at (-55.5, +-67.2, -137.2).
  struct Case { ers7::Leg leg; double x, y, z; } cases[] = {
      {ers7::kLeftFront, 69.0, 67.2, -139.5}, {ers7::kRightFront, 69.0, -67.2, -139.5},
      {ers7::kLeftRear, -55.5, 67.2, -137.2}, {ers7::kRightRear, -55.5, -67.2, -137.2}};
  for (const auto& c : cases) {
    Eigen::Vector3d p = control::pawInBody(c.leg, control::LegAngles{});
    EXPECT_NEAR(p.x(), c.x, 0.1) << c.leg;
    EXPECT_NEAR(p.y(), c.y, 0.1) << c.leg;
    EXPECT_NEAR(p.z(), c.z, 0.1) << c.leg;
  }
}

TEST(SimGeometry, CameraLooksAheadAndFollowsTheSignConventions) {
  Pose3 c = cameraInBody(0, 0, 0);
  EXPECT_NEAR(c.linear().col(2).x(), 1.0, 1e-9);            // optical axis body +x
  EXPECT_NEAR(c.linear().col(0).y(), -1.0, 1e-9);           // image right body -y
  EXPECT_NEAR(c.linear().col(1).z(), -1.0, 1e-9);           // image down body -z
  EXPECT_GT(cameraInBody(0, 0.3, 0).linear().col(2).y(), 0.2);    // pan left
  EXPECT_LT(cameraInBody(-0.3, 0, 0).linear().col(2).z(), -0.2);   // tilt down
  EXPECT_GT(cameraInBody(0, 0, 0.3).linear().col(2).z(), 0.2);     // nod up
}

TEST(SimGeometry, CameraModelIsTheCalibrationWithHakobuPixels) {
  const vision::CameraModel& m = cameraModel();
  EXPECT_EQ(m.width(), ers7::kImageWidth);
  EXPECT_EQ(m.height(), ers7::kImageHeight);
  for (double u : {0.0, 50.0, 104.0, 208.0})
    for (double v : {0.0, 80.0, 160.0}) {
      Eigen::Vector2d n;
      ASSERT_TRUE(m.imageToNormalized({u, v}, &n));
      Eigen::Vector2d back = m.normalizedToImage(n);
      EXPECT_NEAR(back.x(), u, 1e-6);
      EXPECT_NEAR(back.y(), v, 1e-6);
    }
  Eigen::Vector2d centre = m.normalizedToImage({0, 0});
  EXPECT_NEAR(centre.x(), ers7::kCamera.cx + 0.5, 1e-9);
  EXPECT_NEAR(centre.y(), ers7::kCamera.cy + 0.5, 1e-9);
}

TEST(SimGeometry, DefaultStanceStandsLevelEnough) {
  Stance s = stanceFor(kDefaultStanceRad);
  EXPECT_GT(s.height_mm, 100);
  EXPECT_LT(s.height_mm, 150);
  EXPECT_LT(std::abs(s.pitch_rad), 0.15);
}
