#include <gtest/gtest.h>

#include <cmath>

#include "control/frames.h"
#include "control/head_kinematics.h"
#include "control/leg_kinematics.h"
#include "hal/ers7/robot.h"
#include "vision/camera_model.h"

using namespace hakobu::vision;
namespace ctl = hakobu::control;
namespace ers7 = hakobu::ers7;

namespace {

const CameraModel kCam;

// The camera's pose in the egocentric frame for head angles, the robot
// standing with all leg joints at zero.
Eigen::Isometry3d egoFromCamera(const ctl::HeadAngles& h) {
  return ctl::egoFromBody(ctl::bodyPosture(ctl::LegSet{})) * ctl::bodyFromCamera(h);
}

// A camera at height_mm above the floor looking straight down, image right =
// frame +x... (camera x = +x, camera y = -y, camera z = -z).
Eigen::Isometry3d lookingDown(double height_mm) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() << 1, 0, 0,
                0, -1, 0,
                0, 0, -1;
  t.translation() = Eigen::Vector3d(0, 0, height_mm);
  return t;
}

TEST(CameraModel, ConventionsAndRobotNumbers) {
  EXPECT_EQ(kCam.width(), 208);
  EXPECT_EQ(kCam.height(), 160);
  EXPECT_DOUBLE_EQ(kCam.intrinsics().fx, 198.807);
  // Bouguet's origin is the top-left pixel's centre: hakobu's (0.5, 0.5).
  EXPECT_EQ(bouguetToImage({0, 0}), Eigen::Vector2d(0.5, 0.5));
  EXPECT_EQ(pixelCentre(0, 0), Eigen::Vector2d(0.5, 0.5));
  EXPECT_EQ(imageToBouguet(pixelCentre(207, 159)), Eigen::Vector2d(207, 159));
  EXPECT_NEAR(kCam.principalPoint().x(), 103.189, 1e-12);
  EXPECT_NEAR(kCam.principalPoint().y(), 85.540, 1e-12);
  Eigen::Vector3d ray;
  ASSERT_TRUE(kCam.imageToRay(kCam.principalPoint(), &ray));
  EXPECT_LT((ray - Eigen::Vector3d::UnitZ()).norm(), 1e-12);
  EXPECT_TRUE(kCam.inImage({0, 0}));
  EXPECT_TRUE(kCam.inImage({207.999, 159.999}));
  EXPECT_FALSE(kCam.inImage({208, 10}));
  EXPECT_FALSE(kCam.inImage({-0.001, 10}));
}

// By hand for xn = (0.3, -0.2): r2 = 0.13, s = 1 - 0.147 * 0.13 + 0.385 * 0.13^2
// = 0.9873965; xd = 0.3 s + 2 p1 (0.3)(-0.2) + p2 (0.13 + 0.18) = 0.29667654;
// yd = -0.2 s + p1 (0.13 + 0.08) + 2 p2 (0.3)(-0.2) = -0.19822558;
// u = 198.807 xd + 102.689 + 0.5 = 162.170373, v = 200.333 yd + 85.040 + 0.5 = 45.828875.
TEST(CameraModel, DistortionHandComputed) {
  const Eigen::Vector2d d = kCam.distort({0.3, -0.2});
  EXPECT_NEAR(d.x(), 0.29667654, 1e-12);
  EXPECT_NEAR(d.y(), -0.19822558, 1e-12);
  const Eigen::Vector2d uv = kCam.normalizedToImage({0.3, -0.2});
  EXPECT_NEAR(uv.x(), 162.170373, 1e-6);
  EXPECT_NEAR(uv.y(), 45.828875, 1e-6);
  // Image x right = camera x: a ray to the right lands right of the centre.
  Eigen::Vector2d right;
  ASSERT_EQ(kCam.rayToImage({0.1, 0.0, 1.0}, &right), ProjectStatus::kOk);
  EXPECT_GT(right.x(), kCam.principalPoint().x());
}

