#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "hal/config/object_cfg.h"

using namespace hakobu::config;

namespace {
struct Parsed {
  std::unique_ptr<ObjectCfg> cfg = std::make_unique<ObjectCfg>();
  Errors errors;
  bool ok = false;
  std::string error(std::size_t i) const {
    char buf[512];
    return errors.format(i, buf, sizeof buf);
  }
};
Parsed parse(const std::string& text) {
  Parsed p;
  p.ok = parseObjectCfg(text.data(), text.size(), "OBJECT.CFG", p.cfg.get(), &p.errors);
  return p;
}
}  // namespace

TEST(ObjectCfg, TheStickFileListsTheFourObjects) {
  auto cfg = std::make_unique<ObjectCfg>();
  Errors errors;
  char buf[512];
  ASSERT_TRUE(loadObjectCfg(HAKOBU_SOURCE_DIR "/MS/OPEN-R/MW/CONF/OBJECT.CFG", cfg.get(), &errors))
      << errors.format(0, buf, sizeof buf);
  ASSERT_EQ(cfg->count, 4u);
  const char* expected[4] = {"VISION", "COGNIT", "LOCOMO", "CONSOLE"};
  for (int i = 0; i < 4; ++i) {
    EXPECT_STREQ(cfg->objects[i].base, expected[i]);
    EXPECT_EQ(std::string(cfg->objects[i].path), std::string("/MS/OPEN-R/MW/OBJS/") + expected[i] + ".BIN");
    EXPECT_EQ(cfg->objects[i].line, static_cast<std::uint32_t>(i + 1));
  }
}

TEST(ObjectCfg, CommentsBlankLinesAndCrlf) {
  Parsed p = parse("# objects\r\n\r\n/MS/OPEN-R/MW/OBJS/A_B-1.BIN # the first\r\n");
  ASSERT_TRUE(p.ok) << p.error(0);
  ASSERT_EQ(p.cfg->count, 1u);
  EXPECT_STREQ(p.cfg->objects[0].base, "A_B-1");
  EXPECT_EQ(p.cfg->objects[0].line, 3u);
}

struct BadLine {
  const char* line;
  const char* message_part;
};
// Readable test parameters (gtest prints unknown structs as raw bytes).
static void PrintTo(const BadLine& c, std::ostream* os) { *os << ::testing::PrintToString(c.line); }
class ObjectCfgBadLine : public ::testing::TestWithParam<BadLine> {};

TEST_P(ObjectCfgBadLine, IsReportedWithItsLine) {
  Parsed p = parse(std::string("/MS/OPEN-R/MW/OBJS/VISION.BIN\n") + GetParam().line + "\n/MS/X/Y.BIN\n");
  EXPECT_FALSE(p.ok);
  ASSERT_EQ(p.errors.total(), 1u);
  EXPECT_EQ(p.error(0).rfind("OBJECT.CFG:2: ", 0), 0u) << p.error(0);
  EXPECT_NE(p.error(0).find(GetParam().message_part), std::string::npos) << p.error(0);
  EXPECT_EQ(p.cfg->count, 2u);
}

INSTANTIATE_TEST_SUITE_P(
    Table, ObjectCfgBadLine,
    ::testing::Values(BadLine{"OPEN-R/MW/OBJS/VISION.BIN", "starting with /MS/"},
                      BadLine{"/MS/OPEN-R/MW/OBJS/vision.bin", "NAME.BIN"},
                      BadLine{"/MS/OPEN-R/MW/OBJS/VISION.ELF", "NAME.BIN"},
                      BadLine{"/MS/OPEN-R/MW/OBJS/TOOLONGNAME.BIN", "FAT 8.3"},
                      BadLine{"/MS/OPEN-R//VISION.BIN", "FAT 8.3"},
                      BadLine{"/MS/open-r/VISION.BIN", "FAT 8.3"},
                      BadLine{"/MS/OPEN-R/MW/OBJS/.BIN", "NAME.BIN"},
                      BadLine{"/MS/A.BIN /MS/B.BIN", "one path per line"},
                      BadLine{"/MS/OPEN-R/MW/OBJS/VISION.BIN", "already listed on line 1"}));
