#include "hal/config/stub_cfg.h"

#include <cstdio>
#include <cstring>

#include "hal/config/text.h"

namespace hakobu::config {

using text::Quoted;
using text::Span;

namespace {

struct Seen {
  std::uint32_t object_name = 0, num_subjects = 0, num_observers = 0;   // line, 0 = absent
};

bool parseCount(Span v, const char* file, std::uint32_t line, const char* key,
                std::uint32_t* out, Errors* errors) {
  std::uint32_t n = 0;
  bool ok = !v.empty() && v.size() <= 4;
  for (const char* p = v.begin; ok && p < v.end; ++p) {
    ok = *p >= '0' && *p <= '9';
    n = n * 10 + static_cast<std::uint32_t>(*p - '0');
  }
  if (!ok) {
    errors->add(file, line, "%s must be a count (0-9999), not '%s'", key, Quoted(v).text);
    return false;
  }
  *out = n;
  return true;
}

// "null" -> "", "Name()" -> "Name".
bool parseFunction(Span v, const char* file, std::uint32_t line, const char* which, char* out,
                   Errors* errors) {
  v = text::trim(v);
  if (v.equals("null")) {
    out[0] = '\0';
    return true;
  }
  Span name{v.begin, v.end};
  bool ok = v.size() > 2 && v.end[-2] == '(' && v.end[-1] == ')';
  if (ok) {
    name.end -= 2;
    name = text::trim(name);
    ok = text::isIdentifier(name);
  }
  if (!ok) {
    errors->add(file, line, "%s function must be 'null' or 'Name()', not '%s'", which, Quoted(v).text);
    return false;
  }
  if (!text::copy(name, out, kMaxName)) {
    errors->add(file, line, "%s function name longer than %u characters", which,
                static_cast<unsigned>(kMaxName - 1));
    return false;
  }
  return true;
}

// `"Obj.Port.Data.S", connect, handler`
bool parseService(Span v, const char* file, std::uint32_t line, Service* s, Errors* errors) {
  if (v.empty() || *v.begin != '"') {
    errors->add(file, line, "Service must start with a quoted port name, found '%s'", Quoted(v).text);
    return false;
  }
  const char* close = v.begin + 1;
  while (close < v.end && *close != '"') ++close;
  if (close == v.end) {
    errors->add(file, line, "Service port name has no closing quote");
    return false;
  }
  if (!parsePortRef(Span{v.begin + 1, close}, "service", file, line, &s->port, errors)) return false;
  Span rest = text::trim(Span{close + 1, v.end});
  const char* comma2 = nullptr;
  if (!rest.empty() && *rest.begin == ',') {
    for (const char* p = rest.begin + 1; p < rest.end; ++p)
      if (*p == ',') {
        comma2 = p;
        break;
      }
  }
  if (!comma2) {
    errors->add(file, line, "Service needs '\"port\", connect function, handler function'");
    return false;
  }
  if (!parseFunction(Span{rest.begin + 1, comma2}, file, line, "connect", s->connect_fn, errors)) return false;
  const char* which = s->port.direction == PortRef::kSubject ? "ready" : "notify";
  if (!parseFunction(Span{comma2 + 1, rest.end}, file, line, which, s->handler_fn, errors)) return false;
  if (s->port.direction == PortRef::kObserver && s->handler_fn[0] == '\0') {
    errors->add(file, line, "observer %s.%s needs a notify function, not null", s->port.object, s->port.port);
    return false;
  }
  s->line = line;
  return true;
}

bool once(std::uint32_t* seen, const char* key, const char* file, std::uint32_t line, Errors* errors) {
  if (*seen) {
    errors->add(file, line, "%s given again (first on line %u)", key, static_cast<unsigned>(*seen));
    return false;
  }
  *seen = line;
  return true;
}

bool addService(const Service& s, const char* file, StubCfg* out, Errors* errors) {
  for (std::size_t i = 0; i < out->count; ++i) {
    const PortRef& o = out->services[i].port;
    if (o.direction == s.port.direction && std::strcmp(o.port, s.port.port) == 0) {
      errors->add(file, s.line, "port %s.%c already declared on line %u", s.port.port, s.port.direction,
                  static_cast<unsigned>(out->services[i].line));
      return false;
    }
  }
  if (out->count == StubCfg::kMaxServices) {
    errors->add(file, s.line, "more than %u services", static_cast<unsigned>(StubCfg::kMaxServices));
    return false;
  }
  out->services[out->count++] = s;
  return true;
}

// The checks that need the whole file.  The counts are not compared when a
// Service line was refused (that error is already reported).
void checkWhole(const Seen& seen, bool bad_service, const char* file, StubCfg* out, Errors* errors) {
  static const char* const kKeys[3] = {"ObjectName", "NumOfOSubject", "NumOfOObserver"};
  const std::uint32_t lines[3] = {seen.object_name, seen.num_subjects, seen.num_observers};
  for (int i = 0; i < 3; ++i)
    if (!lines[i]) errors->add(file, 0, "%s is missing", kKeys[i]);
  std::uint32_t subjects = 0, observers = 0;
  for (std::size_t i = 0; i < out->count; ++i) {
    const Service& s = out->services[i];
    (s.port.direction == PortRef::kSubject ? subjects : observers)++;
    if (out->object_name[0] && std::strcmp(s.port.object, out->object_name) != 0)
      errors->add(file, s.line, "service of object '%s' in the stub of '%s'", s.port.object, out->object_name);
  }
  if (bad_service) return;
  if (seen.num_subjects && subjects != out->num_subjects)
    errors->add(file, seen.num_subjects, "NumOfOSubject is %u but %u subject services are listed",
                static_cast<unsigned>(out->num_subjects), static_cast<unsigned>(subjects));
  if (seen.num_observers && observers != out->num_observers)
    errors->add(file, seen.num_observers, "NumOfOObserver is %u but %u observer services are listed",
                static_cast<unsigned>(out->num_observers), static_cast<unsigned>(observers));
}

}  // namespace

const Service* StubCfg::find(const char* port, PortRef::Direction d) const {
  for (std::size_t i = 0; i < count; ++i)
    if (services[i].port.direction == d && std::strcmp(services[i].port.port, port) == 0) return &services[i];
  return nullptr;
}

bool parseStubCfg(const char* data, std::size_t size, const char* file, StubCfg* out, Errors* errors) {
  const std::size_t errors_before = errors->total();
  std::snprintf(out->file, sizeof out->file, "%s", file);
  out->object_name[0] = '\0';
  out->num_subjects = out->num_observers = 0;
  out->count = 0;
  Seen seen;
  bool bad_service = false;
  text::Lines lines(data, size);
  Span raw;
  std::uint32_t n = 0;
  while (lines.next(&raw, &n)) {
    Span body = text::trim(text::stripComment(raw, "//"));
    if (body.empty()) continue;
    if (const char* bad = text::findBadByte(body)) {
      errors->add(file, n, "invalid byte 0x%02x in column %u", static_cast<unsigned char>(*bad),
                  static_cast<unsigned>(bad - raw.begin + 1));
      continue;
    }
    const char* colon = body.begin;
    while (colon < body.end && *colon != ':') ++colon;
    if (colon == body.end) {
      errors->add(file, n, "expected 'Key : value', found '%s'", Quoted(body).text);
      continue;
    }
    Span key = text::trim(Span{body.begin, colon});
    Span value = text::trim(Span{colon + 1, body.end});
    if (key.equals("ObjectName")) {
      if (!once(&seen.object_name, "ObjectName", file, n, errors)) continue;
      if (!text::isIdentifier(value) || !text::copy(value, out->object_name, kMaxName)) {
        errors->add(file, n, "ObjectName '%s' must be an identifier of at most %u characters",
                    Quoted(value).text, static_cast<unsigned>(kMaxName - 1));
        out->object_name[0] = '\0';
      }
    } else if (key.equals("NumOfOSubject")) {
      if (once(&seen.num_subjects, "NumOfOSubject", file, n, errors) &&
          !parseCount(value, file, n, "NumOfOSubject", &out->num_subjects, errors))
        seen.num_subjects = 0;
    } else if (key.equals("NumOfOObserver")) {
      if (once(&seen.num_observers, "NumOfOObserver", file, n, errors) &&
          !parseCount(value, file, n, "NumOfOObserver", &out->num_observers, errors))
        seen.num_observers = 0;
    } else if (key.equals("Service")) {
      Service s;
      if (!parseService(value, file, n, &s, errors) || !addService(s, file, out, errors)) bad_service = true;
    } else {
      errors->add(file, n, "unknown key '%s' (ObjectName, NumOfOSubject, NumOfOObserver, Service)",
                  Quoted(key).text);
    }
  }
  checkWhole(seen, bad_service, file, out, errors);
  return errors->total() == errors_before;
}

bool loadStubCfg(const char* path, StubCfg* out, Errors* errors) {
  text::FileText f(path, errors);
  if (!f.ok()) {
    std::snprintf(out->file, sizeof out->file, "%s", path);
    out->count = 0;
    return false;
  }
  return parseStubCfg(f.data(), f.size(), path, out, errors);
}

}  // namespace hakobu::config
