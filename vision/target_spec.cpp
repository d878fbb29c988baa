#include "vision/target_spec.h"

#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstring>

namespace hakobu::vision {
namespace {

void fail(SpecError* err, const char* fmt, ...) {
  if (!err) return;
  va_list ap;
  va_start(ap, fmt);
  std::vsnprintf(err->text, sizeof err->text, fmt, ap);
  va_end(ap);
}

// A strict reader for one flat JSON object whose values are numbers or
// strings.  Delicate because it is the only defence against a mistyped file
// on the robot: every byte is accounted for and positions are reported.
class FlatJson {
 public:
  FlatJson(const char* text, std::size_t len, const char* file, SpecError* err)
      : s_(text), n_(len), file_(file ? file : "<spec>"), err_(err) {}

  struct Value {
    bool is_string = false;
    double number = 0;
    char str[TargetSpec::kNameLen + 1] = {};
    bool too_long = false;
  };

  // Calls on_field(key, value, line, col) for each member; false on a syntax
  // error (already reported) or when on_field returns false.
  template <class F>
  bool parse(F on_field) {
    skipSpace();
    if (!expect('{')) return false;
    skipSpace();
    if (peek() == '}') { ++i_; return finish(); }
    for (;;) {
      skipSpace();
      int line = line_, column = col();
      char key[48];
      if (peek() != '"') return syntax("expected a field name in double quotes");
      bool key_long = false;
      if (!readString(key, sizeof key, &key_long)) return false;
      if (key_long) return syntax("field name too long");
      skipSpace();
      if (!expect(':')) return false;
      skipSpace();
      Value v;
      if (peek() == '"') {
        v.is_string = true;
        if (!readString(v.str, sizeof v.str, &v.too_long)) return false;
      } else if (peek() == '-' || (peek() >= '0' && peek() <= '9')) {
        if (!readNumber(&v.number)) return false;
      } else if (peek() == '{' || peek() == '[') {
        return syntax("field \"%s\": nested objects and arrays are not allowed", key);
      } else if (startsWith("true") || startsWith("false") || startsWith("null")) {
        return syntax("field \"%s\": expected a number or a string", key);
      } else {
        return syntax("field \"%s\": expected a value", key);
      }
      if (!on_field(key, v, line, column)) return false;
      skipSpace();
      if (peek() == ',') { ++i_; continue; }
      if (peek() == '}') { ++i_; return finish(); }
      return syntax("expected ',' or '}'");
    }
  }

  const char* file() const { return file_; }
  int line() const { return line_; }

 private:
  bool finish() {
    skipSpace();
    if (i_ != n_) return syntax("unexpected text after the closing '}'");
    return true;
  }
  char peek() const { return i_ < n_ ? s_[i_] : '\0'; }
  bool atEnd() const { return i_ >= n_; }
  int col() const { return static_cast<int>(i_ - line_start_) + 1; }
  bool startsWith(const char* w) const {
    std::size_t k = std::strlen(w);
    return n_ - i_ >= k && std::memcmp(s_ + i_, w, k) == 0;
  }
  void skipSpace() {
    while (i_ < n_) {
      char c = s_[i_];
      if (c == '\n') { ++i_; ++line_; line_start_ = i_; }
      else if (c == ' ' || c == '\t' || c == '\r') ++i_;
      else break;
    }
  }
  bool syntax(const char* fmt, ...) {
    if (!err_) return false;
    char what[140];
    va_list ap;
    va_start(ap, fmt);
    std::vsnprintf(what, sizeof what, fmt, ap);
    va_end(ap);
    if (atEnd()) fail(err_, "%s:%d: %s (at end of file)", file_, line_, what);
    else fail(err_, "%s:%d:%d: %s", file_, line_, col(), what);
    return false;
  }
  bool expect(char c) {
    if (peek() != c || atEnd()) return syntax("expected '%c'", c);
    ++i_;
    return true;
  }
  bool readString(char* out, std::size_t cap, bool* too_long) {
    ++i_;  // opening quote
    std::size_t k = 0;
    for (;;) {
      if (atEnd()) return syntax("unterminated string");
      char c = s_[i_++];
      if (c == '"') break;
      if (static_cast<unsigned char>(c) < 0x20) { --i_; return syntax("control character in a string"); }
      if (c == '\\') {
        if (atEnd()) return syntax("unterminated string");
        char e = s_[i_++];
        switch (e) {
          case '"': case '\\': case '/': c = e; break;
          case 'b': c = '\b'; break;
          case 'f': c = '\f'; break;
          case 'n': c = '\n'; break;
          case 'r': c = '\r'; break;
          case 't': c = '\t'; break;
          case 'u': {
            unsigned v = 0;
            for (int d = 0; d < 4; ++d) {
              char h = peek();
              if (atEnd()) return syntax("unterminated \\u escape");
              unsigned x = (h >= '0' && h <= '9') ? unsigned(h - '0')
                         : (h >= 'a' && h <= 'f') ? unsigned(h - 'a' + 10)
                         : (h >= 'A' && h <= 'F') ? unsigned(h - 'A' + 10) : 16u;
              if (x == 16u) return syntax("bad \\u escape");
              v = v * 16 + x;
              ++i_;
            }
            if (v == 0 || v > 0x7f) return syntax("\\u escape outside printable ASCII");
            c = static_cast<char>(v);
            break;
          }
          default: --i_; return syntax("unknown escape '\\%c'", e);
        }
      }
      if (k + 1 < cap) out[k++] = c;
      else *too_long = true;
    }
    out[k] = '\0';
    return true;
  }
  bool readNumber(double* out) {
    // JSON grammar: -? (0 | [1-9][0-9]*) (. [0-9]+)? ([eE] [+-]? [0-9]+)?
    double sign = 1;
    if (peek() == '-') { sign = -1; ++i_; }
    if (!(peek() >= '0' && peek() <= '9') || atEnd()) return syntax("bad number");
    double v = 0;
    if (peek() == '0') {
      ++i_;
      if (peek() >= '0' && peek() <= '9' && !atEnd()) return syntax("bad number: leading zero");
    } else {
      while (!atEnd() && peek() >= '0' && peek() <= '9') v = v * 10 + (s_[i_++] - '0');
    }
    if (!atEnd() && peek() == '.') {
      ++i_;
      if (atEnd() || !(peek() >= '0' && peek() <= '9')) return syntax("bad number: digits expected after '.'");
      double scale = 0.1;
      while (!atEnd() && peek() >= '0' && peek() <= '9') { v += scale * (s_[i_++] - '0'); scale *= 0.1; }
    }
    if (!atEnd() && (peek() == 'e' || peek() == 'E')) {
      ++i_;
      int esign = 1;
      if (peek() == '+' || peek() == '-') { esign = peek() == '-' ? -1 : 1; ++i_; }
      if (atEnd() || !(peek() >= '0' && peek() <= '9')) return syntax("bad number: exponent digits expected");
      int e = 0;
      while (!atEnd() && peek() >= '0' && peek() <= '9') {
        if (e < 1000) e = e * 10 + (s_[i_] - '0');
        ++i_;
      }
      v *= std::pow(10.0, esign * e);
    }
    if (!std::isfinite(v)) return syntax("number out of range");
    *out = sign * v;
    return true;
  }

