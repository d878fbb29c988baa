// Colour table loaders: the real files, and every malformed-file case with
// the error text it must give.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "vision/color_table.h"

using hakobu::vision::ColorTable;
using hakobu::vision::LoadError;

namespace {

std::vector<std::uint8_t> tmBytes(const char* header, std::size_t cells, std::uint8_t fill = 0) {
  std::vector<std::uint8_t> b(header, header + std::strlen(header));
  b.insert(b.end(), cells, fill);
  return b;
}

std::string tmpPath(const char* name) {
  return std::string("/tmp/hakobu_vision_") + name;
}

void writeFile(const std::string& path, const void* data, std::size_t n) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  ASSERT_NE(f, nullptr);
  ASSERT_EQ(std::fwrite(data, 1, n, f), n);
  std::fclose(f);
}

const char kCol[] =
    "0 (128 128 128) \"unclassified\" 8 1.00\n"
    "1 (167 152 116) \"unsaturated\" 8 0.75\n"
    "2 (235 99 163) \"pink\" 12 0.5\n";

bool contains(const LoadError& e, const char* s) { return std::strstr(e.text, s) != nullptr; }

}  // namespace

TEST(ColorTable, ParsesTmAndIndexesYuvPrime) {
  auto b = tmBytes("TMAP\nYUV'8\n16 64 64\n", ColorTable::kCells);
  const std::size_t h = b.size() - ColorTable::kCells;
  b[h + ColorTable::cellOf(200, 40, 180)] = 2;
  static ColorTable t;
  LoadError e;
  ASSERT_TRUE(t.parseTm(b.data(), b.size(), "a.tm", e)) << e.text;
  EXPECT_EQ(t.lookup(200, 40, 180), 2);
  EXPECT_EQ(t.lookup(207, 43, 183), 2);   // same cell
  EXPECT_EQ(t.lookup(200, 180, 40), 0);
  EXPECT_EQ(ColorTable::cellOf(0xFF, 0xFF, 0xFF), 0xFFFFu);
  EXPECT_EQ(ColorTable::cellOf(0x10, 0, 0), 0x1000u);
  EXPECT_EQ(ColorTable::cellOf(0, 4, 0), 0x40u);
  EXPECT_EQ(ColorTable::cellOf(0, 0, 4), 0x1u);
}

TEST(ColorTable, Yuv8HeaderSwapsUAndV) {
  // In a YUV8 file the index is (Y, V, U): the cell written at (Y, a, b)
  // classifies U = b, V = a.
  auto b = tmBytes("TMAP\nYUV8\n16 64 64\n", ColorTable::kCells);
  const std::size_t h = b.size() - ColorTable::kCells;
  b[h + ((200u >> 4) << 12 | (180u >> 2) << 6 | (40u >> 2))] = 1;   // Y=200, V=180, U=40
  static ColorTable t;
  LoadError e;
  ASSERT_TRUE(t.parseTm(b.data(), b.size(), "b.tm", e)) << e.text;
  EXPECT_EQ(t.lookup(200, 40, 180), 1);
  EXPECT_EQ(t.lookup(200, 180, 40), 0);
}

TEST(ColorTable, TmErrorsNameFileAndFault) {
  struct Case {
    const char* header;
    std::size_t cells;
    const char* want;
  } cases[] = {
      {"TMAX\nYUV'8\n16 64 64\n", ColorTable::kCells, "first line must be \"TMAP\""},
      {"TMAP\nRGB8\n16 64 64\n", ColorTable::kCells, "colour space \"RGB8\""},
      {"TMAP\nYUV'8\n16 32 64\n", ColorTable::kCells, "table size \"16 32 64\""},
      {"TMAP\nYUV'8\n16 64 64 2\n", ColorTable::kCells, "table size"},
      {"TMAP\nYUV'8\n16 64 64\n", ColorTable::kCells - 1, "truncated table data: 65535 bytes"},
      {"TMAP\nYUV'8\n16 64 64\n", ColorTable::kCells + 7, "oversized table data: 65543 bytes"},
      {"TMAP\nYUV'8\n", 0, "header line 3"},
      {"", 0, "first line must be"},
  };
  for (const Case& c : cases) {
    auto b = tmBytes(c.header, c.cells);
    static ColorTable t;
    LoadError e;
    EXPECT_FALSE(t.parseTm(b.data(), b.size(), "bad.tm", e)) << c.header;
    EXPECT_TRUE(contains(e, "bad.tm: ")) << e.text;
    EXPECT_TRUE(contains(e, c.want)) << "got: " << e.text << "\nwant: " << c.want;
  }
}

