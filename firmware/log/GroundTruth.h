// What really happened in a simulated run, logged beside the messages so
// tools can score the robot's estimates.  Log-only: no object sends it.
// World frame: x, y on the floor, z up; headings counter-clockwise from +x.
#pragma once
#include "firmware/msg/message.h"

namespace hakobu::msg {

struct GroundTruth {
  std::uint64_t timestamp_us;     // simulation time (us)
  float robot_x_mm, robot_y_mm;   // egocentric origin of the robot (mm)
  float robot_theta_rad;          // robot heading (rad, -pi..pi)
  float box_x_mm, box_y_mm;       // centre of the box's footprint (mm)
  float box_theta_rad;            // heading of the box's front face normal (rad)
  float box_length_mm;            // box extent along its heading (mm)
  float box_width_mm;             // box extent across its heading (mm)
  float box_height_mm;            // (mm)
  float camera_x_mm, camera_y_mm, camera_z_mm;   // camera centre (mm)
  std::uint32_t flags;            // kBoxVisible | kBoxTouched
  std::uint32_t reserved;         // zero
  static constexpr std::uint32_t kBoxVisible = 1;   // some of the box is in the camera image
  static constexpr std::uint32_t kBoxTouched = 2;   // the robot is in contact with the box
};
HAKOBU_MESSAGE_TRAITS(GroundTruth, 1, 8 + 12 * 4 + 8);

}  // namespace hakobu::msg