TEST(CameraModel, DistortJacobianMatchesFiniteDifferences) {
  for (double x : {-0.6, -0.2, 0.0, 0.35, 0.55})
    for (double y : {-0.45, 0.0, 0.1, 0.4}) {
      const Eigen::Matrix2d j = kCam.distortJacobian({x, y});
      const double h = 1e-6;
      for (int c = 0; c < 2; ++c) {
        Eigen::Vector2d e = Eigen::Vector2d::Zero();
        e[c] = h;
        const Eigen::Vector2d fd = (kCam.distort(Eigen::Vector2d(x, y) + e) -
                                    kCam.distort(Eigen::Vector2d(x, y) - e)) / (2 * h);
        EXPECT_LT((fd - j.col(c)).norm(), 1e-8) << x << "," << y;
      }
    }
}

// Every 4th pixel of the image, corners and far edges included: image -> ray
// -> image returns within 1e-9 px.
TEST(CameraModel, ImageRayImageRoundTripOverTheImage) {
  int n = 0;
  for (int v = 0; v <= 160; v += 4)
    for (int u = 0; u <= 208; u += 4) {
      const Eigen::Vector2d uv(u, v);
      Eigen::Vector3d ray;
      ASSERT_TRUE(kCam.imageToRay(uv, &ray)) << u << "," << v;
      EXPECT_NEAR(ray.norm(), 1.0, 1e-12);
      EXPECT_GT(ray.z(), 0.0);
      Eigen::Vector2d back;
      ASSERT_EQ(kCam.rayToImage(ray, &back), ProjectStatus::kOk);
      EXPECT_LT((back - uv).norm(), 1e-9) << u << "," << v;
      ++n;
    }
  EXPECT_EQ(n, 41 * 53);
}

TEST(CameraModel, FieldOfViewMatchesTheDataSheet) {
  // Rays through the middle of the left and right (top and bottom) edges.
  Eigen::Vector3d l, r, t, b;
  ASSERT_TRUE(kCam.imageToRay({0, kCam.principalPoint().y()}, &l));
  ASSERT_TRUE(kCam.imageToRay({208, kCam.principalPoint().y()}, &r));
  ASSERT_TRUE(kCam.imageToRay({kCam.principalPoint().x(), 0}, &t));
  ASSERT_TRUE(kCam.imageToRay({kCam.principalPoint().x(), 160}, &b));
  const double h = std::acos(l.dot(r)) * 180 / ers7::kPi, v = std::acos(t.dot(b)) * 180 / ers7::kPi;
  // 56.9 x 45.2 deg per Sony; the calibration gives within a degree or two.
  EXPECT_NEAR(h, 56.9, 2.0);
  EXPECT_NEAR(v, 45.2, 2.0);
}

TEST(CameraModel, BehindCameraAndBadInput) {
  Eigen::Vector2d uv(-7, -7);
  EXPECT_EQ(kCam.rayToImage({0.1, 0.1, 0.0}, &uv), ProjectStatus::kBehindCamera);
  EXPECT_EQ(kCam.rayToImage({0.1, 0.1, -1.0}, &uv), ProjectStatus::kBehindCamera);
  EXPECT_EQ(kCam.rayToImage({NAN, 0.1, 1.0}, &uv), ProjectStatus::kBadInput);
  EXPECT_EQ(uv, Eigen::Vector2d(-7, -7));   // untouched
  Eigen::Vector3d ray;
  EXPECT_FALSE(kCam.imageToRay({NAN, 3}, &ray));
  EXPECT_FALSE(kCam.imageToRay({INFINITY, 3}, &ray));
  const Eigen::Isometry3d pose = egoFromCamera({});
  EXPECT_EQ(kCam.pointToImage(pose, {-100, 0, 0}, &uv), ProjectStatus::kBehindCamera);
  EXPECT_EQ(kCam.projectToPlane(pose, {NAN, 100}, 0.0).status, ProjectStatus::kBadInput);
  EXPECT_EQ(kCam.projectToPlane(pose, {100, 100}, NAN).status, ProjectStatus::kBadInput);
}