TEST(ColorTable, ParsesCol) {
  static ColorTable t;
  LoadError e;
  ASSERT_TRUE(t.parseCol(kCol, sizeof kCol - 1, "a.col", e)) << e.text;
  ASSERT_EQ(t.numClasses(), 3);
  EXPECT_STREQ(t.colorClass(2).name, "pink");
  EXPECT_EQ(t.colorClass(2).r, 235);
  EXPECT_EQ(t.colorClass(2).g, 99);
  EXPECT_EQ(t.colorClass(2).b, 163);
  EXPECT_EQ(t.colorClass(2).min_area, 12u);
  EXPECT_EQ(t.colorClass(2).merge_density_q8, 128);
  EXPECT_EQ(t.colorClass(1).merge_density_q8, 192);
  EXPECT_EQ(t.findClass("unsaturated"), 1);
  EXPECT_EQ(t.findClass("mauve"), -1);
}

TEST(ColorTable, ColErrorsNameLineAndField) {
  struct Case {
    const char* text;
    const char* want;
  } cases[] = {
      {"x (1 2 3) \"a\" 8 1.0\n", "bad.col:1: field 1 (class index) is not a number"},
      {"0 (1 2 3) \"a\" 8 1.0\n2 (1 2 3) \"b\" 8 1.0\n", "bad.col:2: class index 2 out of order: expected 1"},
      {"0 1 2 3) \"a\" 8 1.0\n", "bad.col:1: field 2 (colour) must start with '('"},
      {"0 (1 256 3) \"a\" 8 1.0\n", "bad.col:1: field 2 (colour): green is not a number 0-255"},
      {"0 (1 2 3 \"a\" 8 1.0\n", "bad.col:1: field 2 (colour) must end with ')'"},
      {"0 (1 2 3) a 8 1.0\n", "bad.col:1: field 3 (name) must be in double quotes"},
      {"0 (1 2 3) \"abc 8 1.0\n", "bad.col:1: field 3 (name): closing quote missing"},
      {"0 (1 2 3) \"a\" x 1.0\n", "bad.col:1: field 4 (minArea) is not a number"},
      {"0 (1 2 3) \"a\" 8\n", "bad.col:1: field 5 (mergeDensity) is not a number"},
      {"0 (1 2 3) \"a\" 8 1.0 extra\n", "bad.col:1: unexpected text after field 5"},
      {"\n# only a comment\n", "bad.col: no colour classes"},
  };
  for (const Case& c : cases) {
    static ColorTable t;
    LoadError e;
    EXPECT_FALSE(t.parseCol(c.text, std::strlen(c.text), "bad.col", e)) << c.text;
    EXPECT_TRUE(contains(e, c.want)) << "got: " << e.text << "\nwant: " << c.want;
  }
}

TEST(ColorTable, ClassBeyondColListIsAnError) {
  auto b = tmBytes("TMAP\nYUV'8\n16 64 64\n", ColorTable::kCells);
  b[b.size() - ColorTable::kCells + ColorTable::cellOf(64, 128, 200)] = 5;
  const std::string tm = tmpPath("beyond.tm"), col = tmpPath("beyond.col");
  writeFile(tm, b.data(), b.size());
  writeFile(col, kCol, sizeof kCol - 1);
  static ColorTable t;
  LoadError e;
  EXPECT_FALSE(t.load(tm.c_str(), col.c_str(), e));
  EXPECT_TRUE(contains(e, "beyond.tm: cell 18482 (Y 64-79, U 128-131, V 200-203) holds class 5"))
      << e.text;
  EXPECT_TRUE(contains(e, "beyond.col lists only 3 classes (0-2)")) << e.text;
  std::remove(tm.c_str());
  std::remove(col.c_str());
}

