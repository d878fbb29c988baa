// Reads a whole log and sums it up: records per type, time span, every
// error.  Also the reader's checker: `tiles` says whether the header, the
// records and the skipped bytes cover the buffer exactly once, in order.
// Used by `hakobu log info`, the tests and the fuzzer.
#pragma once

#include <cstddef>
#include <cstdint>

#include "firmware/log/reader.h"

namespace hakobu::log {

struct LogSummary {
  static constexpr std::size_t kMaxErrors = 64;   // errors kept; all are counted

  bool header_valid;
  std::uint16_t format_version;        // 0 when the header is bad
  std::size_t header_bytes;            // bytes of the file header, 0 when bad
  std::size_t num_types;
  RecordType types[LogReader::kMaxTypesInReader];   // as the header lists them
  std::uint64_t count[LogReader::kMaxTypesInReader];   // good records per type
  std::uint64_t records;               // good records
  std::uint64_t record_bytes;          // bytes in good records (headers too)
  std::uint64_t first_us, last_us;     // smallest and largest timestamp (us)
  std::uint64_t backwards;             // records older than the one before (count)
  std::uint64_t errors;                // problems found (count)
  std::uint64_t skipped_bytes;         // bytes in bad records and garbage
  std::size_t kept_errors;
  LogError error_list[kMaxErrors];
  bool tiles;                          // checker: records and errors tile the buffer

  std::uint64_t countOf(std::uint16_t id) const;   // good records of type id
};

void summarize(const std::uint8_t* data, std::size_t size, LogSummary* out);

}  // namespace hakobu::log