TEST(CameraModel, ForLayerScalesWithTheImage) {
  const CameraModel m = kCam.forLayer(104, 80);
  EXPECT_EQ(m.width(), 104);
  EXPECT_NEAR(m.principalPoint().x(), kCam.principalPoint().x() / 2, 1e-12);
  EXPECT_NEAR(m.principalPoint().y(), kCam.principalPoint().y() / 2, 1e-12);
  for (const Eigen::Vector2d& uv : {Eigen::Vector2d(3, 4), Eigen::Vector2d(100, 70), Eigen::Vector2d(52, 40)}) {
    Eigen::Vector3d a, b;
    ASSERT_TRUE(m.imageToRay(uv, &a));
    ASSERT_TRUE(kCam.imageToRay(2 * uv, &b));
    EXPECT_LT((a - b).norm(), 1e-12);
  }
}

struct HeadCase { const char* what; ctl::HeadAngles head; double plane_z; };
// Readable test parameters (gtest prints unknown structs as raw bytes).
static void PrintTo(const HeadCase& c, std::ostream* os) { *os << c.what; }
class PlaneRoundTrip : public ::testing::TestWithParam<HeadCase> {};

// A plane point seen in the image projects back onto itself within 0.01 mm,
// and an image point projected onto the plane lands back on its pixel.
TEST_P(PlaneRoundTrip, PlaneImagePlane) {
  const HeadCase c = GetParam();
  const Eigen::Isometry3d pose = egoFromCamera(c.head);
  int seen = 0;
  double worst_mm = 0.0;
  // Plane points spread over the visible part of the plane: where a pixel
  // grid meets it, moved off the grid by a few mm.
  for (int gv = 0; gv <= 160; gv += 8)
    for (int gu = 0; gu <= 208; gu += 8) {
      const PlanePoint seed = kCam.projectToPlane(pose, Eigen::Vector2d(gu, gv), c.plane_z);
      if (seed.status != ProjectStatus::kOk) continue;
      const Eigen::Vector3d p = seed.point + Eigen::Vector3d(3.7, -2.1, 0.0);
      Eigen::Vector2d uv;
      if (kCam.pointToImage(pose, p, &uv) != ProjectStatus::kOk || !kCam.inImage(uv)) continue;
      const PlanePoint back = kCam.projectToPlane(pose, uv, c.plane_z);
      ASSERT_EQ(back.status, ProjectStatus::kOk) << c.what << " " << p.transpose();
      worst_mm = std::max(worst_mm, (back.point - p).norm());
      EXPECT_NEAR(back.range_mm, (p - pose.translation()).norm(), 1e-6);
      ++seen;
    }
  EXPECT_GE(seen, 100) << c.what;
  EXPECT_LT(worst_mm, 0.01) << c.what;
  for (int v = 0; v <= 160; v += 8)
    for (int u = 0; u <= 208; u += 8) {
      const PlanePoint p = kCam.projectToPlane(pose, Eigen::Vector2d(u, v), c.plane_z);
      if (p.status != ProjectStatus::kOk) {
        EXPECT_EQ(p.point, Eigen::Vector3d::Zero());
        continue;
      }
      ASSERT_TRUE(p.point.allFinite());
      EXPECT_EQ(p.point.z(), c.plane_z);
      EXPECT_GT((pose.inverse() * p.point).z(), 0.0) << "in front of the camera";
      EXPECT_LE(p.range_mm, kDefaultMaxRangeMm);
      Eigen::Vector2d uv;
      ASSERT_EQ(kCam.pointToImage(pose, p.point, &uv), ProjectStatus::kOk);
      EXPECT_LT((uv - Eigen::Vector2d(u, v)).norm(), 1e-6);
    }
}

