// A pose on the floor plane (x, y in mm, theta in rad, counter-clockwise from
// +x), and the one angle normalisation hakobu uses everywhere.
//
// A Pose2D "a_from_b" is the pose of frame b expressed in frame a: it maps
// coordinates in b to coordinates in a, `p_a = a_from_b * p_b`, and composes
// like transforms: `a_from_c = a_from_b * b_from_c`.  Frames and sign
// conventions: docs/frames.md.
//
// Robot-side: no heap, no exceptions; all functions are O(1).
#pragma once

#include <Eigen/Geometry>

namespace hakobu::control {

// The angle equal to `a` modulo 2 pi in (-pi, pi].  Exact for finite input
// (std::remainder is exact); NaN and infinities give NaN.
double normalizeAngle(double a);

// Signed smallest rotation from `from` to `to`, in (-pi, pi].
double angleDiff(double to, double from);

struct Pose2D {
  double x = 0.0;       // mm
  double y = 0.0;       // mm
  double theta = 0.0;   // rad, kept in (-pi, pi] by every operation below

  constexpr Pose2D() = default;
  Pose2D(double x_mm, double y_mm, double theta_rad);   // normalises theta

  // this * b: b is given in this pose's frame; the result in this pose's parent.
  Pose2D operator*(const Pose2D& b) const;
  // The pose that undoes this one: inverse() * (*this) is the identity.
  Pose2D inverse() const;
  // A point given in this pose's frame, expressed in the parent frame.
  Eigen::Vector2d operator*(const Eigen::Vector2d& p) const { return transform(p); }
  Eigen::Vector2d transform(const Eigen::Vector2d& p) const;
  // A point given in the parent frame, expressed in this pose's frame.
  Eigen::Vector2d inverseTransform(const Eigen::Vector2d& p) const;
  // A direction (no translation) from this frame to the parent.
  Eigen::Vector2d rotate(const Eigen::Vector2d& v) const;
  // This pose relative to `ref` (both in the same parent): ref.inverse() * this.
  Pose2D relativeTo(const Pose2D& ref) const { return ref.inverse() * (*this); }

  Eigen::Vector2d translation() const { return {x, y}; }
  // The same transform in 3-D: a rotation about z by theta and a translation
  // (x, y, z_mm).
  Eigen::Isometry3d toIsometry3d(double z_mm = 0.0) const;
  // The planar part of a 3-D transform: translation x, y and the heading of
  // its x axis projected onto the floor (yaw).  Drops z, pitch and roll.
  static Pose2D fromIsometry3d(const Eigen::Isometry3d& t);
};

// Poses equal within tolerances (angle difference taken modulo 2 pi).
bool nearlyEqual(const Pose2D& a, const Pose2D& b, double tol_mm, double tol_rad);

}  // namespace hakobu::control
