// Turns the bytes of a telnet (or raw TCP) connection into command lines.
//
// Delicate because it faces whatever a network peer sends: every byte must
// leave the editor in a defined state, and no input may grow it past its
// fixed buffer.  Rules:
//   - CR, LF, CR LF and CR NUL each end a line; an empty line is reported too.
//   - Backspace (0x08) and DEL (0x7f) erase the last byte of the line.
//   - Telnet commands are consumed and ignored: IAC x, IAC WILL|WONT|DO|DONT
//     opt, IAC SB ... IAC SE.  Other control bytes are dropped; TAB is a space.
//   - A line longer than kMaxLine bytes is refused as a whole: its end is
//     reported as kTooLong and nothing of it is kept.
#pragma once

#include <cstddef>
#include <cstdint>

namespace hakobu::console {

constexpr std::size_t kMaxLine = 256;   // bytes of one command line, without its end

class LineEditor {
 public:
  enum Result : std::uint8_t {
    kNone,      // byte consumed, no line yet
    kLine,      // a line ended: line() holds it, NUL-terminated
    kTooLong,   // a line longer than kMaxLine ended; it is discarded
  };

  Result feed(std::uint8_t byte);
  const char* line() const { return buf_; }   // valid after kLine until the next feed
  std::size_t length() const { return line_len_; }   // of line()
  void reset();

 private:
  enum State : std::uint8_t { kData, kIac, kIacOption, kSub, kSubIac };
  Result endLine();
  char buf_[kMaxLine + 1] = {};
  std::size_t len_ = 0;
  std::size_t line_len_ = 0;
  State state_ = kData;
  bool overflow_ = false;
  bool after_cr_ = false;
};

}  // namespace hakobu::console
