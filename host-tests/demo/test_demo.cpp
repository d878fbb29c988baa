// hakobu demo in the simulator: scoring, summary, plot and frames from a
// log's ground truth; a short closed-loop run writes every output.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/stat.h>
#include <unistd.h>
#include <vector>

#include "control/pilot.h"
#include "tools/replay/image_sequence.h"
#include "tools/simdemo/sim_demo.h"

namespace {

using namespace hakobu;

bool exists(const std::string& p) {
  struct stat st;
  return ::stat(p.c_str(), &st) == 0 && st.st_size > 0;
}

std::string tempDir(const char* tag) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "/tmp/hakobu_test_demo_%s_%d", tag, static_cast<int>(::getpid()));
  return buf;
}

std::string slurp(const std::string& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// A synthetic run: the box (heading 0.3 rad) is pushed along its heading by
// `moved` mm, turning `turn_deg`, after a push stroke starts at t = 2 s.
simdemo::DemoLog syntheticLog(double moved, double turn_deg, bool touch_during_approach) {
  simdemo::DemoLog log;
  log.has_request = true;
  log.request.request_id = 7;
  log.request.goal_x_mm = -350;
  log.request.push_distance_mm = 400;
  const double th = 0.3;
  for (int i = 0; i <= 40; ++i) {
    msg::GroundTruth g{};
    const double t = i * 0.1;
    g.timestamp_us = static_cast<std::uint64_t>(std::llround(t * 1e6));
    const double k = t <= 2.0 ? 0.0 : (t - 2.0) / 2.0;
    g.box_x_mm = static_cast<float>(800 + k * moved * std::cos(th));
    g.box_y_mm = static_cast<float>(100 + k * moved * std::sin(th));
    g.box_theta_rad = static_cast<float>(th + k * turn_deg / 57.29577951308232);
    g.box_length_mm = 200;
    g.box_width_mm = 300;
    g.box_height_mm = 90;
    // The robot sits exactly at the approach goal when the stroke starts.
    const double gx = 800 - 350 * std::cos(th), gy = 100 - 350 * std::sin(th);
    g.robot_x_mm = static_cast<float>(t < 2.0 ? gx * t / 2.0 : gx + k * moved * std::cos(th));
    g.robot_y_mm = static_cast<float>(t < 2.0 ? gy * t / 2.0 : gy + k * moved * std::sin(th));
    g.robot_theta_rad = static_cast<float>(th);
    if (touch_during_approach && (i == 5 || i == 6 || i == 12)) g.flags |= msg::GroundTruth::kBoxTouched;
    log.truth.push_back(g);
  }
  msg::PilotEvent e{};
  e.request_id = 7;
  e.result = msg::PilotEvent::kSuccess;
  e.timestamp_us = 4000000;
  std::snprintf(e.text, sizeof e.text, "pushed");
  log.events.push_back(e);
  return log;
}

simdemo::RunFacts pushAt2s() {
  simdemo::RunFacts f;
  f.phases = {{0.5, static_cast<std::uint8_t>(control::Pilot::Phase::kModel)},
              {1.0, static_cast<std::uint8_t>(control::Pilot::Phase::kApproach)},
              {2.0, static_cast<std::uint8_t>(control::Pilot::Phase::kPush)}};
  return f;
}

TEST(DemoScore, PushWithinToleranceIsMet) {
  const simdemo::DemoLog log = syntheticLog(410, 3, true);
  const simdemo::DemoScore s = simdemo::scoreDemo(log, pushAt2s());
  ASSERT_TRUE(s.approach_done);
  EXPECT_NEAR(s.approach_t_s, 2.0, 1e-9);
  EXPECT_LT(s.approach_err_mm, 1.0);
  EXPECT_LT(s.approach_err_deg, 0.1);
  EXPECT_EQ(s.approach_contacts, 2);   // two separate touches before t = 2 s
  EXPECT_NEAR(s.pushed_mm, 410, 1.0);
  EXPECT_NEAR(s.push_along_mm, 410, 10.0);
  EXPECT_NEAR(s.push_rot_deg, 3, 0.1);
  EXPECT_TRUE(s.push_met);
  ASSERT_TRUE(s.has_event);
  EXPECT_EQ(s.event.request_id, 7u);
  const std::string text = simdemo::demoSummary(log, pushAt2s(), s);
  EXPECT_NE(text.find("push vs request (within 15 % and 10 deg): MET"), std::string::npos) << text;
}

TEST(DemoScore, ShortOrTurnedPushIsNotMet) {
  EXPECT_FALSE(simdemo::scoreDemo(syntheticLog(300, 0, false), pushAt2s()).push_met);   // 25 % short
  EXPECT_FALSE(simdemo::scoreDemo(syntheticLog(400, -14, false), pushAt2s()).push_met); // turned 14 deg
  const simdemo::DemoScore s = simdemo::scoreDemo(syntheticLog(300, 0, false), pushAt2s());
  EXPECT_NE(simdemo::demoSummary(syntheticLog(300, 0, false), pushAt2s(), s).find("NOT MET"), std::string::npos);
}

TEST(DemoScore, NoPhaseRecordMeansNoApproachClaim) {
  const simdemo::DemoLog log = syntheticLog(400, 0, false);
  const simdemo::DemoScore s = simdemo::scoreDemo(log, simdemo::RunFacts());
  EXPECT_FALSE(s.approach_done);
  EXPECT_FALSE(s.push_met);
  EXPECT_NE(simdemo::demoSummary(log, simdemo::RunFacts(), s).find("not known"), std::string::npos);
}

TEST(DemoLog, CorpusLogGivesSummaryPlotAndFrames) {
  std::vector<std::uint8_t> bytes;
  std::string err;
  ASSERT_TRUE(replay::readFile(std::string(HAKOBU_TEST_DATA) + "/sim/demo_2s.hlog", &bytes, &err)) << err;
  simdemo::DemoLog log;
  ASSERT_TRUE(simdemo::readDemoLog(bytes, &log, &err)) << err;
  EXPECT_GT(log.truth.size(), 10u);
  EXPECT_GT(log.camera_frames, 0u);
  EXPECT_FALSE(log.odometry.empty());
  const simdemo::DemoScore s = simdemo::scoreDemo(log, simdemo::RunFacts());
  const std::string text = simdemo::demoSummary(log, simdemo::RunFacts(), s);
  EXPECT_NE(text.find("box (truth): 300 mm left-right x 200 mm front-back"), std::string::npos) << text;
  const std::string dir = tempDir("corpus");
  ASSERT_TRUE(simdemo::drawDemoTrajectory(log, simdemo::RunFacts(), s, dir + "_trajectory.png", &err)) << err;
  EXPECT_TRUE(exists(dir + "_trajectory.png"));
  const int n = simdemo::writeDemoFrames(bytes, log, simdemo::RunFacts(), 3, dir, &err);
  ASSERT_GE(n, 1) << err;
  EXPECT_LE(n, 3);
  EXPECT_TRUE(exists(dir + "/frame_00000.png"));
  if (std::system(("rm -rf '" + dir + "' '" + dir + "_trajectory.png'").c_str()) != 0) ADD_FAILURE() << "cleanup";
}

TEST(DemoLog, LogWithoutTruthIsRejected) {
  std::vector<std::uint8_t> junk(64, 0x5a);
  simdemo::DemoLog log;
  std::string err;
  EXPECT_FALSE(simdemo::readDemoLog(junk, &log, &err));
  EXPECT_NE(err.find("GroundTruth"), std::string::npos);
}

// The closed loop for 3 simulated seconds: every output is written and the
// summary names the world and the times.  Without rendering: OSMesa keeps a
// few hundred bytes to the end of the process, which LeakSanitizer reports
// (the simulator's own tests run unrendered too); the frame writer is
// checked on the corpus log above.
TEST(SimDemo, ShortRunWritesEverything) {
  simdemo::SimDemoOptions o;
  o.out_dir = tempDir("run");
  o.duration_s = 3;
  o.max_frames = 4;
  o.render = false;
  simdemo::SimDemoResult r;
  std::string err;
  ASSERT_TRUE(simdemo::runSimDemo(o, &r, &err)) << err;
  for (const char* f : {"/demo.hlog", "/summary.txt", "/trajectory.png"}) EXPECT_TRUE(exists(o.out_dir + f)) << f;
  EXPECT_EQ(r.frames_written, 0);   // nothing rendered, nothing to replay
  const std::string text = slurp(o.out_dir + "/summary.txt");
  EXPECT_EQ(text, r.summary);
  EXPECT_NE(text.find("world: MuJoCo simulator, scenario demo"), std::string::npos) << text;
  double sim_s = 0, wall_s = 0;
  const std::size_t at = text.find("time: ");
  ASSERT_NE(at, std::string::npos);
  ASSERT_EQ(std::sscanf(text.c_str() + at, "time: %lf s simulated, %lf s wall", &sim_s, &wall_s), 2) << text;
  EXPECT_NEAR(sim_s, 3.0, 0.1);
  EXPECT_GT(r.facts.wall_s, 0.0);   // printed to 0.1 s: a fast run prints 0.0
  EXPECT_NEAR(wall_s, r.facts.wall_s, 0.051);
  EXPECT_FALSE(r.facts.phases.empty());   // the request reached the Pilot
  if (std::system(("rm -rf '" + o.out_dir + "'").c_str()) != 0) ADD_FAILURE() << "cleanup";
}

}  // namespace
