// Standard Denavit-Hartenberg link transforms for the chains in
// hal/ers7/robot.h: Rz(theta + q) Tz(d) Tx(a) Rx(alpha).
#pragma once

#include <cmath>

#include <Eigen/Geometry>

#include "hal/ers7/robot.h"

namespace hakobu::control {

// The transform from link i's frame to link i-1's frame for joint angle q
// (q = 0 for fixed links).
inline Eigen::Isometry3d dhTransform(const ers7::DHLink& l, double q = 0.0) {
  const double ct = std::cos(l.theta + q), st = std::sin(l.theta + q);
  const double ca = std::cos(l.alpha), sa = std::sin(l.alpha);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() << ct, -st * ca, st * sa,
                st, ct * ca, -ct * sa,
                0.0, sa, ca;
  t.translation() << l.a * ct, l.a * st, l.d;
  return t;
}

}  // namespace hakobu::control
