// A body velocity in the egocentric frame: what the waypoint executor asks
// of the walk, what the walk engine executes, what odometry integrates.
#pragma once

namespace hakobu::control {

struct WalkVelocity {
  double vx_mm_s = 0;      // forward (mm/s)
  double vy_mm_s = 0;      // left (mm/s)
  double omega_rad_s = 0;  // counter-clockwise turn rate (rad/s)
};

inline bool isZero(const WalkVelocity& v) {
  return v.vx_mm_s == 0 && v.vy_mm_s == 0 && v.omega_rad_s == 0;
}

}  // namespace hakobu::control
