// Every message header, and a compile-time table generated from messages.def.
#pragma once
#include "firmware/msg/CameraFrame.h"
#include "firmware/msg/EffectorCommand.h"
#include "firmware/msg/HeadCommand.h"
#include "firmware/msg/LineSet.h"
#include "firmware/msg/Odometry.h"
#include "firmware/msg/PilotEvent.h"
#include "firmware/msg/PilotRequest.h"
#include "firmware/msg/SensorFrame.h"
#include "firmware/msg/TargetModel.h"
#include "firmware/msg/WaypointQueue.h"
#include "firmware/msg/WaypointStatus.h"

namespace hakobu::msg {

struct MessageInfo {
  const char* name;        // data name in stub.cfg / CONNECT.CFG
  std::uint16_t record_id; // log record type
  std::uint16_t version;
  std::uint32_t size;      // bytes
};

#define HAKOBU_MSG(T, ID) {MessageTraits<T>::kName, ID, MessageTraits<T>::kVersion, static_cast<std::uint32_t>(sizeof(T))},
inline constexpr MessageInfo kMessages[] = {
#include "firmware/msg/messages.def"
};
#undef HAKOBU_MSG
inline constexpr std::size_t kNumMessages = sizeof(kMessages) / sizeof(kMessages[0]);

// Record id of message type T (generated from messages.def).
template <class T> struct RecordId;
#define HAKOBU_MSG(T, ID) template <> struct RecordId<T> { static constexpr std::uint16_t kValue = ID; };
#include "firmware/msg/messages.def"
#undef HAKOBU_MSG

// The message called `name`, or nullptr.
inline const MessageInfo* findMessage(const char* name) {
  for (const MessageInfo& m : kMessages) {
    const char* a = m.name;
    const char* b = name;
    while (*a && *a == *b) { ++a; ++b; }
    if (*a == '\0' && *b == '\0') return &m;
  }
  return nullptr;
}

}  // namespace hakobu::msg
