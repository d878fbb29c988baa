// Builds small logs in memory for the tests.
#pragma once

#include <cstdint>
#include <vector>

#include "firmware/log/writer.h"

namespace hakobu::test {

class VectorSink : public log::Sink {
 public:
  std::vector<std::uint8_t> bytes;
  bool write(const void* data, std::size_t size) override {
    const auto* p = static_cast<const std::uint8_t*>(data);
    bytes.insert(bytes.end(), p, p + size);
    return true;
  }
};

// A log of n records alternating Odometry, HeadCommand and Text; record i
// has timestamp 1000 * (i + 1).  offsets receives where each record starts.
inline std::vector<std::uint8_t> smallLog(int n, std::vector<std::size_t>* offsets = nullptr) {
  VectorSink sink;
  log::LogWriter w(sink);
  w.begin();
  for (int i = 0; i < n; ++i) {
    if (offsets) offsets->push_back(sink.bytes.size());
    std::uint64_t t = 1000u * static_cast<std::uint64_t>(i + 1);
    switch (i % 3) {
      case 0: {
        msg::Odometry o{};
        o.timestamp_us = t;
        o.x_mm = static_cast<float>(i);
        w.write(t, o);
        break;
      }
      case 1: {
        msg::HeadCommand h{};
        h.sequence = static_cast<std::uint32_t>(i);
        w.write(t, h);
        break;
      }
      default:
        w.writeText(t, i % 2 ? "odd annotation" : "an even one");
    }
  }
  return sink.bytes;
}

}  // namespace hakobu::test