  const char* s_;
  std::size_t n_;
  const char* file_;
  SpecError* err_;
  std::size_t i_ = 0;
  int line_ = 1;
  std::size_t line_start_ = 0;
};

struct Field {
  const char* key;
  bool is_string;
  float TargetSpec::*number;
  char (TargetSpec::*text)[TargetSpec::kNameLen];
};

constexpr Field kFields[] = {
    {"height_mm", false, &TargetSpec::height_mm, nullptr},
    {"front", true, nullptr, &TargetSpec::front},
    {"back", true, nullptr, &TargetSpec::back},
    {"side", true, nullptr, &TargetSpec::side},
    {"tape_width_mm", false, &TargetSpec::tape_width_mm, nullptr},
    {"end_inset_mm", false, &TargetSpec::end_inset_mm, nullptr},
    {"edge_inset_mm", false, &TargetSpec::edge_inset_mm, nullptr},
};
constexpr std::size_t kNumFields = sizeof kFields / sizeof kFields[0];

bool sameName(const char* a, const char* b) { return std::strcmp(a, b) == 0; }

}  // namespace

const char* TargetSpec::name(LineRole r) const {
  switch (r) {
    case LineRole::kFront: return front;
    case LineRole::kBack: return back;
    case LineRole::kSide: return side;
    default: return "";
  }
}

bool checkTargetSpec(const TargetSpec& s, const char* file, SpecError* err) {
  const char* f = file ? file : "<spec>";
  struct Range { const char* key; float v; float lo, hi; };
  const Range ranges[] = {
      {"height_mm", s.height_mm, 1.0f, 1000.0f},
      {"tape_width_mm", s.tape_width_mm, 1.0f, 200.0f},
      {"end_inset_mm", s.end_inset_mm, 0.0f, 500.0f},
      {"edge_inset_mm", s.edge_inset_mm, 0.0f, 500.0f},
  };
  for (const Range& r : ranges) {
    if (!(r.v >= r.lo && r.v <= r.hi)) {
      fail(err, "%s: field \"%s\": %g is outside %g..%g mm", f, r.key, static_cast<double>(r.v),
           static_cast<double>(r.lo), static_cast<double>(r.hi));
      return false;
    }
  }
  const char* keys[kNumRoles] = {"front", "back", "side"};
  const char* names[kNumRoles] = {s.front, s.back, s.side};
  for (std::size_t i = 0; i < kNumRoles; ++i) {
    if (names[i][0] == '\0') {
      fail(err, "%s: field \"%s\": empty colour name", f, keys[i]);
      return false;
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (sameName(names[i], names[j])) {
        fail(err, "%s: field \"%s\": colour \"%s\" is already the %s line", f, keys[i], names[i], keys[j]);
        return false;
      }
    }
  }
  return true;
}

bool parseTargetSpec(const char* text, std::size_t len, const char* file, TargetSpec* out,
                     SpecError* err) {
  TargetSpec spec;
  bool seen[kNumFields] = {};
  FlatJson json(text, len, file, err);
  bool ok = json.parse([&](const char* key, const FlatJson::Value& v, int line, int col) {
    for (std::size_t k = 0; k < kNumFields; ++k) {
      const Field& fd = kFields[k];
      if (!sameName(fd.key, key)) continue;
      if (seen[k]) {
        fail(err, "%s:%d:%d: field \"%s\" given twice", json.file(), line, col, key);
        return false;
      }
      seen[k] = true;
      if (fd.is_string != v.is_string) {
        fail(err, "%s:%d:%d: field \"%s\": expected a %s", json.file(), line, col, key,
             fd.is_string ? "colour name string" : "number (mm)");
        return false;
      }
      if (fd.is_string) {
        if (v.too_long) {
          fail(err, "%s:%d:%d: field \"%s\": colour name longer than %u characters", json.file(), line,
               col, key, static_cast<unsigned>(TargetSpec::kNameLen - 1));
          return false;
        }
        std::memcpy(spec.*fd.text, v.str, TargetSpec::kNameLen);
        (spec.*fd.text)[TargetSpec::kNameLen - 1] = '\0';
      } else {
        spec.*fd.number = static_cast<float>(v.number);
      }
      return true;
    }
    fail(err, "%s:%d:%d: unknown field \"%s\" (expected height_mm, front, back, side, tape_width_mm, "
              "end_inset_mm, edge_inset_mm)", json.file(), line, col, key);
    return false;
  });
  if (!ok) return false;
  for (std::size_t k = 0; k < kNumFields; ++k) {
    if (!seen[k]) {
      fail(err, "%s: missing field \"%s\"", json.file(), kFields[k].key);
      return false;
    }
  }
  if (!checkTargetSpec(spec, json.file(), err)) return false;
  *out = spec;
  return true;
}

TargetSpec defaultTargetSpec() {
  TargetSpec s;
  const auto name = [](char (&dst)[TargetSpec::kNameLen], const char* src) {
    std::size_t i = 0;
    for (; src[i] != '\0' && i + 1 < TargetSpec::kNameLen; ++i) dst[i] = src[i];
    dst[i] = '\0';
  };
  name(s.front, "pink");
  name(s.back, "blue");
  name(s.side, "yellow");
  s.height_mm = 90;
  s.tape_width_mm = 20;
  s.end_inset_mm = 10;
  s.edge_inset_mm = 5;
  return s;
}

bool readConfigFile(const char* path, const char* what, char* buf, std::size_t cap, std::size_t* n,
                    SpecError* err) {
  std::FILE* f = std::fopen(path, "rb");
  if (!f) {
    fail(err, "%s: cannot open the %s", path, what);
    return false;
  }
  *n = std::fread(buf, 1, cap, f);
  const bool read_error = std::ferror(f) != 0;
  std::fclose(f);
  if (read_error) {
    fail(err, "%s: read error", path);
    return false;
  }
  if (*n == cap) {
    fail(err, "%s: larger than %zu bytes: not a %s", path, cap - 1, what);
    return false;
  }
  return true;
}

bool loadTargetSpec(const char* path, TargetSpec* out, SpecError* err) {
  char buf[4097];
  std::size_t n = 0;
  if (!readConfigFile(path, "target spec", buf, sizeof buf, &n, err)) return false;
  return parseTargetSpec(buf, n, path, out, err);
}

bool bindRoles(const TargetSpec& spec, const char* const* names, std::size_t num_names,
               const char* col_file, RoleTable* out, SpecError* err) {
  const char* f = col_file ? col_file : "<colours>";
  RoleTable t;
  for (LineRole& r : t.role) r = LineRole::kNone;
  const char* keys[kNumRoles] = {"front", "back", "side"};
  if (num_names > RoleTable::kMaxColours) num_names = RoleTable::kMaxColours;
  for (std::size_t i = 0; i < kNumRoles; ++i) {
    const LineRole role = static_cast<LineRole>(i);
    const char* want = spec.name(role);
    std::size_t found = num_names;
    for (std::size_t c = 0; c < num_names; ++c) {
      if (names[c] && sameName(names[c], want)) { found = c; break; }
    }
    if (found == num_names) {
      fail(err, "target spec field \"%s\": colour \"%s\" is not a class in %s", keys[i], want, f);
      return false;
    }
    if (t.role[found] != LineRole::kNone) {
      fail(err, "target spec field \"%s\": colour \"%s\" already has a role", keys[i], want);
      return false;
    }
    t.role[found] = role;
    t.colour[i] = static_cast<std::uint8_t>(found);
  }
  *out = t;
  return true;
}

}  // namespace hakobu::vision
