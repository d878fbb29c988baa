#include "hal/config/errors.h"

#include <cstdarg>
#include <cstdio>
#include <cstring>

namespace hakobu::config {

void Errors::add(const char* file, std::uint32_t line, const char* fmt, ...) {
  ++total_;
  if (kept_ >= kMaxErrors) return;
  Error& e = items_[kept_++];
  std::snprintf(e.file, sizeof e.file, "%s", file ? file : "?");
  e.line = line;
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(e.message, sizeof e.message, fmt, args);
  va_end(args);
}

const char* Errors::format(std::size_t i, char* buf, std::size_t capacity) const {
  if (capacity == 0) return buf;
  if (i >= kept_) {
    buf[0] = '\0';
    return buf;
  }
  const Error& e = items_[i];
  std::snprintf(buf, capacity, "%s:%u: %s", e.file, static_cast<unsigned>(e.line), e.message);
  return buf;
}

bool Errors::contains(const char* text) const {
  for (std::size_t i = 0; i < kept_; ++i)
    if (std::strstr(items_[i].message, text)) return true;
  return false;
}

}  // namespace hakobu::config
