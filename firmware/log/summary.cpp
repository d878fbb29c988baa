#include "firmware/log/summary.h"

#include "firmware/log/format.h"

namespace hakobu::log {

std::uint64_t LogSummary::countOf(std::uint16_t id) const {
  for (std::size_t i = 0; i < num_types; ++i)
    if (types[i].id == id) return count[i];
  return 0;
}

void summarize(const std::uint8_t* data, std::size_t size, LogSummary* out) {
  LogReader r(data, size);
  *out = LogSummary{};
  out->header_valid = r.headerValid();
  out->format_version = r.formatVersion();
  out->header_bytes = r.headerBytes();
  out->num_types = r.numTypes();
  for (std::size_t i = 0; i < r.numTypes(); ++i) out->types[i] = r.type(i);
  out->tiles = true;
  std::size_t expected = r.headerBytes();   // where the next item must start
  Record rec;
  LogError err;
  bool have_last = false;
  std::uint64_t last = 0;
  for (;;) {
    LogReader::Next n = r.next(&rec, &err);
    if (n == LogReader::Next::kEnd) break;
    if (n == LogReader::Next::kError) {
      ++out->errors;
      out->skipped_bytes += err.skipped;
      if (out->kept_errors < LogSummary::kMaxErrors) out->error_list[out->kept_errors++] = err;
      if (err.problem == Problem::kBadHeader) continue;   // takes no bytes
      if (err.offset != expected || err.skipped == 0) out->tiles = false;
      expected = err.offset + err.skipped;
      continue;
    }
    if (rec.offset != expected) out->tiles = false;
    expected = rec.offset + kRecordHeaderBytes + rec.size;
    ++out->records;
    out->record_bytes += kRecordHeaderBytes + rec.size;
    out->count[static_cast<std::size_t>(rec.info - &r.type(0))]++;
    if (out->records == 1 || rec.timestamp_us < out->first_us) out->first_us = rec.timestamp_us;
    if (out->records == 1 || rec.timestamp_us > out->last_us) out->last_us = rec.timestamp_us;
    if (have_last && rec.timestamp_us < last) ++out->backwards;
    have_last = true;
    last = rec.timestamp_us;
  }
  if (expected != size) out->tiles = false;
}

}  // namespace hakobu::log
