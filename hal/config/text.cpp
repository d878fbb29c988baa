#include "hal/config/text.h"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace hakobu::config::text {

bool Span::equals(const char* s) const {
  std::size_t n = std::strlen(s);
  return n == size() && std::memcmp(begin, s, n) == 0;
}

bool Lines::next(Span* line, std::uint32_t* number) {
  if (p_ >= end_) return false;
  const char* start = p_;
  while (p_ < end_ && *p_ != '\n') ++p_;
  const char* stop = p_;
  if (p_ < end_) ++p_;   // the '\n'
  if (stop > start && stop[-1] == '\r') --stop;
  line->begin = start;
  line->end = stop;
  *number = ++number_;
  return true;
}

Span stripComment(Span line, const char* marker) {
  std::size_t n = std::strlen(marker);
  for (const char* p = line.begin; p + n <= line.end; ++p)
    if (std::memcmp(p, marker, n) == 0) return Span{line.begin, p};
  return line;
}

static bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

Span trim(Span s) {
  while (s.begin < s.end && isSpace(*s.begin)) ++s.begin;
  while (s.end > s.begin && isSpace(s.end[-1])) --s.end;
  return s;
}

bool nextToken(Span* rest, Span* token) {
  const char* p = rest->begin;
  while (p < rest->end && isSpace(*p)) ++p;
  if (p == rest->end) {
    rest->begin = p;
    return false;
  }
  const char* q = p;
  while (q < rest->end && !isSpace(*q)) ++q;
  *token = Span{p, q};
  rest->begin = q;
  return true;
}

const char* findBadByte(Span s) {
  for (const char* p = s.begin; p < s.end; ++p) {
    unsigned char c = static_cast<unsigned char>(*p);
    if ((c < 0x20 && c != '\t' && c != '\r' && c != '\v' && c != '\f') || c >= 0x7f) return p;
  }
  return nullptr;
}

bool isIdentifier(Span s) {
  if (s.empty()) return false;
  for (const char* p = s.begin; p < s.end; ++p) {
    char c = *p;
    bool alpha = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_';
    bool digit = c >= '0' && c <= '9';
    if (!alpha && !(digit && p != s.begin)) return false;
  }
  return true;
}

bool copy(Span s, char* dst, std::size_t capacity) {
  if (capacity == 0) return false;
  std::size_t n = s.size() < capacity ? s.size() : capacity - 1;
  std::memcpy(dst, s.begin, n);
  dst[n] = '\0';
  return n == s.size();
}

Quoted::Quoted(Span s) {
  std::size_t out = 0;
  const std::size_t room = sizeof text - 4;
  for (const char* p = s.begin; p < s.end && out < room; ++p) {
    unsigned char c = static_cast<unsigned char>(*p);
    text[out++] = (c < 0x20 || c >= 0x7f) ? '?' : static_cast<char>(c);
  }
  if (s.size() > room) {
    text[out++] = '.';
    text[out++] = '.';
    text[out++] = '.';
  }
  text[out] = '\0';
}

FileText::FileText(const char* path, Errors* errors) {
  std::FILE* f = std::fopen(path, "rb");
  if (!f) {
    errors->add(path, 0, "cannot open: %s", std::strerror(errno));
    return;
  }
  long length = -1;
  if (std::fseek(f, 0, SEEK_END) == 0) length = std::ftell(f);
  if (length < 0 || std::fseek(f, 0, SEEK_SET) != 0) {
    errors->add(path, 0, "cannot read: not a regular file");
  } else if (static_cast<unsigned long>(length) > kMaxBytes) {
    errors->add(path, 0, "file larger than %u bytes", static_cast<unsigned>(kMaxBytes));
  } else if (!(data_ = static_cast<char*>(std::malloc(static_cast<std::size_t>(length) + 1)))) {
    errors->add(path, 0, "out of memory");
  } else {
    size_ = std::fread(data_, 1, static_cast<std::size_t>(length), f);
    if (std::ferror(f) || size_ != static_cast<std::size_t>(length))
      errors->add(path, 0, "read error");
    else
      ok_ = true;
  }
  std::fclose(f);
}

FileText::~FileText() { std::free(data_); }

}  // namespace hakobu::config::text
