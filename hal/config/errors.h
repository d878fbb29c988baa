// Errors found while reading a configuration file, each with the file name,
// line number and a message, printed as `FILE:LINE: message`.
//
// Parsers go on after a bad line and collect every error into a bounded
// list (caller-owned, no heap): the first kMaxErrors are kept, the total is
// counted so a report can say how many were left out.
#pragma once

#include <cstddef>
#include <cstdint>

namespace hakobu::config {

constexpr std::size_t kMaxFileName = 96;   // bytes, a longer file name is cut
constexpr std::size_t kMaxMessage = 160;   // bytes, a longer message is cut

struct Error {
  char file[kMaxFileName];
  std::uint32_t line;          // 1-based; 0 for the file as a whole
  char message[kMaxMessage];
};

class Errors {
 public:
  static constexpr std::size_t kMaxErrors = 32;

  // Records an error (printf-style message). Past kMaxErrors only counts it.
  void add(const char* file, std::uint32_t line, const char* fmt, ...)
      __attribute__((format(printf, 4, 5)));
  void clear() { kept_ = 0; total_ = 0; }

  std::size_t count() const { return kept_; }    // errors kept (<= kMaxErrors)
  std::size_t total() const { return total_; }   // errors found, kept or not
  bool empty() const { return total_ == 0; }
  const Error& operator[](std::size_t i) const { return items_[i]; }

  // Writes error i as "FILE:LINE: message" into buf (always terminated);
  // returns buf.
  const char* format(std::size_t i, char* buf, std::size_t capacity) const;
  // True when some kept error's message contains `text` (tests, checkers).
  bool contains(const char* text) const;

 private:
  Error items_[kMaxErrors];
  std::size_t kept_ = 0;
  std::size_t total_ = 0;
};

}  // namespace hakobu::config
