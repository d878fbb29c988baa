// The exact test worlds of host-tests/pilot: what the robot tells the Pilot
// every 32 ms motion cycle (odometry, which is the truth there, and the
// status of the queue it is walking).
#pragma once

#include <cstdint>

#include "control/pilot.h"

namespace hakobu::control::testing {

inline void feedOdometryAndStatus(Pilot& p, std::uint64_t now, const pilot::Pose& robot, double distance_mm,
                                  std::uint32_t queue_id, std::uint8_t queue_state) {
  msg::Odometry o{};
  o.timestamp_us = now;
  o.x_mm = static_cast<float>(robot.x);
  o.y_mm = static_cast<float>(robot.y);
  o.theta_rad = static_cast<float>(robot.theta);
  o.distance_mm = static_cast<float>(distance_mm);
  p.onOdometry(o);
  msg::WaypointStatus s{};
  s.queue_id = queue_id;
  s.state = queue_state;
  p.onWaypointStatus(s);
}

}  // namespace hakobu::control::testing
