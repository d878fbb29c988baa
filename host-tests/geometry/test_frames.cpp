#include <gtest/gtest.h>

#include <cmath>

#include "control/frames.h"
#include "hal/ers7/robot.h"

using hakobu::control::egoFromBody;
using hakobu::control::Frame;
using hakobu::control::FrameSet;
using hakobu::control::kNumFrames;
using hakobu::control::Pose2D;
using hakobu::ers7::kPi;

namespace {

Eigen::Isometry3d pose3(double x, double y, double z, double yaw, double pitch, double roll) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX())).toRotationMatrix();
  t.translation() = Eigen::Vector3d(x, y, z);
  return t;
}

FrameSet makeSet(int i) {
  FrameSet f;
  switch (i) {
    case 0: break;   // all identity
    case 1:
      f.body_from_camera = pose3(148.56, 0, 84.9, 0, 0, 0);
      f.ego_from_body = egoFromBody(138.0, 0.0, 0.0);
      f.world_from_ego = Pose2D(1000, 500, kPi / 2);
      f.world_from_object = Pose2D(1500, 800, -kPi / 4);
      break;
    case 2:
      f.body_from_camera = pose3(120, 30, 60, 0.4, -0.6, 0.1);
      f.ego_from_body = egoFromBody(120.0, 0.1, -0.05);
      f.world_from_ego = Pose2D(-300, 20, 3.0);
      f.world_from_object = Pose2D(0, 0, kPi);
      break;
    default:
      f.body_from_camera = pose3(-5, 2, 200, -1.2, 0.9, 2.0);
      f.ego_from_body = egoFromBody(90.0, -0.3, 0.25);
      f.world_from_ego = Pose2D(12345, -6789, -2.5);
      f.world_from_object = Pose2D(12000, -6500, 1.0);
      break;
  }
  return f;
}

constexpr Frame kAll[kNumFrames] = {Frame::kCamera, Frame::kBody, Frame::kEgocentric,
                                    Frame::kWorld, Frame::kObject};

double maxDiff(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.matrix() - b.matrix()).cwiseAbs().maxCoeff();
}

class FramePairs : public ::testing::TestWithParam<std::tuple<int, int, int>> {};

// Every pair of frames, for several frame sets: a point converted there and
// back returns; the transform and its reverse are inverses; composing through
// any third frame equals the direct transform.
TEST_P(FramePairs, RoundTripAndCompose) {
  const FrameSet f = makeSet(std::get<0>(GetParam()));
  const Frame a = kAll[std::get<1>(GetParam())];
  const Frame b = kAll[std::get<2>(GetParam())];
  const Eigen::Vector3d p(321.0, -45.5, 77.0);
  const Eigen::Vector3d back = f.convert(f.convert(p, a, b), b, a);
  EXPECT_LT((back - p).norm(), 1e-8) << frameName(a) << "->" << frameName(b);
  EXPECT_LT(maxDiff(f.transform(a, b) * f.transform(b, a), Eigen::Isometry3d::Identity()), 1e-9);
  for (Frame c : kAll) {
    EXPECT_LT(maxDiff(f.transform(a, c) * f.transform(c, b), f.transform(a, b)), 1e-8)
        << frameName(a) << "<-" << frameName(c) << "<-" << frameName(b);
  }
  // Directions ignore translation.
  const Eigen::Vector3d v(0.0, 0.0, 1.0);
  EXPECT_LT((f.convertDirection(v, a, b) - f.transform(b, a).linear() * v).norm(), 1e-12);
  // The planar transform agrees with the 3-D one for floor frames.
  Pose2D t;
  const bool planar = f.planar(b, a, &t);
  EXPECT_EQ(planar, isPlanar(a) && isPlanar(b));
  if (planar) {
    const Eigen::Vector3d q = f.convert(p, a, b);
    const Eigen::Vector2d q2 = t * Eigen::Vector2d(p.x(), p.y());
    EXPECT_NEAR(q.x(), q2.x(), 1e-8);
    EXPECT_NEAR(q.y(), q2.y(), 1e-8);
    EXPECT_NEAR(q.z(), p.z(), 1e-9);   // floor frames share z
    Eigen::Vector2d q3;
    ASSERT_TRUE(f.convert2d(Eigen::Vector2d(p.x(), p.y()), a, b, &q3));
    EXPECT_LT((q3 - q2).norm(), 1e-12);
  } else {
    Eigen::Vector2d q3(7, 7);
    EXPECT_FALSE(f.convert2d(Eigen::Vector2d(1, 2), a, b, &q3));
    EXPECT_EQ(q3, Eigen::Vector2d(7, 7));
  }
}

