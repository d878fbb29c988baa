#include "vision/color_table.h"

#include <cstdarg>
#include <cstdio>
#include <cstring>

namespace hakobu::vision {
namespace {

void fail(LoadError& err, const char* fmt, ...) {
  std::va_list ap;
  va_start(ap, fmt);
  std::vsnprintf(err.text, sizeof err.text, fmt, ap);
  va_end(ap);
}

// One header line of a .tm: [begin, newline); advances pos past the newline.
bool headerLine(const std::uint8_t* data, std::size_t size, std::size_t& pos, char* out,
                std::size_t cap) {
  std::size_t n = 0;
  while (pos < size && pos < ColorTable::kHeaderMax) {
    const char c = static_cast<char>(data[pos++]);
    if (c == '\n') {
      if (n > 0 && out[n - 1] == '\r') --n;
      out[n] = '\0';
      return true;
    }
    if (n + 1 >= cap) return false;
    out[n++] = c;
  }
  return false;
}

// Swaps the U and V axes of a table stored with index (Y, A, B) -> (Y, B, A).
void swapUV(std::uint8_t* cells) {
  for (std::uint32_t y = 0; y < 16; ++y)
    for (std::uint32_t a = 0; a < 64; ++a)
      for (std::uint32_t b = a + 1; b < 64; ++b) {
        std::uint8_t& p = cells[(y << 12) | (a << 6) | b];
        std::uint8_t& q = cells[(y << 12) | (b << 6) | a];
        const std::uint8_t t = p;
        p = q;
        q = t;
      }
}

const char* skipSpace(const char* p, const char* end) {
  while (p < end && (*p == ' ' || *p == '\t' || *p == '\r')) ++p;
  return p;
}

// Parses a non-negative decimal integer; false when none is there.
bool parseUint(const char*& p, const char* end, std::uint32_t& out) {
  p = skipSpace(p, end);
  if (p >= end || *p < '0' || *p > '9') return false;
  std::uint32_t v = 0;
  while (p < end && *p >= '0' && *p <= '9') {
    if (v > 100000000u) return false;
    v = v * 10 + static_cast<std::uint32_t>(*p - '0');
    ++p;
  }
  out = v;
  return true;
}

// Parses a decimal fraction such as 0.75 into 1/256 units.
bool parseFixed8(const char*& p, const char* end, std::int32_t& out) {
  std::uint32_t whole = 0;
  if (!parseUint(p, end, whole) || whole > 1000) return false;
  std::int32_t v = static_cast<std::int32_t>(whole) * 256;
  if (p < end && *p == '.') {
    ++p;
    std::int32_t scale = 256, frac = 0;
    int digits = 0;
    while (p < end && *p >= '0' && *p <= '9') {
      if (digits < 6) {
        frac = frac * 10 + (*p - '0');
        scale *= 10;
        ++digits;
      }
      ++p;
    }
    // frac / 10^digits * 256, rounded.
    std::int32_t den = 1;
    for (int i = 0; i < digits; ++i) den *= 10;
    (void)scale;
    v += (frac * 256 + den / 2) / den;
  }
  out = v;
  return true;
}

}  // namespace

int ColorTable::findClass(const char* name) const {
  for (int i = 0; i < num_classes_; ++i)
    if (std::strcmp(classes_[i].name, name) == 0) return i;
  return -1;
}

bool ColorTable::setClasses(const ColorClass* classes, int n) {
  if (n < 1 || n > kMaxClasses) return false;
  for (int i = 0; i < n; ++i) classes_[i] = classes[i];
  num_classes_ = n;
  return true;
}

bool ColorTable::parseTm(const std::uint8_t* data, std::size_t size, const char* file,
                         LoadError& err) {
  std::size_t pos = 0;
  char magic[16], space[16], dims[32];
  if (!headerLine(data, size, pos, magic, sizeof magic) || std::strcmp(magic, "TMAP") != 0) {
    fail(err, "%s: not a threshold map: the first line must be \"TMAP\"", file);
    return false;
  }
  if (!headerLine(data, size, pos, space, sizeof space)) {
    fail(err, "%s: header line 2 (colour space) is missing or too long", file);
    return false;
  }
  bool swapped;
  if (std::strcmp(space, "YUV'8") == 0) {
    swapped = false;
  } else if (std::strcmp(space, "YUV8") == 0) {
    swapped = true;
  } else {
    fail(err, "%s: header line 2: colour space \"%s\" is not YUV'8 or YUV8", file, space);
    return false;
  }
  if (!headerLine(data, size, pos, dims, sizeof dims)) {
    fail(err, "%s: header line 3 (table size) is missing or too long", file);
    return false;
  }
  unsigned ny = 0, nu = 0, nv = 0;
  char extra = 0;
  if (std::sscanf(dims, "%u %u %u %c", &ny, &nu, &nv, &extra) != 3 || ny != 16 || nu != 64 ||
      nv != 64) {
    fail(err, "%s: header line 3: table size \"%s\" is not \"16 64 64\"", file, dims);
    return false;
  }
  const std::size_t payload = size - pos;
  if (payload != kCells) {
    fail(err, "%s: %s table data: %zu bytes after the %zu-byte header, expected %zu", file,
         payload < kCells ? "truncated" : "oversized", payload, pos, kCells);
    return false;
  }
  std::memcpy(cells_, data + pos, kCells);
  if (swapped) swapUV(cells_);
  return true;
}

bool ColorTable::parseCol(const char* text, std::size_t size, const char* file, LoadError& err) {
  return parseColClasses(text, size, file, classes_, kMaxClasses, &num_classes_, err);
}

bool parseColClasses(const char* text, std::size_t size, const char* file, ColorClass* out, int cap, int* count,
                     LoadError& err) {
  const char* p = text;
  const char* end = text + size;
  int n = 0;
  for (int line = 1; p < end; ++line) {
    const char* eol = p;
    while (eol < end && *eol != '\n') ++eol;
    const char* q = skipSpace(p, eol);
    if (q == eol || *q == '#') {  // blank or comment
      p = eol < end ? eol + 1 : eol;
      continue;
    }
    std::uint32_t index = 0, rgb[3] = {}, min_area = 0;
    std::int32_t density = 0;
    if (!parseUint(q, eol, index)) {
      fail(err, "%s:%d: field 1 (class index) is not a number", file, line);
      return false;
    }
    if (index != static_cast<std::uint32_t>(n)) {
      fail(err, "%s:%d: class index %u out of order: expected %d", file, line, index, n);
      return false;
    }
    if (n >= cap) {
      fail(err, "%s:%d: more than %d classes", file, line, cap);
      return false;
    }
    q = skipSpace(q, eol);
    if (q >= eol || *q != '(') {
      fail(err, "%s:%d: field 2 (colour) must start with '('", file, line);
      return false;
    }
    ++q;
    static const char* const kRgb[3] = {"red", "green", "blue"};
    for (int c = 0; c < 3; ++c)
      if (!parseUint(q, eol, rgb[c]) || rgb[c] > 255) {
        fail(err, "%s:%d: field 2 (colour): %s is not a number 0-255", file, line, kRgb[c]);
        return false;
      }
    q = skipSpace(q, eol);
    if (q >= eol || *q != ')') {
      fail(err, "%s:%d: field 2 (colour) must end with ')'", file, line);
      return false;
    }
    q = skipSpace(q + 1, eol);
    if (q >= eol || *q != '"') {
      fail(err, "%s:%d: field 3 (name) must be in double quotes", file, line);
      return false;
    }
    const char* name = ++q;
    while (q < eol && *q != '"') ++q;
    if (q >= eol) {
      fail(err, "%s:%d: field 3 (name): closing quote missing", file, line);
      return false;
    }
    const std::size_t name_len = static_cast<std::size_t>(q - name);
    if (name_len == 0 || name_len >= sizeof out[0].name) {
      fail(err, "%s:%d: field 3 (name) must be 1-%zu characters", file, line, sizeof out[0].name - 1);
      return false;
    }
    ++q;
    if (!parseUint(q, eol, min_area)) {
      fail(err, "%s:%d: field 4 (minArea) is not a number", file, line);
      return false;
    }
    if (!parseFixed8(q, eol, density)) {
      fail(err, "%s:%d: field 5 (mergeDensity) is not a number", file, line);
      return false;
    }
    q = skipSpace(q, eol);
    if (q != eol) {
      fail(err, "%s:%d: unexpected text after field 5", file, line);
      return false;
    }
    ColorClass& c = out[n];
    c.r = static_cast<std::uint8_t>(rgb[0]);
    c.g = static_cast<std::uint8_t>(rgb[1]);
    c.b = static_cast<std::uint8_t>(rgb[2]);
    std::memcpy(c.name, name, name_len);
    c.name[name_len] = '\0';
    c.min_area = min_area;
    c.merge_density_q8 = density;
    ++n;
    p = eol < end ? eol + 1 : eol;
  }
  if (n == 0) {
    fail(err, "%s: no colour classes", file);
    return false;
  }
  *count = n;
  return true;
}

bool ColorTable::checkCells(const char* tm_file, const char* col_file, LoadError& err) const {
  for (std::uint32_t i = 0; i < kCells; ++i)
    if (cells_[i] >= num_classes_) {
      fail(err,
           "%s: cell %u (Y %u-%u, U %u-%u, V %u-%u) holds class %u but %s lists only %d classes "
           "(0-%d)",
           tm_file, i, (i >> 12) << 4, ((i >> 12) << 4) + 15, ((i >> 6) & 63) << 2,
           (((i >> 6) & 63) << 2) + 3, (i & 63) << 2, ((i & 63) << 2) + 3, cells_[i], col_file,
           num_classes_, num_classes_ - 1);
      return false;
    }
  return true;
}

bool ColorTable::load(const char* tm_path, const char* col_path, LoadError& err) {
  // Into a scratch table first: a load that fails part way (a good .tm, a
  // bad .col) leaves this table as it was.  Start-up only, so static.
  static ColorTable scratch;
  if (!scratch.loadFiles(tm_path, col_path, err)) return false;
  *this = scratch;
  return true;
}

bool ColorTable::loadFiles(const char* tm_path, const char* col_path, LoadError& err) {
  // Loading happens at start-up, not per frame: a static buffer one byte
  // larger than the largest valid file tells "oversized" apart.
  static std::uint8_t buffer[kHeaderMax + kCells + 1];
  std::FILE* f = std::fopen(tm_path, "rb");
  if (!f) {
    fail(err, "%s: cannot open", tm_path);
    return false;
  }
  std::size_t size = std::fread(buffer, 1, sizeof buffer, f);
  std::fclose(f);
  if (size == sizeof buffer) size = sizeof buffer + 1;   // reported as oversized below
  if (size > sizeof buffer) {
    fail(err, "%s: oversized: more than %zu bytes, a .tm is a short header and %zu cells", tm_path,
         sizeof buffer - 1, kCells);
    return false;
  }
  if (!parseTm(buffer, size, tm_path, err)) return false;

  if (!loadColClasses(col_path, classes_, kMaxClasses, &num_classes_, err)) return false;
  return checkCells(tm_path, col_path, err);
}

bool loadColClasses(const char* col_path, ColorClass* out, int cap, int* count, LoadError& err) {
  // The .col: small text, read into a bounded buffer.
  char text[8192];
  std::FILE* c = std::fopen(col_path, "rb");
  if (!c) {
    fail(err, "%s: cannot open", col_path);
    return false;
  }
  const std::size_t n = std::fread(text, 1, sizeof text, c);
  const bool more = std::fgetc(c) != EOF;
  std::fclose(c);
  if (more) {
    fail(err, "%s: longer than %zu bytes: not a .col file", col_path, sizeof text);
    return false;
  }
  return parseColClasses(text, n, col_path, out, cap, count, err);
}

bool ColorTable::writeTm(const char* path, LoadError& err) const {
  std::FILE* f = std::fopen(path, "wb");
  if (!f) {
    fail(err, "%s: cannot create", path);
    return false;
  }
  static const char kHeader[] = "TMAP\nYUV'8\n16 64 64\n";
  bool ok = std::fwrite(kHeader, 1, sizeof kHeader - 1, f) == sizeof kHeader - 1 &&
            std::fwrite(cells_, 1, kCells, f) == kCells;
  ok = std::fclose(f) == 0 && ok;
  if (!ok) fail(err, "%s: write error", path);
  return ok;
}

bool ColorTable::writeCol(const char* path, LoadError& err) const {
  std::FILE* f = std::fopen(path, "w");
  if (!f) {
    fail(err, "%s: cannot create", path);
    return false;
  }
  bool ok = true;
  for (int i = 0; i < num_classes_; ++i) {
    const ColorClass& c = classes_[i];
    const int d = c.merge_density_q8;
    ok = std::fprintf(f, "%d (%u %u %u) \"%s\" %u %d.%02d\n", i, c.r, c.g, c.b, c.name,
                      c.min_area, d / 256, (d % 256) * 100 / 256) > 0 && ok;
  }
  ok = std::fclose(f) == 0 && ok;
  if (!ok) fail(err, "%s: write error", path);
  return ok;
}

}  // namespace hakobu::vision