INSTANTIATE_TEST_SUITE_P(Table, PlaneRoundTrip, ::testing::Values(
    HeadCase{"level, floor", {0, 0, 0}, 0.0},
    HeadCase{"looking down, floor", {-0.6, 0, 0}, 0.0},
    HeadCase{"down and left, floor", {-0.4, 0.7, -0.1}, 0.0},
    HeadCase{"down and right, box top", {-0.8, -0.9, 0.3}, 100.0},
    HeadCase{"nodding down, box top", {0.0, 0.2, -0.26}, 120.0},
    HeadCase{"steep, floor", {-1.3, 0.0, -0.26}, 0.0}));

TEST(PlaneProjection, HorizonAndAbove) {
  // Level camera 100 mm up at z = 100, optical axis along +x: the principal
  // point's ray is parallel to the plane z = 0... and to z = 100 exactly.
  Eigen::Isometry3d level = Eigen::Isometry3d::Identity();
  level.linear() << 0, 0, 1,
                    -1, 0, 0,
                    0, -1, 0;
  level.translation() = Eigen::Vector3d(0, 0, 100);
  const Eigen::Vector2d pp = kCam.principalPoint();
  EXPECT_EQ(kCam.projectToPlane(level, pp, 0.0).status, ProjectStatus::kParallel);
  EXPECT_EQ(kCam.projectToPlane(level, pp - Eigen::Vector2d(0, 10), 0.0).status, ProjectStatus::kAboveHorizon);
  EXPECT_EQ(kCam.projectToPlane(level, {5, 2}, 0.0).status, ProjectStatus::kAboveHorizon);
  // Just below the horizon the floor is farther than the range limit.
  EXPECT_EQ(kCam.projectToPlane(level, pp + Eigen::Vector2d(0, 0.5), 0.0).status, ProjectStatus::kBeyondRange);
  const PlanePoint near = kCam.projectToPlane(level, pp + Eigen::Vector2d(0, 40), 0.0);
  ASSERT_EQ(near.status, ProjectStatus::kOk);
  // Camera at or below the plane: its top face is not visible.
  EXPECT_EQ(kCam.projectToPlane(level, pp + Eigen::Vector2d(0, 40), 100.0).status, ProjectStatus::kCameraNotAbove);
  EXPECT_EQ(kCam.projectToPlane(level, pp + Eigen::Vector2d(0, 40), 150.0).status, ProjectStatus::kCameraNotAbove);
  // A larger range limit accepts the far point, a smaller one refuses the near one.
  EXPECT_EQ(kCam.projectToPlane(level, pp + Eigen::Vector2d(0, 0.5), 0.0, 1e6).status, ProjectStatus::kOk);
  EXPECT_EQ(kCam.projectToPlane(level, pp + Eigen::Vector2d(0, 40), 0.0, 100.0).status, ProjectStatus::kBeyondRange);
  EXPECT_STREQ(projectStatusName(ProjectStatus::kAboveHorizon), "ray above the plane's horizon");
}

// Straight down from 500 mm with an ideal pinhole (f = 200 px): one pixel is
// 500 / 200 = 2.5 mm on the floor in every direction.
TEST(PlaneUncertainty, PinholeLookingDownHandComputed) {
  const CameraModel ideal(ers7::CameraIntrinsics{200, 200, 103.5, 79.5, 0, 0, 0, 0}, 208, 160);
  const PlaneUncertainty u = ideal.planeUncertainty(lookingDown(500), ideal.principalPoint(), 0.0);
  ASSERT_EQ(u.status, ProjectStatus::kOk);
  EXPECT_NEAR(u.max_mm_per_px, 2.5, 1e-12);
  EXPECT_NEAR(u.min_mm_per_px, 2.5, 1e-12);
  EXPECT_NEAR(u.jacobian(0, 0), 2.5, 1e-12);    // +u is camera x = +x
  EXPECT_NEAR(u.jacobian(1, 1), -2.5, 1e-12);   // +v is camera y = -y
  EXPECT_NEAR(u.covariance(2.0)(0, 0), 25.0, 1e-9);
  // 100 mm high box top: 400 mm from the camera, 2 mm/px.
  EXPECT_NEAR(ideal.planeUncertainty(lookingDown(500), ideal.principalPoint(), 100.0).max_mm_per_px, 2.0, 1e-12);
}

