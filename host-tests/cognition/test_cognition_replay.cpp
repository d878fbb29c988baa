// Replay of the simulator log corpus (host-tests/data/sim/*.hlog) through
// Vision and Cognition, scored against the logged ground truth: the box's
// length, width and orientation, and never a confidently wrong orientation.
// Ground truth names: GroundTruth.box_width_mm is the box's extent along its
// own y (our length), box_length_mm along its heading (our width).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <dirent.h>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "tools/replay/replay.h"

using namespace hakobu;

namespace {

constexpr double kPi = 3.14159265358979323846;

std::vector<std::string> corpus() {
  std::vector<std::string> logs;
  const std::string dir = HAKOBU_TEST_DATA "/sim";
  if (DIR* d = opendir(dir.c_str())) {
    while (dirent* e = readdir(d)) {
      const std::string n = e->d_name;
      if (n.size() > 5 && n.substr(n.size() - 5) == ".hlog") logs.push_back(dir + "/" + n);
    }
    closedir(d);
  }
  std::sort(logs.begin(), logs.end());
  return logs;
}

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

struct Score {
  std::vector<double> length, width, angle;
  int frames = 0, models = 0, resolved = 0, wrong = 0;
};

// Scores every frame with a model: the model in the body frame through
// odometry against the truth through the true pose.
void scoreLog(const std::string& path, Score* s) {
  std::ifstream in(path, std::ios::binary);
  const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_FALSE(bytes.empty()) << path;
  replay::Replayer rp(bytes, replay::ReplayOptions{});
  rp.run([&](const replay::FrameResult& r) {
    ++s->frames;
    if (!r.has_target || !r.has_truth || !r.target.present) return;
    ++s->models;
    const msg::GroundTruth& g = r.truth;
    const replay::BodyTarget m = replay::toBody(r.target, r.odometry.x_mm, r.odometry.y_mm, r.odometry.theta_rad);
    const double truth_heading = g.box_theta_rad - g.robot_theta_rad;
    const double da = std::fabs(std::remainder(m.orientation_rad - truth_heading, 2 * kPi));
    if (r.target.resolved) {
      ++s->resolved;
      s->angle.push_back(da * 180 / kPi);
      if (da > kPi / 2) ++s->wrong;
    }
    if (r.target.measured & msg::TargetModel::kLengthMeasured) {
      s->length.push_back(std::fabs(r.target.length_mm - g.box_width_mm));
    }
    if (r.target.measured & msg::TargetModel::kWidthMeasured) {
      s->width.push_back(std::fabs(r.target.width_mm - g.box_length_mm));
    }
  });
}

}  // namespace

TEST(CognitionReplay, SimulatorCorpusMatchesTheTruth) {
  const std::vector<std::string> logs = corpus();
  if (logs.empty()) GTEST_SKIP() << "no simulator logs in " HAKOBU_TEST_DATA "/sim";
  Score s;
  for (const std::string& log : logs) scoreLog(log, &s);
  std::printf("replay of %zu logs: %d frames, %d with a model, %d resolved, %d confidently wrong\n",
              logs.size(), s.frames, s.models, s.resolved, s.wrong);
  std::printf("  median errors: length %.2f mm (%zu), width %.2f mm (%zu), orientation %.3f deg (%zu)\n",
              median(s.length), s.length.size(), median(s.width), s.width.size(), median(s.angle),
              s.angle.size());
  if (const char* out = std::getenv("HAKOBU_COGNITION_REPLAY_JSON")) {   // for make bench
    if (FILE* f = std::fopen(out, "w")) {
      std::fprintf(f,
                   "{\"logs\":%zu,\"frames\":%d,\"with_model\":%d,\"resolved\":%d,\"confidently_wrong\":%d,"
                   "\"length_mm_median\":%.3f,\"width_mm_median\":%.3f,\"orientation_deg_median\":%.4f}\n",
                   logs.size(), s.frames, s.models, s.resolved, s.wrong, median(s.length), median(s.width),
                   median(s.angle));
      std::fclose(f);
    }
  }
  EXPECT_EQ(s.wrong, 0);
  ASSERT_GT(s.models, 0);
  if (!s.length.empty()) {
    EXPECT_LE(median(s.length), 5.0);
  }
  if (!s.width.empty()) {
    EXPECT_LE(median(s.width), 5.0);
  }
  if (!s.angle.empty()) {
    EXPECT_LE(median(s.angle), 2.0);
  }
}
