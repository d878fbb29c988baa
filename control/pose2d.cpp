#include "control/pose2d.h"

#include <cmath>

#include "hal/ers7/robot.h"

namespace hakobu::control {

double normalizeAngle(double a) {
  const double r = std::remainder(a, 2.0 * ers7::kPi);   // [-pi, pi]
  return r <= -ers7::kPi ? r + 2.0 * ers7::kPi : r;
}

double angleDiff(double to, double from) { return normalizeAngle(to - from); }

Pose2D::Pose2D(double x_mm, double y_mm, double theta_rad)
    : x(x_mm), y(y_mm), theta(normalizeAngle(theta_rad)) {}

Pose2D Pose2D::operator*(const Pose2D& b) const {
  const double c = std::cos(theta), s = std::sin(theta);
  return Pose2D(x + c * b.x - s * b.y, y + s * b.x + c * b.y, theta + b.theta);
}

Pose2D Pose2D::inverse() const {
  const double c = std::cos(theta), s = std::sin(theta);
  return Pose2D(-(c * x + s * y), s * x - c * y, -theta);
}

Eigen::Vector2d Pose2D::transform(const Eigen::Vector2d& p) const {
  return rotate(p) + Eigen::Vector2d(x, y);
}

Eigen::Vector2d Pose2D::inverseTransform(const Eigen::Vector2d& p) const {
  const double c = std::cos(theta), s = std::sin(theta);
  const double dx = p.x() - x, dy = p.y() - y;
  return {c * dx + s * dy, -s * dx + c * dy};
}

Eigen::Vector2d Pose2D::rotate(const Eigen::Vector2d& v) const {
  const double c = std::cos(theta), s = std::sin(theta);
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y()};
}

Eigen::Isometry3d Pose2D::toIsometry3d(double z_mm) const {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  t.translation() = Eigen::Vector3d(x, y, z_mm);
  return t;
}

Pose2D Pose2D::fromIsometry3d(const Eigen::Isometry3d& t) {
  const Eigen::Vector3d ax = t.linear().col(0);
  // A vertical x axis has no heading: fall back to the y axis's heading.
  const double yaw = (std::abs(ax.x()) + std::abs(ax.y()) > 1e-12)
                         ? std::atan2(ax.y(), ax.x())
                         : std::atan2(-t.linear()(0, 1), t.linear()(1, 1));
  return Pose2D(t.translation().x(), t.translation().y(), yaw);
}

bool nearlyEqual(const Pose2D& a, const Pose2D& b, double tol_mm, double tol_rad) {
  return std::abs(a.x - b.x) <= tol_mm && std::abs(a.y - b.y) <= tol_mm &&
         std::abs(angleDiff(a.theta, b.theta)) <= tol_rad;
}

}  // namespace hakobu::control