TEST(PlaneUncertainty, MatchesFiniteDifferencesAndGrowsWithDistance) {
  const Eigen::Isometry3d pose = egoFromCamera({-0.5, 0.3, 0.0});
  double prev = 0.0;
  for (int v = 159; v >= 60; v -= 11) {   // from near (image bottom) to far
    const Eigen::Vector2d uv(104.0, v + 0.5);
    const PlaneUncertainty u = kCam.planeUncertainty(pose, uv, 0.0);
    ASSERT_EQ(u.status, ProjectStatus::kOk) << v;
    const double h = 1e-3;
    for (int c = 0; c < 2; ++c) {
      Eigen::Vector2d e = Eigen::Vector2d::Zero();
      e[c] = h;
      const PlanePoint a = kCam.projectToPlane(pose, uv + e, 0.0), b = kCam.projectToPlane(pose, uv - e, 0.0);
      const Eigen::Vector2d fd = (a.point - b.point).head<2>() / (2 * h);
      EXPECT_LT((fd - u.jacobian.col(c)).norm(), 1e-4 * (1 + fd.norm())) << v;
    }
    EXPECT_GE(u.max_mm_per_px, u.min_mm_per_px);
    EXPECT_NEAR((u.jacobian * u.jacobian.transpose() * u.worst_direction).norm(),
                u.max_mm_per_px * u.max_mm_per_px, 1e-6 * u.max_mm_per_px * u.max_mm_per_px);
    EXPECT_GT(u.max_mm_per_px, prev) << "farther points are less certain";
    prev = u.max_mm_per_px;
  }
  EXPECT_EQ(kCam.planeUncertainty(pose, {104, 0}, 5000.0).status, ProjectStatus::kCameraNotAbove);
}

TEST(SegmentProjection, BothEndsVisible) {
  const Eigen::Isometry3d pose = egoFromCamera({-0.5, 0.0, 0.0});
  const PlaneSegment s = kCam.projectSegmentToPlane(pose, {20, 120}, {190, 140}, 0.0);
  ASSERT_EQ(s.status, ProjectStatus::kOk);
  EXPECT_FALSE(s.clipped_a || s.clipped_b);
  EXPECT_LT((s.a - kCam.projectToPlane(pose, {20, 120}, 0.0).point).norm(), 1e-12);
  EXPECT_LT((s.b - kCam.projectToPlane(pose, {190, 140}, 0.0).point).norm(), 1e-12);
}

TEST(SegmentProjection, CutAtTheHorizon) {
  const Eigen::Isometry3d pose = egoFromCamera({0, 0, 0});   // level-ish: horizon in the image
  const Eigen::Vector2d top(100, 2), bottom(110, 158);
  ASSERT_NE(kCam.projectToPlane(pose, top, 0.0).status, ProjectStatus::kOk);
  ASSERT_EQ(kCam.projectToPlane(pose, bottom, 0.0).status, ProjectStatus::kOk);
  const PlaneSegment s = kCam.projectSegmentToPlane(pose, top, bottom, 0.0);
  ASSERT_EQ(s.status, ProjectStatus::kOk);
  EXPECT_TRUE(s.clipped_a);
  EXPECT_FALSE(s.clipped_b);
  EXPECT_GT(s.t_a, 0.0);
  EXPECT_LT(s.t_a, 1.0);
  // The cut end lies at the range limit, on the segment's image line.
  EXPECT_NEAR((s.a - pose.translation()).norm(), kDefaultMaxRangeMm, 1.0);
  Eigen::Vector2d uv;
  ASSERT_EQ(kCam.pointToImage(pose, s.a, &uv), ProjectStatus::kOk);
  EXPECT_LT((uv - (top + s.t_a * (bottom - top))).norm(), 1e-6);
  // Reversed, the other end is flagged.
  const PlaneSegment r = kCam.projectSegmentToPlane(pose, bottom, top, 0.0);
  EXPECT_TRUE(r.clipped_b);
  EXPECT_FALSE(r.clipped_a);
  EXPECT_LT((r.b - s.a).norm(), 1.0);
  // Wholly above the horizon: nothing.
  const PlaneSegment none = kCam.projectSegmentToPlane(pose, {10, 3}, {200, 5}, 0.0);
  EXPECT_NE(none.status, ProjectStatus::kOk);
}

