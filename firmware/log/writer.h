// Writes hakobu logs: self-describing, append-only, streamable.  Used on the
// robot (to the Memory Stick) and on the host (simulator, replay, tools).
//
// Layout (all integers little-endian):
//
//   File header, once:
//     0   8  magic "HKBLOG\r\n"
//     8   2  format version (1)
//     10  2  N, the number of record types
//     12  4  header size in bytes: 16 + 36 N + 4
//     16  36 N  record types, each:
//             0  2  id          (firmware/log/records.h lists them)
//             2  2  version     (the message's version)
//             4  4  size        payload bytes; the maximum if variable
//             8  2  flags       1 = variable size
//             10 2  reserved    0
//             12 24 name        NUL-padded data name, e.g. "LineSet"
//     ..  4  CRC-32 of every header byte before it
//
//   Records, any number, in the order written:
//     0   4  marker B7 'H' 'K' 'R'
//     4   2  type id (one of the header's types)
//     6   2  flags, 0
//     8   8  timestamp_us (robot or simulation clock, us)
//     16  4  payload size (the type's size, or <= its maximum if variable)
//     20  4  CRC-32 (firmware/log/crc32.h) of bytes 0..19 and the payload
//     24  .. payload: the message struct's bytes (plain data, fixed layout
//            checked by HAKOBU_MESSAGE_TRAITS) or the text of a Text record
//
// A reader finds every record by its marker and CRC alone, so a log cut off
// at any byte or damaged in the middle is still readable (see reader.h).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>

#include "firmware/log/records.h"

namespace hakobu::log {

// Where the bytes go (caller-owned).  write() returns false on failure.
class Sink {
 public:
  virtual ~Sink() = default;
  virtual bool write(const void* data, std::size_t size) = 0;
};

// The sinks are defined in this header so that code built with RTTI (the
// tests under UBSan) can use these robot-side, RTTI-free classes.

// Appends to an open stdio file (not owned, not closed).
class FileSink : public Sink {
 public:
  explicit FileSink(std::FILE* f) : f_(f) {}
  bool write(const void* data, std::size_t size) override {
    return f_ && std::fwrite(data, 1, size, f_) == size;
  }

 private:
  std::FILE* f_;
};

// Fills a caller-owned buffer; refuses (and remembers) what does not fit.
class BufferSink : public Sink {
 public:
  BufferSink(std::uint8_t* buffer, std::size_t capacity) : buf_(buffer), cap_(capacity) {}
  bool write(const void* data, std::size_t size) override {
    if (overflowed_ || size > cap_ - size_) {
      overflowed_ = true;
      return false;
    }
    if (size) std::memcpy(buf_ + size_, data, size);
    size_ += size;
    return true;
  }
  std::size_t size() const { return size_; }
  bool overflowed() const { return overflowed_; }

 private:
  std::uint8_t* buf_;
  std::size_t cap_;
  std::size_t size_ = 0;
  bool overflowed_ = false;
};

class LogWriter {
 public:
  explicit LogWriter(Sink& sink) : sink_(sink) {}

  // Writes the file header (this build's record types). Call once, first.
  bool begin();
  // One record; false if the type is unknown, the size wrong, begin() was
  // not called or the sink failed (then every later write fails too).
  bool writeRecord(std::uint16_t type, std::uint64_t timestamp_us, const void* payload, std::uint32_t size);
  // One message or GroundTruth record.
  template <class T>
  bool write(std::uint64_t timestamp_us, const T& m) {
    return writeRecord(msg::RecordId<T>::kValue, timestamp_us, &m, static_cast<std::uint32_t>(sizeof m));
  }
  // A Text record; text longer than kMaxTextBytes is cut.
  bool writeText(std::uint64_t timestamp_us, const char* text);

  bool ok() const { return ok_; }
  std::uint64_t records() const { return records_; }
  std::uint64_t bytes() const { return bytes_; }

 private:
  bool put(const void* data, std::size_t size);
  Sink& sink_;
  bool begun_ = false;
  bool ok_ = true;
  std::uint64_t records_ = 0;
  std::uint64_t bytes_ = 0;
};

}  // namespace hakobu::log
