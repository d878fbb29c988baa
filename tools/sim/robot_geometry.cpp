#include "tools/sim/robot_geometry.h"

#include <algorithm>
#include <cmath>

namespace hakobu::sim {

Pose3 dhTransform(const ers7::DHLink& l, double q) {
  Pose3 t = Pose3::Identity();
  t.rotate(Eigen::AngleAxisd(l.theta + q, Eigen::Vector3d::UnitZ()));
  t.translate(Eigen::Vector3d(l.a * 0.0, 0.0, l.d));
  t.translate(Eigen::Vector3d(l.a, 0.0, 0.0));
  t.rotate(Eigen::AngleAxisd(l.alpha, Eigen::Vector3d::UnitX()));
  return t;
}

std::array<Pose3, 5> headFrames(double tilt, double pan, double nod) {
  std::array<Pose3, 5> f;
  f[0] = dhTransform(ers7::kHeadChainFixed);
  f[1] = f[0] * dhTransform(ers7::kHeadChainJoints[0], tilt);
  f[2] = f[1] * dhTransform(ers7::kHeadChainJoints[1], pan);
  f[3] = f[2] * dhTransform(ers7::kHeadChainJoints[2], nod);
  f[4] = f[3] * dhTransform(ers7::kCameraLink);
  return f;
}

std::array<Pose3, 4> legFrames(ers7::Leg leg, const double q[3]) {
  const ers7::LegChain& c = ers7::kLegChains[leg];
  std::array<Pose3, 4> f;
  f[0] = dhTransform(c.fixed);
  f[1] = f[0] * dhTransform(c.joints[0], q[0]);
  f[2] = f[1] * dhTransform(c.joints[1], q[1]);
  f[3] = f[2] * dhTransform(c.joints[2], q[2]);
  return f;
}

// A stance the head camera can see from: legs bent a little, body level-ish.
const double kDefaultStanceRad[12] = {
    0.0, ers7::deg(8), ers7::deg(30),    // left front
    0.0, ers7::deg(8), ers7::deg(30),    // right front
    ers7::deg(-20), ers7::deg(8), ers7::deg(45),   // left rear
    ers7::deg(-20), ers7::deg(8), ers7::deg(45),   // right rear
};

Stance stanceFor(const double legs_rad[12]) {
  // Paw positions in the body frame; pick the lowest front and rear paws.
  double front_z = 1e9, front_x = 0, rear_z = 1e9, rear_x = 0;
  for (int l = 0; l < 4; ++l) {
    auto leg = static_cast<ers7::Leg>(l);
    Eigen::Vector3d p = legFrames(leg, legs_rad + 3 * l)[3].translation();
    if (ers7::isFront(leg)) {
      if (p.z() < front_z) { front_z = p.z(); front_x = p.x(); }
    } else if (p.z() < rear_z) {
      rear_z = p.z();
      rear_x = p.x();
    }
  }
  // Rotate the body by pitch so both contacts reach the same height.
  // Nose up positive: a point at body x rises by x*sin(pitch).
  double dx = front_x - rear_x;
  double pitch = std::atan2(rear_z - front_z, dx);   // front paw lower -> nose up
  // Height of the body origin: minus the contact height after rotation.
  double c = std::cos(pitch), s = std::sin(pitch);
  double zf = front_x * s + front_z * c;
  double zr = rear_x * s + rear_z * c;
  return {-std::min(zf, zr), pitch};
}

Eigen::Vector2d distortNormalised(const Eigen::Vector2d& n) {
  const auto& k = ers7::kCamera;
  double x = n.x(), y = n.y();
  double r2 = x * x + y * y;
  double radial = 1.0 + k.k1 * r2 + k.k2 * r2 * r2;
  double xd = x * radial + 2.0 * k.p1 * x * y + k.p2 * (r2 + 2.0 * x * x);
  double yd = y * radial + k.p1 * (r2 + 2.0 * y * y) + 2.0 * k.p2 * x * y;
  return {xd, yd};
}

Eigen::Vector2d undistortNormalised(const Eigen::Vector2d& d) {
  // Newton iterations on distort(n) = d with a numeric Jacobian.
  Eigen::Vector2d n = d;
  for (int it = 0; it < 20; ++it) {
    Eigen::Vector2d f = distortNormalised(n) - d;
    if (f.norm() < 1e-12) break;
    const double h = 1e-7;
    Eigen::Matrix2d J;
    J.col(0) = (distortNormalised(n + Eigen::Vector2d(h, 0)) - distortNormalised(n)) / h;
    J.col(1) = (distortNormalised(n + Eigen::Vector2d(0, h)) - distortNormalised(n)) / h;
    n -= J.inverse() * f;
  }
  return n;
}

Eigen::Vector2d normalisedToPixel(const Eigen::Vector2d& n) {
  const auto& k = ers7::kCamera;
  Eigen::Vector2d d = distortNormalised(n);
  return {k.fx * d.x() + k.cx + ers7::kPixelCornerOffset, k.fy * d.y() + k.cy + ers7::kPixelCornerOffset};
}

Eigen::Vector2d pixelToNormalised(const Eigen::Vector2d& px) {
  const auto& k = ers7::kCamera;
  Eigen::Vector2d d((px.x() - ers7::kPixelCornerOffset - k.cx) / k.fx,
                    (px.y() - ers7::kPixelCornerOffset - k.cy) / k.fy);
  return undistortNormalised(d);
}

Eigen::Matrix3d imageAxesInDhCamera() {
  // Columns: image right, image down, optical axis, as vectors in the DH
  // camera frame.  Found from the zero pose: the DH camera z is the optical
  // axis; image right is body -y and image down body -z there.
  Pose3 cam = cameraInBody(0, 0, 0);
  Eigen::Matrix3d R = cam.linear();
  Eigen::Matrix3d axes;
  axes.col(0) = R.transpose() * Eigen::Vector3d(0, -1, 0);
  axes.col(1) = R.transpose() * Eigen::Vector3d(0, 0, -1);
  axes.col(2) = R.transpose() * Eigen::Vector3d(1, 0, 0);
  return axes;
}

}  // namespace hakobu::sim
