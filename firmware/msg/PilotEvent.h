// How a Pilot request ended: exactly one per request.
#pragma once
#include "firmware/msg/message.h"

namespace hakobu::msg {

struct PilotEvent {
  enum Result : std::uint8_t { kSuccess = 0, kFailure = 1, kAborted = 2 };
  enum Reason : std::uint8_t {
    kNone = 0, kTargetLost, kRetriesExhausted, kTimeout, kBoxStuck, kUnreachable,
    kStopped, kBadRequest, kModelIncomplete,
  };
  std::uint64_t timestamp_us;   // (us)
  std::uint32_t request_id;     // (count)
  std::uint8_t result;          // Result
  std::uint8_t reason;          // Reason
  std::uint16_t cycles;         // re-model/re-plan cycles used (count)
  float error_mm;               // final position error against the goal (mm)
  float error_rad;              // final heading error against the goal (rad)
  char text[48];                // one line for a person
};
HAKOBU_MESSAGE_TRAITS(PilotEvent, 1, 8 + 4 + 4 + 8 + 48);

}  // namespace hakobu::msg
