// Progress of the locomotion object through its waypoint queue.
#pragma once
#include "firmware/msg/message.h"

namespace hakobu::msg {

struct WaypointStatus {
  enum State : std::uint8_t { kIdle = 0, kRunning = 1, kDone = 2, kAborted = 3, kStopped = 4 };
  std::uint64_t timestamp_us;   // (us)
  std::uint32_t queue_id;       // queue being executed (count)
  std::uint8_t state;           // State
  std::uint8_t current;         // index of the waypoint being walked (count)
  std::uint8_t remaining;       // waypoints left including the current one (count)
  std::uint8_t reserved;
  float progress;               // of the current waypoint, 0..1
  std::uint32_t completed;      // waypoints completed since start (count)
  std::uint32_t clipped;        // commands clipped to limits since start (count)
  std::uint32_t reserved2;
};
HAKOBU_MESSAGE_TRAITS(WaypointStatus, 1, 32);

}  // namespace hakobu::msg