TEST(SegmentProjection, MiddlePartOfALongLine) {
  // Only the middle of the image segment is within a 260 mm range limit.
  const CameraModel ideal(ers7::CameraIntrinsics{200, 200, 103.5, 79.5, 0, 0, 0, 0}, 208, 160);
  const Eigen::Isometry3d pose = lookingDown(250);
  const PlaneSegment s = ideal.projectSegmentToPlane(pose, {0, 80}, {208, 80}, 0.0, 260.0);
  ASSERT_EQ(s.status, ProjectStatus::kOk);
  EXPECT_TRUE(s.clipped_a && s.clipped_b);
  // Range 260 from 250 up: |x| = sqrt(260^2 - 250^2) = 71.414 mm on each side
  // (the image edges would be 104 / 200 * 250 = 130 mm out).
  EXPECT_NEAR(s.a.x(), -71.414, 0.001);
  EXPECT_NEAR(s.b.x(), 71.414, 0.001);
  EXPECT_NEAR(s.a.y(), 0.0, 1e-9);
}

// Across the modules: head angles from lookAt put a floor point on the
// principal point, and the camera model projects the principal point back
// onto that floor point (the camera frame of head kinematics is the camera
// model's: z optical axis, x image right, y image down).
TEST(Integration, LookAtThenProjectPrincipalPoint) {
  const ctl::BodyPosture posture = ctl::bodyPosture(ctl::LegSet{});
  const Eigen::Isometry3d ego_from_body = ctl::egoFromBody(posture);
  for (const Eigen::Vector3d& target_ego : {Eigen::Vector3d(400, 0, 0), Eigen::Vector3d(300, 250, 0),
                                            Eigen::Vector3d(700, -400, 0), Eigen::Vector3d(250, 0, 100)}) {
    const Eigen::Vector3d target_body = ego_from_body.inverse() * target_ego;
    const ctl::HeadIkResult r = ctl::lookAt(target_body, 0.0);
    ASSERT_EQ(r.status, ctl::HeadIkStatus::kOk) << target_ego.transpose();
    const Eigen::Isometry3d pose = ego_from_body * ctl::bodyFromCamera(r.angles);
    const PlanePoint p = kCam.projectToPlane(pose, kCam.principalPoint(), target_ego.z());
    ASSERT_EQ(p.status, ProjectStatus::kOk);
    EXPECT_LT((p.point - target_ego).norm(), 1e-4) << target_ego.transpose();
    // With the pan held at 0 a target on the robot's left (+y) appears left
    // of the principal point: image right is body -y.
    Eigen::Vector2d uv;
    ASSERT_EQ(kCam.pointToImage(ego_from_body * ctl::bodyFromCamera({r.angles.tilt, 0.0, r.angles.nod}),
                                target_ego, &uv), ProjectStatus::kOk);
    if (target_ego.y() > 1.0) {
      EXPECT_LT(uv.x(), kCam.principalPoint().x());
    } else if (target_ego.y() < -1.0) {
      EXPECT_GT(uv.x(), kCam.principalPoint().x());
    }
  }
}

}  // namespace
