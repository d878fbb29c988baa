// Replay over the simulator's log corpus (host-tests/data/sim).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "tools/replay/image_sequence.h"
#include "tools/replay/replay.h"

using namespace hakobu;
using namespace hakobu::replay;

namespace {

const std::string kCorpus = std::string(HAKOBU_TEST_DATA) + "/sim";

bool haveTable() { return static_cast<bool>(std::ifstream(std::string(HAKOBU_SHARED_DATA) + "/ers7/7general.tm")); }

std::vector<std::uint8_t> load(const std::string& name) {
  std::vector<std::uint8_t> b;
  std::string err;
  EXPECT_TRUE(readFile(kCorpus + "/" + name, &b, &err)) << err;
  return b;
}

std::string replayJson(const std::vector<std::uint8_t>& bytes, TruthStats* stats = nullptr) {
  Replayer rp(bytes, ReplayOptions());
  std::string out;
  rp.run([&](const FrameResult& r) {
    out += frameJson(r, rp) + "\n";
    if (stats) stats->add(r);
  });
  return out;
}

}  // namespace

class ReplayCorpus : public testing::TestWithParam<const char*> {};

TEST_P(ReplayCorpus, SameLogTwiceGivesByteIdenticalJson) {
  if (!haveTable()) GTEST_SKIP() << "no shared colour table";
  auto bytes = load(GetParam());
  std::string a = replayJson(bytes), b = replayJson(bytes);
  EXPECT_GT(a.size(), 100u);
  EXPECT_EQ(a, b);
}

TEST_P(ReplayCorpus, ExportedAndImportedSequenceReplaysIdentically) {
  if (!haveTable()) GTEST_SKIP() << "no shared colour table";
  auto bytes = load(GetParam());
  const std::string dir = testing::TempDir() + "/export_" + GetParam();
  std::string err;
  int n = exportImageDir(bytes, GetParam(), dir, &err);
  ASSERT_GT(n, 0) << err;
  std::vector<std::uint8_t> imported;
  ASSERT_TRUE(importImageDir(dir, &imported, &err)) << err;
  EXPECT_EQ(replayJson(bytes), replayJson(imported));
}

TEST_P(ReplayCorpus, VisionSeesTheTapeAndTheTruthIsCompared) {
  if (!haveTable()) GTEST_SKIP() << "no shared colour table";
  auto bytes = load(GetParam());
  TruthStats stats;
  std::string json = replayJson(bytes, &stats);
  EXPECT_NE(json.find("\"color\":\"pink\""), std::string::npos);
  EXPECT_NE(json.find("\"color\":\"blue\""), std::string::npos);
  EXPECT_GT(stats.frames, 10u);
  EXPECT_GT(stats.box_visible, 0u);
  std::string report = stats.report();
  EXPECT_NE(report.find("frames"), std::string::npos);
}

// Every frame with a model says what view planning is doing: the point it
// looks at and the head angles sent, or why it stopped.
TEST_P(ReplayCorpus, JsonShowsViewPlanning) {
  if (!haveTable()) GTEST_SKIP() << "no shared colour table";
  const std::string json = replayJson(load(GetParam()));
  std::size_t frames = 0, with_target = 0, with_view = 0, looking = 0;
  for (std::size_t at = 0, nl; at < json.size(); at = nl + 1) {
    nl = json.find('\n', at);
    if (nl == std::string::npos) nl = json.size();
    const std::string line = json.substr(at, nl - at);
    ++frames;
    if (line.find("\"target\":null") != std::string::npos) continue;
    ++with_target;
    const std::size_t v = line.find("\"view\":{\"status\":\"");
    if (v == std::string::npos) continue;
    ++with_view;
    const std::string looking_key = "\"view\":{\"status\":\"looking\"";
    if (line.compare(v, looking_key.size(), looking_key) == 0) {
      ++looking;
      EXPECT_NE(line.find("\"point\":\"", v), std::string::npos) << line;
      EXPECT_NE(line.find("\"head_rad\":[", v), std::string::npos) << line;
    }
    EXPECT_NE(line.find("\"unseeable\":{", v), std::string::npos) << line;
  }
  EXPECT_GT(with_target, 0u) << frames << " frames";
  EXPECT_EQ(with_view, with_target);
  EXPECT_GT(looking, 0u) << "the replay's view planning never looked";
}

INSTANTIATE_TEST_SUITE_P(Sim, ReplayCorpus, testing::Values("demo_2s.hlog", "goto_front_2s.hlog"));

TEST(ImageSequence, BadIndexLinesAreReportedWithFileAndLine) {
  const std::string dir = testing::TempDir() + "/bad_seq";
  std::string mk = "mkdir -p " + dir;
  ASSERT_EQ(std::system(mk.c_str()), 0);
  {
    std::ofstream idx(dir + "/index.txt");
    idx << "# comment\nframe.png\t33.4\t-0.3\tnot-a-number\t0\n";
  }
  std::vector<std::uint8_t> bytes;
  std::string err;
  EXPECT_FALSE(importImageDir(dir, &bytes, &err));
  EXPECT_NE(err.find("index.txt:2"), std::string::npos) << err;
  EXPECT_NE(err.find("field 4"), std::string::npos) << err;
  {
    std::ofstream idx(dir + "/index.txt");
    idx << "frame.png\t33.4\t-3.0\t0\t0\n";
  }
  EXPECT_FALSE(importImageDir(dir, &bytes, &err));
  EXPECT_NE(err.find("head_tilt"), std::string::npos) << err;
  EXPECT_FALSE(importImageDir(dir + "/missing", &bytes, &err));
}

TEST(ReplayGeometry, BodyFrameTransform) {
  msg::TargetModel t{};
  t.x_mm = 1000;
  t.y_mm = 500;
  t.orientation_rad = 1.0f;
  BodyTarget b = toBody(t, 1000, 0, 3.14159265358979 / 2);
  EXPECT_NEAR(b.x_mm, 500, 1e-3);   // straight ahead after turning left
  EXPECT_NEAR(b.y_mm, 0, 1e-3);
  EXPECT_NEAR(b.orientation_rad, 1.0 - 3.14159265358979 / 2, 1e-6);
}
