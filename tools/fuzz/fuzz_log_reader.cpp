// Fuzzes the log reader: on any bytes it must not read outside the buffer
// (ASan), must make progress, and its records and errors must tile the input
// exactly (the summary's checker).
// fuzz-deps: hakobu_log
// fuzz-seeds: host-tests/data/log-corpus
#include <cstddef>
#include <cstdint>

#include "firmware/log/reader.h"
#include "firmware/log/summary.h"

static hakobu::log::LogSummary g_summary;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hakobu::log;
  summarize(data, size, &g_summary);
  if (!g_summary.tiles) __builtin_trap();
  if (g_summary.header_bytes + g_summary.record_bytes + g_summary.skipped_bytes != size) __builtin_trap();
  LogReader r(data, size);
  Record rec;
  LogError err;
  std::size_t steps = 0;
  for (;;) {
    LogReader::Next n = r.next(&rec, &err);
    if (n == LogReader::Next::kEnd) break;
    if (++steps > size + 2) __builtin_trap();   // no progress
    if (n == LogReader::Next::kRecord) {
      if (rec.payload < data || rec.payload + rec.size > data + size) __builtin_trap();
      volatile std::uint8_t sink = 0;
      for (std::uint32_t i = 0; i < rec.size; ++i) sink = sink ^ rec.payload[i];   // touch every byte
    }
  }
  return 0;
}