INSTANTIATE_TEST_SUITE_P(AllPairs, FramePairs,
                         ::testing::Combine(::testing::Range(0, 4), ::testing::Range(0, kNumFrames),
                                            ::testing::Range(0, kNumFrames)));

// Hand-computed chain (set 1): the camera 148.56 ahead of and 84.9 above the
// body origin, the body 138 above the floor, the robot at (1000, 500) facing
// +y.  A point 1000 mm straight ahead of the camera is, egocentrically, at
// (1148.56, 0, 222.9); in the world, rotated 90 deg: (1000, 1648.56, 222.9).
TEST(Frames, HandComputedChain) {
  const FrameSet f = makeSet(1);
  const Eigen::Vector3d ahead(1000, 0, 0);   // in the camera frame as given (pose3 has no camera axes)
  const Eigen::Vector3d e = f.convert(ahead, Frame::kCamera, Frame::kEgocentric);
  EXPECT_NEAR(e.x(), 1148.56, 1e-9);
  EXPECT_NEAR(e.y(), 0.0, 1e-9);
  EXPECT_NEAR(e.z(), 222.9, 1e-9);
  const Eigen::Vector3d w = f.convert(ahead, Frame::kCamera, Frame::kWorld);
  EXPECT_NEAR(w.x(), 1000.0, 1e-9);
  EXPECT_NEAR(w.y(), 1648.56, 1e-9);
  EXPECT_NEAR(w.z(), 222.9, 1e-9);
  // The object at (1500, 800) turned -45 deg: the world point (1500+100/sqrt2,
  // 800-100/sqrt2) is 100 along the object's +x.
  const double s = 100.0 / std::sqrt(2.0);
  const Eigen::Vector3d o = f.convert(Eigen::Vector3d(1500 + s, 800 - s, 50), Frame::kWorld, Frame::kObject);
  EXPECT_NEAR(o.x(), 100.0, 1e-9);
  EXPECT_NEAR(o.y(), 0.0, 1e-9);
  EXPECT_NEAR(o.z(), 50.0, 1e-12);
}

// egoFromBody: nose-up pitch raises the body's +x axis; left-side-up roll
// raises its +y axis; the origin sits height_mm above the floor.
TEST(Frames, EgoFromBodySigns) {
  const Eigen::Isometry3d up = egoFromBody(130.0, 0.2, 0.0);
  EXPECT_GT((up.linear() * Eigen::Vector3d::UnitX()).z(), 0.0);
  EXPECT_NEAR((up.linear() * Eigen::Vector3d::UnitX()).z(), std::sin(0.2), 1e-12);
  EXPECT_NEAR(up.translation().z(), 130.0, 1e-12);
  const Eigen::Isometry3d left = egoFromBody(130.0, 0.0, 0.1);
  EXPECT_NEAR((left.linear() * Eigen::Vector3d::UnitY()).z(), std::sin(0.1), 1e-12);
  // With both, the body's x axis still has no sideways (y) component: the
  // egocentric x is the heading.
  const Eigen::Isometry3d both = egoFromBody(100.0, 0.3, -0.4);
  EXPECT_NEAR((both.linear() * Eigen::Vector3d::UnitX()).y(), 0.0, 1e-12);
  // The body origin drops onto the floor at the egocentric origin.
  EXPECT_LT((both * Eigen::Vector3d::Zero() - Eigen::Vector3d(0, 0, 100)).norm(), 1e-12);
}

TEST(Frames, Names) {
  EXPECT_STREQ(frameName(Frame::kCamera), "camera");
  EXPECT_STREQ(frameName(Frame::kObject), "object");
  EXPECT_STREQ(frameName(static_cast<Frame>(42)), "?");
}

}  // namespace
