// The kinds of record a hakobu log holds, generated from the message list
// (firmware/msg/messages.def) plus the log-only kinds below.
//
// Record ids:  1..99  the messages, ids as in messages.def
//              100    GroundTruth (firmware/log/GroundTruth.h), simulator truth
//              101    Text: a free-form annotation, UTF-8 without a NUL,
//                     at most kMaxTextBytes (variable size)
// Ids are stable: a retired id is never reused.
#pragma once

#include <cstddef>
#include <cstdint>

#include "firmware/log/GroundTruth.h"
#include "firmware/msg/all.h"

namespace hakobu::msg {
template <> struct RecordId<GroundTruth> { static constexpr std::uint16_t kValue = 100; };
}  // namespace hakobu::msg

namespace hakobu::log {

constexpr std::uint16_t kTextRecordId = 101;
constexpr std::uint32_t kMaxTextBytes = 1024;
constexpr std::size_t kMaxTypeName = 24;   // bytes of a record type name, with the NUL

struct RecordType {
  std::uint16_t id;
  std::uint16_t version;
  std::uint32_t size;       // payload bytes; the maximum when kVariableSize
  std::uint16_t flags;      // kVariableSize
  char name[kMaxTypeName];  // NUL-terminated
  static constexpr std::uint16_t kVariableSize = 1;
};

// Every record type this build writes, messages first.
const RecordType* recordTypes();
std::size_t numRecordTypes();
// The compiled type with this id, or nullptr.
const RecordType* findRecordType(std::uint16_t id);
// The compiled id of the message named `name` (data name) or 0.
std::uint16_t recordIdOf(const char* name);

}  // namespace hakobu::log
