#include <gtest/gtest.h>

#include <cstring>
#include <memory>
#include <string>

#include "hal/config/connect_cfg.h"

using namespace hakobu::config;

namespace {

struct Parsed {
  std::unique_ptr<ConnectCfg> cfg = std::make_unique<ConnectCfg>();
  std::unique_ptr<Errors> errors = std::make_unique<Errors>();
  bool ok = false;
  std::string error(std::size_t i) const {
    char buf[512];
    return errors->format(i, buf, sizeof buf);
  }
};

Parsed parse(const std::string& text) {
  Parsed p;
  p.ok = parseConnectCfg(text.data(), text.size(), "CONNECT.CFG", p.cfg.get(), p.errors.get());
  return p;
}

}  // namespace

TEST(ConnectCfg, ParsesConnectionsCommentsAndBlankLines) {
  Parsed p = parse(
      "# header comment\n"
      "\n"
      "A.Out.LineSet.S   B.In.LineSet.O   # trailing\r\n"
      "   \t\n"
      "B.Cmd.HeadCommand.S\tA.Cmd.HeadCommand.O");   // no final newline
  ASSERT_TRUE(p.ok) << p.error(0);
  ASSERT_EQ(p.cfg->count, 2u);
  const Connection& c = p.cfg->connections[0];
  EXPECT_STREQ(c.subject.object, "A");
  EXPECT_STREQ(c.subject.port, "Out");
  EXPECT_STREQ(c.subject.data, "LineSet");
  EXPECT_EQ(c.subject.direction, PortRef::kSubject);
  EXPECT_STREQ(c.observer.object, "B");
  EXPECT_STREQ(c.observer.port, "In");
  EXPECT_EQ(c.observer.direction, PortRef::kObserver);
  EXPECT_EQ(c.line, 3u);
  EXPECT_EQ(p.cfg->connections[1].line, 5u);
  EXPECT_STREQ(p.cfg->connections[1].observer.data, "HeadCommand");
}

TEST(ConnectCfg, TypeMismatchIsRefusedWithFileAndLine) {
  Parsed p = parse("A.Out.LineSet.S B.In.LineSet.O\nA.Out.LineSet.S C.In.TargetModel.O\n");
  EXPECT_FALSE(p.ok);
  ASSERT_EQ(p.errors->total(), 1u);
  EXPECT_EQ(p.error(0), "CONNECT.CFG:2: type mismatch: subject sends LineSet, observer expects TargetModel");
  EXPECT_EQ(p.cfg->count, 1u);   // the good line is kept
}

// Each bad line gives one error naming its line; parsing goes on.
struct BadLine {
  const char* line;
  const char* message_part;
};
// Readable test parameters (gtest prints unknown structs as raw bytes).
static void PrintTo(const BadLine& c, std::ostream* os) { *os << ::testing::PrintToString(c.line); }

class ConnectCfgBadLine : public ::testing::TestWithParam<BadLine> {};

TEST_P(ConnectCfgBadLine, IsReportedAndParsingGoesOn) {
  const BadLine& b = GetParam();
  std::string text = std::string("A.Out.LineSet.S B.In.LineSet.O\n") + b.line +
                     "\nC.Out.Odometry.S D.In.Odometry.O\n";
  Parsed p = parse(text);
  EXPECT_FALSE(p.ok);
  ASSERT_EQ(p.errors->total(), 1u) << p.error(0) << " / " << p.error(1);
  EXPECT_EQ((*p.errors)[0].line, 2u);
  EXPECT_STREQ((*p.errors)[0].file, "CONNECT.CFG");
  EXPECT_NE(p.error(0).find(b.message_part), std::string::npos) << p.error(0);
  EXPECT_EQ(p.cfg->count, 2u);
}

