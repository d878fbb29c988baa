// A plan for the locomotion object: waypoints to walk in order.
#pragma once
#include "firmware/msg/message.h"

namespace hakobu::msg {

struct Waypoint {
  enum Kind : std::uint8_t {
    kEgocentric = 0,  // move by (x, y, theta) relative to the pose at its start
    kAbsolute = 1,    // go to pose (x, y, theta) in the odometry frame
    kTurn = 2,        // turn in place by theta
    kSidestep = 3,    // step sideways by y
    kArc = 4,         // arc of radius arc_radius_mm through angle theta
  };
  std::uint8_t kind;           // Kind
  std::uint8_t hold_heading;   // 1: keep theta fixed while translating (kAbsolute)
  std::uint8_t reserved[2];
  float x_mm, y_mm;            // (mm)
  float theta_rad;             // (rad)
  float arc_radius_mm;         // kArc: radius, positive turns left (mm)
  float speed_mm_s;            // translation speed, 0 for the default (mm/s)
  float turn_speed_rad_s;      // turn speed, 0 for the default (rad/s)
};

struct WaypointQueue {
  static constexpr std::size_t kMaxWaypoints = 16;
  enum Mode : std::uint8_t { kAppend = 0, kReplace = 1, kAbort = 2, kEmergencyStop = 3 };
  std::uint32_t queue_id;      // chosen by the sender, echoed in WaypointStatus (count)
  std::uint8_t mode;           // Mode
  std::uint8_t reserved[3];
  std::uint32_t num_waypoints; // valid entries (count)
  Waypoint waypoints[kMaxWaypoints];
};
HAKOBU_MESSAGE_TRAITS(WaypointQueue, 1, 12 + 16 * 28);

}  // namespace hakobu::msg