TEST(ColorTable, FileErrors) {
  static ColorTable t;
  LoadError e;
  EXPECT_FALSE(t.load("/nonexistent/x.tm", "/nonexistent/x.col", e));
  EXPECT_TRUE(contains(e, "/nonexistent/x.tm: cannot open")) << e.text;

  auto big = tmBytes("TMAP\nYUV'8\n16 64 64\n", ColorTable::kCells + 200);
  const std::string tm = tmpPath("big.tm"), col = tmpPath("ok.col");
  writeFile(tm, big.data(), big.size());
  writeFile(col, kCol, sizeof kCol - 1);
  LoadError e2;
  EXPECT_FALSE(t.load(tm.c_str(), col.c_str(), e2));
  EXPECT_TRUE(contains(e2, "big.tm: oversized")) << e2.text;

  auto ok = tmBytes("TMAP\nYUV'8\n16 64 64\n", ColorTable::kCells, 1);
  writeFile(tm, ok.data(), ok.size());
  LoadError e3;
  EXPECT_FALSE(t.load(tm.c_str(), "/nonexistent/y.col", e3));
  EXPECT_TRUE(contains(e3, "/nonexistent/y.col: cannot open")) << e3.text;
  LoadError e4;
  EXPECT_TRUE(t.load(tm.c_str(), col.c_str(), e4)) << e4.text;
  EXPECT_EQ(t.lookup(1, 2, 3), 1);
  std::remove(tm.c_str());
  std::remove(col.c_str());
}

TEST(ColorTable, WriteReadRoundTrip) {
  static ColorTable a, b;
  LoadError e;
  ASSERT_TRUE(a.parseCol(kCol, sizeof kCol - 1, "a.col", e));
  for (std::size_t i = 0; i < ColorTable::kCells; ++i) a.cells()[i] = static_cast<std::uint8_t>(i % 3);
  const std::string tm = tmpPath("rt.tm"), col = tmpPath("rt.col");
  ASSERT_TRUE(a.writeTm(tm.c_str(), e)) << e.text;
  ASSERT_TRUE(a.writeCol(col.c_str(), e)) << e.text;
  ASSERT_TRUE(b.load(tm.c_str(), col.c_str(), e)) << e.text;
  EXPECT_EQ(std::memcmp(a.cells(), b.cells(), ColorTable::kCells), 0);
  ASSERT_EQ(b.numClasses(), 3);
  EXPECT_STREQ(b.colorClass(2).name, "pink");
  EXPECT_EQ(b.colorClass(2).merge_density_q8, 128);
  std::remove(tm.c_str());
  std::remove(col.c_str());
}

TEST(ColorTable, RealTekkotsuFiles) {
  const std::string dir = std::string(HAKOBU_SHARED_DATA) + "/ers7/";
  std::FILE* f = std::fopen((dir + "7general.tm").c_str(), "rb");
  if (!f) GTEST_SKIP() << "no real colour table at " << dir;
  std::fclose(f);
  static ColorTable t;
  LoadError e;
  ASSERT_TRUE(t.load((dir + "7general.tm").c_str(), (dir + "default.col").c_str(), e)) << e.text;
  EXPECT_EQ(t.numClasses(), 7);
  EXPECT_EQ(t.findClass("pink"), 5);
  EXPECT_EQ(t.findClass("green"), 2);
  int used[ColorTable::kMaxClasses] = {};
  for (std::size_t i = 0; i < ColorTable::kCells; ++i) ++used[t.cells()[i]];
  for (int c = 0; c < 7; ++c) EXPECT_GT(used[c], 0) << "class " << c << " has no cells";
}
