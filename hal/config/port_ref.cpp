#include "hal/config/port_ref.h"

#include <cstdio>
#include <cstring>

namespace hakobu::config {

using text::Quoted;
using text::Span;

bool parsePortRef(Span token, const char* what, const char* file, std::uint32_t line,
                  PortRef* out, Errors* errors) {
  Span parts[4];
  std::size_t n = 0;
  const char* start = token.begin;
  for (const char* p = token.begin; p <= token.end; ++p) {
    if (p == token.end || *p == '.') {
      if (n == 4) {
        n = 5;
        break;
      }
      parts[n++] = Span{start, p};
      start = p + 1;
    }
  }
  if (n != 4) {
    errors->add(file, line, "%s '%s' must be Object.Port.Data.S|O (4 dot-separated parts)", what,
                Quoted(token).text);
    return false;
  }
  static const char* const kPart[3] = {"object", "port", "data"};
  char* dst[3] = {out->object, out->port, out->data};
  for (int i = 0; i < 3; ++i) {
    if (!text::isIdentifier(parts[i])) {
      errors->add(file, line, "%s '%s': %s name '%s' is not an identifier", what,
                  Quoted(token).text, kPart[i], Quoted(parts[i]).text);
      return false;
    }
    if (!text::copy(parts[i], dst[i], kMaxName)) {
      errors->add(file, line, "%s '%s': %s name longer than %u characters", what,
                  Quoted(token).text, kPart[i], static_cast<unsigned>(kMaxName - 1));
      return false;
    }
  }
  if (parts[3].equals("S")) {
    out->direction = PortRef::kSubject;
  } else if (parts[3].equals("O")) {
    out->direction = PortRef::kObserver;
  } else {
    errors->add(file, line, "%s '%s' must end in .S (subject) or .O (observer), not '.%s'", what,
                Quoted(token).text, Quoted(parts[3]).text);
    return false;
  }
  return true;
}

const char* formatPortRef(const PortRef& p, char* buf, std::size_t capacity) {
  if (capacity) std::snprintf(buf, capacity, "%s.%s.%s.%c", p.object, p.port, p.data, p.direction);
  return buf;
}

bool samePort(const PortRef& a, const PortRef& b) {
  return a.direction == b.direction && std::strcmp(a.object, b.object) == 0 &&
         std::strcmp(a.port, b.port) == 0 && std::strcmp(a.data, b.data) == 0;
}

}  // namespace hakobu::config
