// Colour tables as the AIBO world knows them: CMVision/Tekkotsu threshold
// maps (.tm) and colour class lists (.col).
//
// A .tm file is the ASCII header "TMAP\nYUV'8\n16 64 64\n" (or "YUV8": U and
// V swapped in the index) followed by 16*64*64 = 65,536 bytes, one class
// index per cell.  hakobu always stores the table in the YUV'8 order:
//     cell = ((Y >> 4) << 12) | ((U >> 2) << 6) | (V >> 2),   U = Cb, V = Cr.
// A .col file has one line per class, in index order from 0:
//     index (R G B) "name" minArea mergeDensity
// Class 0 is "unclassified" (background: it gets no runs or regions).
//
// Loading never allocates: the table is a plain value the caller owns.
// Errors come back as text naming the file, the line or cell, and the field.
#pragma once

#include <cstddef>
#include <cstdint>

namespace hakobu::vision {

struct ColorClass {
  std::uint8_t r, g, b;          // display colour (0-255)
  char name[32];                 // class name, e.g. "pink"
  std::uint32_t min_area;        // smallest region worth reporting (px)
  std::int32_t merge_density_q8; // CMVision merge density (1/256)
};

// Error text for a failed load; empty when nothing failed.
struct LoadError {
  char text[256] = {};
  bool failed() const { return text[0] != '\0'; }
};

// The class list of a .col alone (what needs the names, not the cells: the
// cognition object binds the target's colour names with it).  Parses into
// out[0..*count), at most cap classes; *count is set only on success.
bool parseColClasses(const char* text, std::size_t size, const char* file, ColorClass* out, int cap, int* count,
                     LoadError& err);
bool loadColClasses(const char* col_path, ColorClass* out, int cap, int* count, LoadError& err);

class ColorTable {
 public:
  static constexpr int kYBits = 4, kUBits = 6, kVBits = 6;
  static constexpr std::size_t kCells = std::size_t{1} << (kYBits + kUBits + kVBits);  // 65,536
  static constexpr int kMaxClasses = 32;
  static constexpr std::size_t kHeaderMax = 64;

  static constexpr std::uint32_t cellOf(std::uint8_t y, std::uint8_t u, std::uint8_t v) {
    return (std::uint32_t(y >> 4) << 12) | (std::uint32_t(u >> 2) << 6) | std::uint32_t(v >> 2);
  }
  std::uint8_t lookup(std::uint8_t y, std::uint8_t u, std::uint8_t v) const { return cells_[cellOf(y, u, v)]; }

  const std::uint8_t* cells() const { return cells_; }
  std::uint8_t* cells() { return cells_; }

  int numClasses() const { return num_classes_; }
  const ColorClass& colorClass(int i) const { return classes_[i]; }
  // Index of the class with this name, -1 when there is none.
  int findClass(const char* name) const;
  // Replaces the class list (used by calibration); false when n is out of range.
  bool setClasses(const ColorClass* classes, int n);

  // Parses a .tm image of `size` bytes; `file` names it in errors.
  bool parseTm(const std::uint8_t* data, std::size_t size, const char* file, LoadError& err);
  // Parses .col text; `file` names it in errors.
  bool parseCol(const char* text, std::size_t size, const char* file, LoadError& err);
  // Every cell must name a class of the .col list.
  bool checkCells(const char* tm_file, const char* col_file, LoadError& err) const;

  // Reads both files (stdio) and checks them against each other; when
  // anything fails the table is left as it was.
  bool load(const char* tm_path, const char* col_path, LoadError& err);

  // Writes the table in YUV'8 order; the .col list.  False on an I/O error.
  bool writeTm(const char* path, LoadError& err) const;
  bool writeCol(const char* path, LoadError& err) const;

 private:
  bool loadFiles(const char* tm_path, const char* col_path, LoadError& err);   // in place
  std::uint8_t cells_[kCells] = {};
  ColorClass classes_[kMaxClasses] = {};
  int num_classes_ = 0;
};

}  // namespace hakobu::vision
