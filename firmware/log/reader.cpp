#include "firmware/log/reader.h"

#include "firmware/log/crc32.h"
#include "firmware/log/format.h"

namespace hakobu::log {

static_assert(LogReader::kMaxTypesInReader == kMaxTypes, "reader holds every type a header may list");

const char* describe(Problem p) {
  switch (p) {
    case Problem::kBadHeader: return "bad file header";
    case Problem::kGarbage: return "garbage (no record marker)";
    case Problem::kUnknownType: return "unknown record type";
    case Problem::kBadSize: return "record size does not fit its type";
    case Problem::kBadFlags: return "reserved record flags set";
    case Problem::kTruncated: return "truncated record";
    case Problem::kBadCrc: return "bad CRC";
  }
  return "?";
}

LogReader::LogReader(const std::uint8_t* data, std::size_t size) : data_(data), size_(data ? size : 0) {
  header_valid_ = parseHeader();
  if (header_valid_) {
    pos_ = header_bytes_;
    header_reported_ = true;
  } else {
    header_bytes_ = 0;
    version_ = 0;
    num_types_ = numRecordTypes();
    for (std::size_t i = 0; i < num_types_; ++i) types_[i] = recordTypes()[i];
  }
}

bool LogReader::parseHeader() {
  if (size_ < kFileHeaderFixed || std::memcmp(data_, kFileMagic, sizeof kFileMagic) != 0) return false;
  version_ = get16(data_ + 8);
  const std::size_t n = get16(data_ + 10);
  const std::size_t bytes = get32(data_ + 12);
  if (version_ != kFormatVersion || n > kMaxTypes || bytes != fileHeaderBytes(n) || bytes > size_) return false;
  if (crc32(data_, bytes - 4) != get32(data_ + bytes - 4)) return false;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t* e = data_ + kFileHeaderFixed + i * kTypeEntryBytes;
    RecordType& t = types_[i];
    t.id = get16(e + 0);
    t.version = get16(e + 2);
    t.size = get32(e + 4);
    t.flags = get16(e + 8);
    std::memcpy(t.name, e + 12, kMaxTypeName);
    if (t.name[kMaxTypeName - 1] != '\0' || t.size > kMaxRecordBytes || get16(e + 10) != 0) return false;
    for (std::size_t j = 0; j < i; ++j)
      if (types_[j].id == t.id) return false;
  }
  num_types_ = n;
  header_bytes_ = bytes;
  return true;
}

const RecordType* LogReader::findType(std::uint16_t id) const {
  for (std::size_t i = 0; i < num_types_; ++i)
    if (types_[i].id == id) return &types_[i];
  return nullptr;
}

bool LogReader::recordAt(std::size_t at, Record* r, Problem* why) const {
  const std::size_t left = size_ - at;
  const std::uint8_t* h = data_ + at;
  // The marker first, so a short tail of garbage is not called truncated.
  std::size_t marker = left < sizeof kRecordMarker ? left : sizeof kRecordMarker;
  if (std::memcmp(h, kRecordMarker, marker) != 0) {
    *why = Problem::kGarbage;
    return false;
  }
  if (left < kRecordHeaderBytes) {
    *why = Problem::kTruncated;
    return false;
  }
  const RecordType* t = findType(get16(h + 4));
  if (!t) {
    *why = Problem::kUnknownType;
    return false;
  }
  if (get16(h + 6) != 0) {
    *why = Problem::kBadFlags;
    return false;
  }
  const std::uint32_t size = get32(h + 16);
  const bool variable = (t->flags & RecordType::kVariableSize) != 0;
  if (variable ? size > t->size : size != t->size) {
    *why = Problem::kBadSize;
    return false;
  }
  if (size > left - kRecordHeaderBytes) {
    *why = Problem::kTruncated;
    return false;
  }
  Crc32 crc;
  crc.update(h, 20);
  crc.update(h + kRecordHeaderBytes, size);
  if (crc.value() != get32(h + 20)) {
    *why = Problem::kBadCrc;
    return false;
  }
  r->type = t->id;
  r->timestamp_us = get64(h + 8);
  r->size = size;
  r->payload = h + kRecordHeaderBytes;
  r->offset = at;
  r->info = t;
  return true;
}

LogReader::Next LogReader::next(Record* record, LogError* error) {
  if (!header_reported_) {
    header_reported_ = true;
    error->offset = 0;
    error->skipped = 0;
    error->problem = Problem::kBadHeader;
    return Next::kError;
  }
  if (pos_ >= size_) return Next::kEnd;
  Problem why = Problem::kGarbage;
  if (recordAt(pos_, record, &why)) {
    pos_ += kRecordHeaderBytes + record->size;
    return Next::kRecord;
  }
  // Resynchronise: the next offset holding a whole, good record.
  std::size_t at = pos_ + 1;
  Record ignored;
  Problem ignored_why;
  while (at < size_) {
    if (data_[at] == kRecordMarker[0] && recordAt(at, &ignored, &ignored_why)) break;
    ++at;
  }
  error->offset = pos_;
  error->skipped = at - pos_;
  error->problem = why;
  pos_ = at;
  return Next::kError;
}

}  // namespace hakobu::log
