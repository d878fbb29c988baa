// Byte layout constants of the hakobu log (described in writer.h) and the
// little-endian field helpers shared by the writer and the reader.
#pragma once

#include <cstddef>
#include <cstdint>

namespace hakobu::log {

constexpr std::uint8_t kFileMagic[8] = {'H', 'K', 'B', 'L', 'O', 'G', '\r', '\n'};
constexpr std::uint16_t kFormatVersion = 1;
constexpr std::size_t kFileHeaderFixed = 16;     // magic, version, type count, header size
constexpr std::size_t kTypeEntryBytes = 36;      // id, version, size, flags, reserved, name[24]
constexpr std::size_t kMaxTypes = 64;            // a header with more is refused
constexpr std::uint8_t kRecordMarker[4] = {0xB7, 'H', 'K', 'R'};
constexpr std::size_t kRecordHeaderBytes = 24;   // marker, type, flags, time, size, CRC
constexpr std::uint32_t kMaxRecordBytes = 16u << 20;   // a type declaring more is refused

inline std::size_t fileHeaderBytes(std::size_t num_types) {
  return kFileHeaderFixed + num_types * kTypeEntryBytes + 4;
}

inline void put16(std::uint8_t* p, std::uint16_t v) {
  p[0] = static_cast<std::uint8_t>(v);
  p[1] = static_cast<std::uint8_t>(v >> 8);
}
inline void put32(std::uint8_t* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
inline void put64(std::uint8_t* p, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
inline std::uint16_t get16(const std::uint8_t* p) {
  return static_cast<std::uint16_t>(p[0] | (p[1] << 8));
}
inline std::uint32_t get32(const std::uint8_t* p) {
  std::uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}
inline std::uint64_t get64(const std::uint8_t* p) {
  std::uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

}  // namespace hakobu::log
