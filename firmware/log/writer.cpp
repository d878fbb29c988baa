#include "firmware/log/writer.h"

#include <cstring>

#include "firmware/log/crc32.h"
#include "firmware/log/format.h"

namespace hakobu::log {

bool LogWriter::put(const void* data, std::size_t size) {
  if (!ok_) return false;
  ok_ = sink_.write(data, size);
  if (ok_) bytes_ += size;
  return ok_;
}

bool LogWriter::begin() {
  if (begun_ || !ok_) return false;
  begun_ = true;
  const std::size_t n = numRecordTypes();
  std::uint8_t fixed[kFileHeaderFixed];
  std::memcpy(fixed, kFileMagic, sizeof kFileMagic);
  put16(fixed + 8, kFormatVersion);
  put16(fixed + 10, static_cast<std::uint16_t>(n));
  put32(fixed + 12, static_cast<std::uint32_t>(fileHeaderBytes(n)));
  Crc32 crc;
  crc.update(fixed, sizeof fixed);
  if (!put(fixed, sizeof fixed)) return false;
  for (std::size_t i = 0; i < n; ++i) {
    const RecordType& t = recordTypes()[i];
    std::uint8_t e[kTypeEntryBytes] = {};
    put16(e + 0, t.id);
    put16(e + 2, t.version);
    put32(e + 4, t.size);
    put16(e + 8, t.flags);
    std::memcpy(e + 12, t.name, kMaxTypeName);
    crc.update(e, sizeof e);
    if (!put(e, sizeof e)) return false;
  }
  std::uint8_t tail[4];
  put32(tail, crc.value());
  return put(tail, sizeof tail);
}

bool LogWriter::writeRecord(std::uint16_t type, std::uint64_t timestamp_us, const void* payload,
                            std::uint32_t size) {
  const RecordType* t = findRecordType(type);
  if (!begun_ || !ok_ || !t) return false;
  const bool variable = (t->flags & RecordType::kVariableSize) != 0;
  if (variable ? size > t->size : size != t->size) return false;
  std::uint8_t h[kRecordHeaderBytes];
  std::memcpy(h, kRecordMarker, sizeof kRecordMarker);
  put16(h + 4, type);
  put16(h + 6, 0);
  put64(h + 8, timestamp_us);
  put32(h + 16, size);
  Crc32 crc;
  crc.update(h, 20);
  crc.update(payload, size);
  put32(h + 20, crc.value());
  if (!put(h, sizeof h) || (size > 0 && !put(payload, size))) return false;
  ++records_;
  return true;
}

bool LogWriter::writeText(std::uint64_t timestamp_us, const char* text) {
  std::size_t n = 0;
  while (text[n] != '\0' && n < kMaxTextBytes) ++n;
  return writeRecord(kTextRecordId, timestamp_us, text, static_cast<std::uint32_t>(n));
}

}  // namespace hakobu::log