INSTANTIATE_TEST_SUITE_P(
    Table, ConnectCfgBadLine,
    ::testing::Values(
        BadLine{"A.Out.LineSet.S", "found only"},
        BadLine{"A.Out.LineSet.S B.In.LineSet.O extra", "unexpected 'extra'"},
        BadLine{"A.Out.LineSet B.In.LineSet.O", "4 dot-separated parts"},
        BadLine{"A.Out.LineSet.S.X B.In.LineSet.O", "4 dot-separated parts"},
        BadLine{"A.Out.LineSet.S B.In.LineSet.X", "must end in .S (subject) or .O"},
        BadLine{"A.Out.LineSet.O B.In.LineSet.O", "must be a subject"},
        BadLine{"A.Out.LineSet.S B.In.LineSet.S", "must be an observer"},
        BadLine{"A..LineSet.S B.In.LineSet.O", "port name '' is not an identifier"},
        BadLine{"A.Out.Line-Set.S B.In.Line-Set.O", "data name 'Line-Set'"},
        BadLine{"A.Out.LineSet.S B.In.LineSet.O", "duplicate of the connection on line 1"},
        BadLine{"A.Out.LineSet.S B.In.LineSet.O\x01", "invalid byte 0x01"},
        BadLine{"A.OutOutOutOutOutOutOutOutOutOutOut1.LineSet.S B.In.LineSet.O", "longer than 31"}));

TEST(ConnectCfg, CollectsEveryError) {
  Parsed p = parse("bad\nA.B.C.S D.E.F.O\nworse\nA.B.C.S D.E.C.O extra\n");
  EXPECT_FALSE(p.ok);
  ASSERT_EQ(p.errors->total(), 4u);
  EXPECT_EQ((*p.errors)[0].line, 1u);
  EXPECT_EQ((*p.errors)[1].line, 2u);   // C vs F
  EXPECT_EQ((*p.errors)[2].line, 3u);
  EXPECT_EQ((*p.errors)[3].line, 4u);
  EXPECT_EQ(p.cfg->count, 0u);
}

TEST(ConnectCfg, ErrorListIsBoundedButCountsEverything) {
  std::string text;
  for (int i = 0; i < 100; ++i) text += "nonsense\n";
  Parsed p = parse(text);
  EXPECT_EQ(p.errors->count(), Errors::kMaxErrors);
  EXPECT_EQ(p.errors->total(), 100u);
  EXPECT_EQ((*p.errors)[Errors::kMaxErrors - 1].line, Errors::kMaxErrors);
}

TEST(ConnectCfg, TheStickFileParses) {
  auto cfg = std::make_unique<ConnectCfg>();
  Errors errors;
  bool ok = loadConnectCfg(HAKOBU_SOURCE_DIR "/MS/OPEN-R/MW/CONF/CONNECT.CFG", cfg.get(), &errors);
  char buf[512];
  ASSERT_TRUE(ok) << errors.format(0, buf, sizeof buf);
  EXPECT_EQ(cfg->count, 13u);
  EXPECT_STREQ(cfg->connections[0].subject.object, "OVirtualRobotComm");
  EXPECT_STREQ(cfg->connections[0].observer.data, "OFbkImageVectorData");
}

TEST(ConnectCfg, MissingFileIsReportedWithItsName) {
  auto cfg = std::make_unique<ConnectCfg>();
  Errors errors;
  EXPECT_FALSE(loadConnectCfg("/nonexistent/CONNECT.CFG", cfg.get(), &errors));
  char buf[512];
  EXPECT_EQ(std::string(errors.format(0, buf, sizeof buf)).rfind("/nonexistent/CONNECT.CFG:0: cannot open", 0), 0u)
      << buf;
}

TEST(ConnectCfg, AnyBytesAreSafe) {
  // Every single-byte value in every position of a short line.
  std::string base = "A.Out.LineSet.S B.In.LineSet.O\n";
  for (std::size_t pos = 0; pos < base.size(); ++pos) {
    for (int v = 0; v < 256; ++v) {
      std::string t = base;
      t[pos] = static_cast<char>(v);
      Parsed p = parse(t);
      EXPECT_EQ(p.ok, p.errors->empty());
      EXPECT_LE(p.cfg->count, 1u);
    }
  }
}

TEST(ConnectCfg, ADirectoryIsReportedNotParsed) {
  auto cfg = std::make_unique<ConnectCfg>();
  Errors errors;
  EXPECT_FALSE(loadConnectCfg(HAKOBU_SOURCE_DIR "/MS", cfg.get(), &errors));
  ASSERT_EQ(errors.total(), 1u);
  EXPECT_EQ(errors[0].line, 0u);
  EXPECT_EQ(cfg->count, 0u);
}
