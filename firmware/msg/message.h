// What every inter-object message is: a plain, fixed-size, trivially
// copyable struct with a unit on every field, a type name (the data name used
// in stub.cfg and CONNECT.CFG), a version and a log record id.  Messages are
// copied into shared memory on the robot and into bounded queues on the host,
// so they hold no pointers and no containers.
#pragma once

#include <cstddef>
#include <cstdint>
#include <type_traits>

// Declares the static facts of message TYPE and checks its layout.
// SIZE is the expected sizeof in bytes: a change of layout must be deliberate
// (bump the version and the size together).
#define HAKOBU_MESSAGE_TRAITS(TYPE, VERSION, SIZE) HAKOBU_MESSAGE_TRAITS_NAMED(TYPE, #TYPE, VERSION, SIZE)

// As above, with the data name given: the messages that cross to
// OVirtualRobotComm carry OPEN-R's data names (OFbkImageVectorData,
// OSensorFrameVectorData, OCommandVectorData) so the same CONNECT.CFG
// wires the robot and the host.
#define HAKOBU_MESSAGE_TRAITS_NAMED(TYPE, NAME, VERSION, SIZE)                     \
  static_assert(std::is_trivially_copyable<TYPE>::value, #TYPE " must be plain data"); \
  static_assert(std::is_standard_layout<TYPE>::value, #TYPE " must be standard layout"); \
  static_assert(sizeof(TYPE) == (SIZE), #TYPE " changed size: bump its version");   \
  template <>                                                                       \
  struct MessageTraits<TYPE> {                                                      \
    static constexpr const char* kName = NAME;                                      \
    static constexpr std::uint16_t kVersion = (VERSION);                            \
    static constexpr std::size_t kSize = (SIZE);                                    \
  }

namespace hakobu::msg {

template <class T>
struct MessageTraits;   // specialised by HAKOBU_MESSAGE_TRAITS in each message header

// Copies a fixed char array field from a C string, always terminated.
template <std::size_t N>
inline void setText(char (&dst)[N], const char* src) {
  std::size_t i = 0;
  for (; src && src[i] != '\0' && i + 1 < N; ++i) dst[i] = src[i];
  for (; i < N; ++i) dst[i] = '\0';
}

}  // namespace hakobu::msg
