// Reads hakobu logs (layout in writer.h) from a byte buffer, robustly: a
// corrupt or truncated record is reported (offset, reason, bytes skipped),
// skipped, and reading resynchronises on the next record whose marker,
// header and CRC check.  Never reads outside the buffer, whatever it holds.
//
//   log::LogReader r(bytes, size);
//   log::Record rec;  log::LogError err;
//   for (;;) {
//     auto n = r.next(&rec, &err);
//     if (n == log::LogReader::Next::kEnd) break;
//     if (n == log::LogReader::Next::kError) { report(err); continue; }
//     msg::LineSet ls;
//     if (log::decode(rec, &ls)) use(ls);
//   }
//
// A damaged file header is reported as an error at offset 0; the reader
// then uses this build's record types and scans the whole buffer.
//
// Delicate: every length read from the input is checked against the bytes
// left before it is used; host-tests/log checks, on a regression corpus and
// under the fuzzer, that records and errors tile the buffer exactly.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>

#include "firmware/log/records.h"

namespace hakobu::log {

enum class Problem : std::uint8_t {
  kBadHeader,     // the file header is missing or damaged
  kGarbage,       // bytes that are no record (no marker where one should be)
  kUnknownType,   // a record type the header does not list
  kBadSize,       // a size that does not fit the record's type
  kBadFlags,      // reserved record flags not zero
  kTruncated,     // the buffer ends inside the record
  kBadCrc,        // the CRC does not match: flipped bits
};
const char* describe(Problem p);   // "bad CRC", ...

struct LogError {
  std::size_t offset;    // where the bad bytes start
  std::size_t skipped;   // how many bytes were skipped from there
  Problem problem;
};

struct Record {
  std::uint16_t type;
  std::uint64_t timestamp_us;
  std::uint32_t size;           // payload bytes
  const std::uint8_t* payload;  // inside the reader's buffer
  std::size_t offset;           // of the record's marker
  const RecordType* info;       // the type as the file's header describes it
};

class LogReader {
 public:
  enum class Next { kRecord, kError, kEnd };
  static constexpr std::size_t kMaxTypesInReader = 64;   // types a header may list

  // The buffer is not copied and must outlive the reader.
  LogReader(const std::uint8_t* data, std::size_t size);

  bool headerValid() const { return header_valid_; }
  std::uint16_t formatVersion() const { return version_; }
  std::size_t numTypes() const { return num_types_; }
  const RecordType& type(std::size_t i) const { return types_[i]; }
  const RecordType* findType(std::uint16_t id) const;
  std::size_t headerBytes() const { return header_bytes_; }   // 0 when the header is bad

  // The next record or error; kEnd once the buffer is used up.
  Next next(Record* record, LogError* error);

 private:
  bool parseHeader();
  // Checks for a whole, good record at `at`; fills *r or says why not.
  bool recordAt(std::size_t at, Record* r, Problem* why) const;

  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
  bool header_valid_ = false;
  bool header_reported_ = false;
  std::uint16_t version_ = 0;
  std::size_t header_bytes_ = 0;
  RecordType types_[kMaxTypesInReader];
  std::size_t num_types_ = 0;
};

// Copies the payload into *out when the record is a T of this build's
// version and size; false otherwise (other type, older layout).
template <class T>
bool decode(const Record& r, T* out) {
  if (r.type != msg::RecordId<T>::kValue || r.size != sizeof(T) || !r.info ||
      r.info->version != msg::MessageTraits<T>::kVersion)
    return false;
  std::memcpy(out, r.payload, sizeof(T));
  return true;
}

}  // namespace hakobu::log
