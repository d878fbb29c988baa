// Line and token scanning shared by the configuration parsers (internal).
// Works on a memory buffer that need not be terminated and may hold any
// bytes, including NUL: nothing here reads outside [begin, end).
#pragma once

#include <cstddef>
#include <cstdint>

#include "hal/config/errors.h"

namespace hakobu::config::text {

struct Span {
  const char* begin = nullptr;
  const char* end = nullptr;
  std::size_t size() const { return static_cast<std::size_t>(end - begin); }
  bool empty() const { return begin == end; }
  bool equals(const char* s) const;
};

// Splits a buffer into lines (LF or CRLF), numbered from 1.
class Lines {
 public:
  Lines(const char* text, std::size_t size) : p_(text), end_(text + size) {}
  bool next(Span* line, std::uint32_t* number);

 private:
  const char* p_;
  const char* end_;
  std::uint32_t number_ = 0;
};

// Cuts the line at the first occurrence of `marker` ("#", "//").
Span stripComment(Span line, const char* marker);
Span trim(Span s);
// Next whitespace-separated token from *rest; false when none is left.
bool nextToken(Span* rest, Span* token);
// The first byte that is a control character (other than tab) or not ASCII,
// or nullptr.
const char* findBadByte(Span s);
// [A-Za-z_][A-Za-z0-9_]*
bool isIdentifier(Span s);
// Copies s into dst (terminated); false (dst holds the cut copy) when it
// does not fit.
bool copy(Span s, char* dst, std::size_t capacity);

// A printable, bounded copy of s for error messages ("..." when cut).
struct Quoted {
  char text[48];
  explicit Quoted(Span s);
};

// Reads a whole file into memory for parsing; reports a missing, unreadable
// or over-large file into errors (line 0).  Owns the bytes.
class FileText {
 public:
  static constexpr std::size_t kMaxBytes = 1u << 20;
  FileText(const char* path, Errors* errors);
  ~FileText();
  FileText(const FileText&) = delete;
  FileText& operator=(const FileText&) = delete;
  bool ok() const { return ok_; }
  const char* data() const { return data_; }
  std::size_t size() const { return size_; }

 private:
  char* data_ = nullptr;
  std::size_t size_ = 0;
  bool ok_ = false;
};

}  // namespace hakobu::config::text
