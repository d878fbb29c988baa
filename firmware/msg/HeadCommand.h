// Where the head should look: joint angles, or a point in the body frame.
#pragma once
#include "firmware/msg/message.h"

namespace hakobu::msg {

struct HeadCommand {
  enum Mode : std::uint8_t { kAngles = 0, kLookAtPoint = 1, kScan = 2 };
  std::uint8_t mode;            // Mode
  std::uint8_t reserved[3];
  std::uint32_t sequence;       // increases with every new command (count)
  float tilt_rad, pan_rad, nod_rad;  // kAngles: targets (rad)
  float point_mm[3];            // kLookAtPoint: body-frame point x y z (mm)
  float speed_rad_s;            // joint speed limit, 0 for the robot's maximum (rad/s)
};
HAKOBU_MESSAGE_TRAITS(HeadCommand, 1, 8 + 7 * 4);

}  // namespace hakobu::msg
