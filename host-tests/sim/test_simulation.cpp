// The simulated run: timing like the robot, the body following the walk,
// the log, determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <vector>

#include "firmware/locomotion/LocomotionObject.h"
#include "firmware/log/reader.h"
#include "host-tests/sim/planner_standin.h"
#include "tools/sim/simulation.h"

using namespace hakobu;
using namespace hakobu::sim;

namespace {

const std::string kConnect = std::string(HAKOBU_SOURCE_DIR) + "/MS/OPEN-R/MW/CONF/CONNECT.CFG";

using simtest::Planner;

Scenario quiet() {
  Scenario s = parseScenario(R"({"name": "t", "box": {"x_mm": 900}})", "test");
  return s;
}

std::vector<std::uint8_t> readAll(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  return std::vector<std::uint8_t>(std::istreambuf_iterator<char>(in), {});
}

}  // namespace

TEST(Simulation, DeliversFramesWithTheRobotsTiming) {
  Scenario s = quiet();
  SimOptions o;
  o.render = false;
  o.log_path = testing::TempDir() + "/timing.hlog";
  Simulation sim(s, o);
  sim.wire(kConnect);
  sim.start();
  sim.advance(2.0);
  sim.finish();
  EXPECT_EQ(sim.stats().motion_frames, 251u);            // 0, 8, ..., 2000 ms
  EXPECT_EQ(sim.stats().sensor_frames, 62u);             // every 32 ms
  // GroundTruth at every camera period (33.367 ms), frames not rendered.
  std::vector<std::uint8_t> bytes = readAll(o.log_path);
  log::LogReader r(bytes.data(), bytes.size());
  log::Record rec;
  log::LogError err;
  int truths = 0, sensors = 0;
  std::uint64_t last_truth = 0;
  while (true) {
    auto n = r.next(&rec, &err);
    if (n == log::LogReader::Next::kEnd) break;
    ASSERT_NE(n, log::LogReader::Next::kError);
    msg::GroundTruth g;
    msg::SensorFrame f;
    if (log::decode(rec, &g)) {
      if (truths > 0) {
        EXPECT_NEAR(static_cast<double>(g.timestamp_us - last_truth), 33367.0, 1.0);
      }
      last_truth = g.timestamp_us;
      ++truths;
    }
    if (log::decode(rec, &f)) ++sensors;
  }
  EXPECT_EQ(truths, 59);
  EXPECT_EQ(sensors, 62);   // logged even though nobody observes them in this run
}

TEST(Simulation, ScriptedDriveMovesTheBodyWithFittedError) {
  Scenario s = parseScenario(R"({"box": {"present": false}, "drive": [{"at_s": 0, "vx_mm_s": 100}]})", "t");
  SimOptions o;
  o.render = false;
  Simulation sim(s, o);
  sim.start();
  sim.advance(5.0);
  PlanePose p = sim.trueRobotPose();
  // 500 mm commanded; the fitted walk response differs by a few percent.
  EXPECT_GT(p.x_mm, 350);
  EXPECT_LT(p.x_mm, 650);
  EXPECT_LT(std::abs(p.y_mm), 120);
}

TEST(Simulation, LocomotionWalksTheWaypointClosedLoop) {
  Scenario s = quiet();
  s.world.has_box = false;
  SimOptions o;
  o.render = false;
  o.scripted_console = false;
  Simulation sim(s, o);
  locomotion::LocomotionObject loco;
  Planner planner;
  planner.queue.queue_id = 7;
  planner.queue.mode = msg::WaypointQueue::kReplace;
  planner.queue.num_waypoints = 1;
  planner.queue.waypoints[0].kind = msg::Waypoint::kEgocentric;
  planner.queue.waypoints[0].x_mm = 300;
  sim.add(loco);
  sim.add(planner);
  sim.setWalkSource([&loco] { return loco.walk().executed(); });
  sim.wire(kConnect);
  sim.start();
  sim.advance(8.0);
  sim.finish();
  ASSERT_TRUE(planner.sent);
  EXPECT_GT(sim.robotComm().counters().frames_played, 900u);   // effector frames consumed each 8 ms
  ASSERT_FALSE(planner.statuses.empty());
  EXPECT_EQ(planner.statuses.back().state, msg::WaypointStatus::kDone);
  PlanePose p = sim.trueRobotPose();
  EXPECT_NEAR(p.x_mm, 300, 80) << "true pose after a 300 mm waypoint";
  EXPECT_NEAR(planner.last_odo.x_mm, 300, 30) << "odometry believes it walked the waypoint";
}

TEST(Simulation, SameSeedSameLog) {
  auto run = [](std::uint64_t seed, const std::string& path) {
    Scenario s = parseScenario(R"({"box": {"x_mm": 500}, "drive": [{"at_s": 0, "vx_mm_s": 120, "omega_rad_s": 0.2}]})", "t");
    SimOptions o;
    o.seed = seed;
    o.log_path = path;
    Simulation sim(s, o);
    sim.wire(kConnect);
    sim.start();
    sim.advance(0.5);
    sim.finish();
    return readAll(path);
  };
  auto a = run(3, testing::TempDir() + "/a.hlog");
  auto b = run(3, testing::TempDir() + "/b.hlog");
  auto c = run(4, testing::TempDir() + "/c.hlog");
  EXPECT_GT(a.size(), 1000u);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

TEST(Scenario, FloorTapesAreReadAndBadOnesRefusedByName) {
  const Scenario s = parseScenario(
      R"({"floor_tapes": [{"colour": "orange", "from_mm": [-500, 200], "to_mm": [500, 200], "width_mm": 40}]})", "t");
  ASSERT_EQ(s.world.floor_tapes.size(), 1u);
  EXPECT_EQ(s.world.floor_tapes[0].colour, "orange");
  EXPECT_DOUBLE_EQ(s.world.floor_tapes[0].x1_mm, -500);
  EXPECT_DOUBLE_EQ(s.world.floor_tapes[0].y2_mm, 200);
  EXPECT_DOUBLE_EQ(s.world.floor_tapes[0].width_mm, 40);
  auto refused = [](const char* json) {
    try {
      parseScenario(json, "floor.json");
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(refused(R"({"floor_tapes": [{"colour": "purple", "from_mm": [0, 0], "to_mm": [500, 0]}]})").find("purple"),
            std::string::npos);
  EXPECT_NE(refused(R"({"floor_tapes": [{"from_mm": [0, 0], "to_mm": [50, 0]}]})").find("shorter than 100 mm"),
            std::string::npos);
  EXPECT_NE(refused(R"({"floor_tapes": [{"from_mm": [0, 0, 0], "to_mm": [500, 0]}]})").find("from_mm"), std::string::npos);
  EXPECT_NE(refused(R"({"floor_tapes": [{"from_mm": [0, 0], "to_mm": [500, 0], "widht_mm": 3}]})").find("widht_mm"),
            std::string::npos);
}
