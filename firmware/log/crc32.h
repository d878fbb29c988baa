// CRC-32 as in IEEE 802.3, zlib and PNG (reflected polynomial 0xEDB88320,
// initial value and final xor 0xFFFFFFFF); table-driven, one byte per step.
// crc32("123456789") == 0xCBF43926.
#pragma once

#include <cstddef>
#include <cstdint>

namespace hakobu::log {

class Crc32 {
 public:
  void update(const void* data, std::size_t size);
  std::uint32_t value() const { return state_ ^ 0xFFFFFFFFu; }

 private:
  std::uint32_t state_ = 0xFFFFFFFFu;
};

std::uint32_t crc32(const void* data, std::size_t size);

}  // namespace hakobu::log
