#include "hal/config/connect_cfg.h"

#include <cstdio>
#include <cstring>

#include "hal/config/text.h"

namespace hakobu::config {

using text::Quoted;
using text::Span;

// Parses one non-empty, comment-free line; false (with an error) if bad.
static bool parseLine(Span body, const char* file, std::uint32_t line, Connection* c,
                      Errors* errors) {
  Span rest = body, first, second, extra;
  text::nextToken(&rest, &first);
  if (!text::nextToken(&rest, &second)) {
    errors->add(file, line, "expected 'Subject.Port.Data.S Observer.Port.Data.O', found only '%s'",
                Quoted(first).text);
    return false;
  }
  if (text::nextToken(&rest, &extra)) {
    errors->add(file, line, "unexpected '%s' after the observer", Quoted(extra).text);
    return false;
  }
  if (!parsePortRef(first, "subject", file, line, &c->subject, errors)) return false;
  if (!parsePortRef(second, "observer", file, line, &c->observer, errors)) return false;
  if (c->subject.direction != PortRef::kSubject) {
    errors->add(file, line, "first entry '%s' must be a subject (.S)", Quoted(first).text);
    return false;
  }
  if (c->observer.direction != PortRef::kObserver) {
    errors->add(file, line, "second entry '%s' must be an observer (.O)", Quoted(second).text);
    return false;
  }
  if (std::strcmp(c->subject.data, c->observer.data) != 0) {
    errors->add(file, line, "type mismatch: subject sends %s, observer expects %s",
                c->subject.data, c->observer.data);
    return false;
  }
  c->line = line;
  return true;
}

bool parseConnectCfg(const char* data, std::size_t size, const char* file, ConnectCfg* out,
                     Errors* errors) {
  const std::size_t errors_before = errors->total();
  std::snprintf(out->file, sizeof out->file, "%s", file);
  out->count = 0;
  text::Lines lines(data, size);
  Span raw;
  std::uint32_t n = 0;
  while (lines.next(&raw, &n)) {
    Span body = text::trim(text::stripComment(raw, "#"));
    if (body.empty()) continue;
    if (const char* bad = text::findBadByte(body)) {
      errors->add(file, n, "invalid byte 0x%02x in column %u", static_cast<unsigned char>(*bad),
                  static_cast<unsigned>(bad - raw.begin + 1));
      continue;
    }
    Connection c;
    if (!parseLine(body, file, n, &c, errors)) continue;
    bool duplicate = false;
    for (std::size_t i = 0; i < out->count && !duplicate; ++i) {
      const Connection& o = out->connections[i];
      if (samePort(o.subject, c.subject) && samePort(o.observer, c.observer)) {
        errors->add(file, n, "duplicate of the connection on line %u", static_cast<unsigned>(o.line));
        duplicate = true;
      }
    }
    if (duplicate) continue;
    if (out->count == ConnectCfg::kMaxConnections) {
      errors->add(file, n, "more than %u connections", static_cast<unsigned>(ConnectCfg::kMaxConnections));
      continue;
    }
    out->connections[out->count++] = c;
  }
  return errors->total() == errors_before;
}

bool loadConnectCfg(const char* path, ConnectCfg* out, Errors* errors) {
  text::FileText f(path, errors);
  if (!f.ok()) {
    std::snprintf(out->file, sizeof out->file, "%s", path);
    out->count = 0;
    return false;
  }
  return parseConnectCfg(f.data(), f.size(), path, out, errors);
}

}  // namespace hakobu::config
