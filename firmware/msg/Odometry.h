// Dead-reckoned body pose in the odometry (world) frame.
#pragma once
#include "firmware/msg/message.h"

namespace hakobu::msg {

struct Odometry {
  std::uint64_t timestamp_us;   // (us)
  float x_mm, y_mm;             // egocentric origin in the odometry frame (mm)
  float theta_rad;              // heading (rad, -pi..pi)
  float vx_mm_s, vy_mm_s;       // body velocity, body frame (mm/s)
  float omega_rad_s;            // turn rate (rad/s)
  float sigma_xy_mm;            // 1-sigma position uncertainty (mm)
  float sigma_theta_rad;        // 1-sigma heading uncertainty (rad)
  float distance_mm;            // distance walked since start (mm)
  float body_height_mm;         // body origin above the ground (mm)
  float body_pitch_rad;         // nose up positive (rad)
  float body_roll_rad;          // left side up positive (rad)
};
HAKOBU_MESSAGE_TRAITS(Odometry, 1, 8 + 12 * 4);

}  // namespace hakobu::msg
