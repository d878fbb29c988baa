#include "hal/config/object_cfg.h"

#include <cstdio>
#include <cstring>

#include "hal/config/text.h"

namespace hakobu::config {

using text::Quoted;
using text::Span;

static bool isFatChar(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
}

// Checks one path; fills e or adds an error.
static bool parsePath(Span path, const char* file, std::uint32_t line, ObjectEntry* e,
                      Errors* errors) {
  if (path.size() < 4 || std::memcmp(path.begin, "/MS/", 4) != 0) {
    errors->add(file, line, "'%s' must be an absolute Memory Stick path starting with /MS/",
                Quoted(path).text);
    return false;
  }
  if (path.size() >= ObjectEntry::kMaxPath) {
    errors->add(file, line, "path longer than %u characters", static_cast<unsigned>(ObjectEntry::kMaxPath - 1));
    return false;
  }
  const char* last = path.begin + 1;   // start of the last component
  for (const char* p = path.begin + 1; p <= path.end; ++p) {
    if (p != path.end && *p != '/') continue;
    Span part{last, p};
    bool is_file = p == path.end;
    Span name = part;
    if (is_file) {
      if (part.size() < 5 || std::memcmp(part.end - 4, ".BIN", 4) != 0) {
        errors->add(file, line, "'%s' is not an object binary NAME.BIN (upper case)", Quoted(part).text);
        return false;
      }
      name.end -= 4;
    }
    bool ok = name.size() >= 1 && name.size() <= 8;
    for (const char* c = name.begin; ok && c < name.end; ++c) ok = isFatChar(*c);
    if (!ok) {
      errors->add(file, line, "'%s' is not a FAT 8.3 upper-case name (1-8 of A-Z 0-9 _ -)",
                  Quoted(part).text);
      return false;
    }
    if (is_file) text::copy(name, e->base, sizeof e->base);
    last = p + 1;
  }
  text::copy(path, e->path, sizeof e->path);
  e->line = line;
  return true;
}

bool parseObjectCfg(const char* data, std::size_t size, const char* file, ObjectCfg* out,
                    Errors* errors) {
  const std::size_t errors_before = errors->total();
  std::snprintf(out->file, sizeof out->file, "%s", file);
  out->count = 0;
  text::Lines lines(data, size);
  Span raw;
  std::uint32_t n = 0;
  while (lines.next(&raw, &n)) {
    Span rest = text::trim(text::stripComment(raw, "#"));
    if (rest.empty()) continue;
    if (const char* bad = text::findBadByte(rest)) {
      errors->add(file, n, "invalid byte 0x%02x in column %u", static_cast<unsigned char>(*bad),
                  static_cast<unsigned>(bad - raw.begin + 1));
      continue;
    }
    Span path, extra;
    text::nextToken(&rest, &path);
    if (text::nextToken(&rest, &extra)) {
      errors->add(file, n, "one path per line; unexpected '%s'", Quoted(extra).text);
      continue;
    }
    ObjectEntry e;
    if (!parsePath(path, file, n, &e, errors)) continue;
    bool duplicate = false;
    for (std::size_t i = 0; i < out->count && !duplicate; ++i) {
      if (std::strcmp(out->objects[i].path, e.path) == 0) {
        errors->add(file, n, "%s already listed on line %u", e.path,
                    static_cast<unsigned>(out->objects[i].line));
        duplicate = true;
      }
    }
    if (duplicate) continue;
    if (out->count == ObjectCfg::kMaxObjects) {
      errors->add(file, n, "more than %u objects", static_cast<unsigned>(ObjectCfg::kMaxObjects));
      continue;
    }
    out->objects[out->count++] = e;
  }
  return errors->total() == errors_before;
}

bool loadObjectCfg(const char* path, ObjectCfg* out, Errors* errors) {
  text::FileText f(path, errors);
  if (!f.ok()) {
    std::snprintf(out->file, sizeof out->file, "%s", path);
    out->count = 0;
    return false;
  }
  return parseObjectCfg(f.data(), f.size(), path, out, errors);
}

}  // namespace hakobu::config
