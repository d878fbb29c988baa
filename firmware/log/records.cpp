#include "firmware/log/records.h"

#include <cstring>

namespace hakobu::log {

namespace {

struct Table {
  RecordType types[msg::kNumMessages + 2];
  Table() : types() {
    std::size_t n = 0;
    for (const msg::MessageInfo& m : msg::kMessages) set(types[n++], m.record_id, m.version, m.size, 0, m.name);
    set(types[n++], msg::RecordId<msg::GroundTruth>::kValue, msg::MessageTraits<msg::GroundTruth>::kVersion,
        sizeof(msg::GroundTruth), 0, msg::MessageTraits<msg::GroundTruth>::kName);
    set(types[n++], kTextRecordId, 1, kMaxTextBytes, RecordType::kVariableSize, "Text");
  }
  static void set(RecordType& t, std::uint16_t id, std::uint16_t version, std::uint32_t size, std::uint16_t flags,
                  const char* name) {
    t.id = id;
    t.version = version;
    t.size = size;
    t.flags = flags;
    msg::setText(t.name, name);
  }
};

const Table& table() {
  static const Table t;
  return t;
}

}  // namespace

const RecordType* recordTypes() { return table().types; }
std::size_t numRecordTypes() { return msg::kNumMessages + 2; }

const RecordType* findRecordType(std::uint16_t id) {
  for (std::size_t i = 0; i < numRecordTypes(); ++i)
    if (recordTypes()[i].id == id) return &recordTypes()[i];
  return nullptr;
}

std::uint16_t recordIdOf(const char* name) {
  for (std::size_t i = 0; i < numRecordTypes(); ++i)
    if (std::strcmp(recordTypes()[i].name, name) == 0) return recordTypes()[i].id;
  return 0;
}

}  // namespace hakobu::log
