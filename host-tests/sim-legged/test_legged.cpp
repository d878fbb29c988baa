// Legged mode: the body stands and walks on its paws through real contacts,
// driven only by the walk engine's effector commands.
//
// The 60 s random walk runs 60 simulated seconds on the host build; under
// the sanitizers (Debug, several times slower) 15 s unless
// HAKOBU_LEGGED_WALK_S says otherwise.  The assertions are the same.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "firmware/locomotion/LocomotionObject.h"
#include "hal/config/errors.h"
#include "tools/sim/legged.h"
#include "tools/sim/legged_drive.h"
#include "host-tests/sim/planner_standin.h"
#include "tools/sim/scenario.h"
#include "tools/sim/simulation.h"

using namespace hakobu;
using namespace hakobu::sim;

namespace {

#if defined(__SANITIZE_ADDRESS__)
constexpr double kDefaultWalkS = 15;
#else
constexpr double kDefaultWalkS = 60;
#endif

constexpr double kShare = 1.0;   // of robot.h's envelope on each axis

double walkSeconds() {
  if (const char* e = std::getenv("HAKOBU_LEGGED_WALK_S")) {
    const double v = std::atof(e);
    if (v > 0) return v;
  }
  return kDefaultWalkS;
}

Scenario emptyFloor() {
  Scenario s = parseScenario(R"({"name": "legged", "box": {"present": false}, "locomotion": "legged"})", "test");
  s.world.light.shadows = false;
  return s;
}

SimOptions headless(std::uint64_t seed = 1) {
  SimOptions o;
  o.render = false;
  o.scripted_console = false;
  o.seed = seed;
  return o;
}

// Records the joint angles the sensor frames report.
class SensorTap : public hal::Object {
 public:
  SensorTap() : hal::Object("Tap") {}
  std::vector<msg::SensorFrame> frames;
  void onSensor(const msg::SensorFrame& f) { frames.push_back(f); }
  hal::Observer<msg::SensorFrame> in_{this, "Sensor", &SensorTap::onSensor, hal::Overflow::kNewestWins, 4};
};

using simtest::Planner;

struct OdometryError {
  double position_mm = 0, heading_rad = 0, walked_mm = 0;
  bool done = false;
};

// The Locomotion object walks a square-ish path of waypoints in legged mode
// (with the calibration when given); odometry's final pose against the
// simulated body's.
OdometryError walkWaypoints(const control::WalkCalibration* cal) {
  Simulation s(emptyFloor(), headless(3));
  locomotion::LocomotionConfig config;
  config.plan_watchdog_us = 0;   // one queue for the whole walk (the Pilot would refresh it)
  locomotion::LocomotionObject loco(config);
  if (cal) loco.setCalibration(*cal, true);
  Planner planner;
  planner.queue.queue_id = 1;
  planner.queue.mode = msg::WaypointQueue::kReplace;
  auto add = [&planner](std::uint8_t kind, float x, float y, float th) {
    msg::Waypoint& w = planner.queue.waypoints[planner.queue.num_waypoints++];
    w = msg::Waypoint{};
    w.kind = kind;
    w.x_mm = x;
    w.y_mm = y;
    w.theta_rad = th;
  };
  add(msg::Waypoint::kEgocentric, 600, 0, 0);
  add(msg::Waypoint::kTurn, 0, 0, 1.5f);
  add(msg::Waypoint::kSidestep, 0, -300, 0);
  add(msg::Waypoint::kEgocentric, -300, 0, 0);
  add(msg::Waypoint::kTurn, 0, 0, -1.0f);
  s.add(loco);
  s.add(planner);
  s.wire(std::string(HAKOBU_SOURCE_DIR) + "/MS/OPEN-R/MW/CONF/CONNECT.CFG");
  s.start();
  const PlanePose start = s.trueRobotPose();
  auto done = [&planner] {
    return planner.sent && !planner.statuses.empty() && planner.statuses.back().state == msg::WaypointStatus::kDone;
  };
  while (s.timeS() < 40.0 && !done()) s.advance(0.5);
  s.advance(0.5);   // the last odometry after the stop
  std::printf("waypoints done at %.1f s\n", s.timeS());
  s.finish();
  OdometryError e;
  EXPECT_LT(s.stats().first_fall_s, 0) << s.stats().first_fall;
  e.done = done();
  // The true pose in the frame of the start pose (odometry starts at zero).
  const PlanePose p = s.trueRobotPose();
  const double c = std::cos(start.theta_rad), sn = std::sin(start.theta_rad);
  const double dx = p.x_mm - start.x_mm, dy = p.y_mm - start.y_mm;
  const double tx = c * dx + sn * dy, ty = -sn * dx + c * dy;
  e.position_mm = std::hypot(planner.last_odo.x_mm - tx, planner.last_odo.y_mm - ty);
  e.heading_rad = std::fabs(std::remainder(planner.last_odo.theta_rad - (p.theta_rad - start.theta_rad), 2 * ers7::kPi));
  e.walked_mm = planner.last_odo.distance_mm;
  return e;
}

}  // namespace

TEST(SimLegged, ScenarioSelectsTheMode) {
  EXPECT_TRUE(emptyFloor().world.legged);
  EXPECT_FALSE(parseScenario(R"({"name": "k"})", "test").world.legged);
  EXPECT_THROW(parseScenario(R"({"name": "k", "locomotion": "hover"})", "test"), std::exception);
}

TEST(SimLegged, ModelWeighsWhatTheRobotWeighs) {
  Simulation s(emptyFloor(), headless());
  ASSERT_TRUE(s.legged());
  EXPECT_NEAR(s.leggedBody()->massKg(), ers7::kMassKg, 0.02);
  // A kinematic world has no free torso: legged mode refuses it.
  WorldSpec spec;
  World w(spec);
  EXPECT_THROW(LeggedBody b(w), std::runtime_error);
}

// The walk engine's stance is centred on this model's centre of mass (the
// trot stands on one diagonal at a time: a centre of mass off the paws'
// midpoint tips the body onto a swinging paw).  Whoever changes the masses
// re-centres the stance (control/walk_engine.h) and re-measures.
TEST(SimLegged, TheTrotsStanceIsCentredUnderTheCentreOfMass) {
  Simulation s(emptyFloor(), headless());
  const control::WalkParams p;
  const Eigen::Vector3d com = s.leggedBody()->centreOfMassInBody();
  EXPECT_NEAR(com.x(), 0.5 * (p.front_x_mm + p.rear_x_mm), 3.0);
  EXPECT_NEAR(com.y(), 0.0, 0.5);
}

TEST(SimLegged, StandsStillOnItsFourPaws) {
  Simulation s(emptyFloor(), headless());
  s.start();
  const PlanePose p0 = s.trueRobotPose();
  s.advance(2.0);   // no commands: the servos hold the start posture
  const LeggedBody& b = *s.leggedBody();
  EXPECT_EQ(b.pawContacts(), 0xfu);
  EXPECT_EQ(b.nonPawFloorContacts(), 0);
  EXPECT_FALSE(b.fallen());
  const PlanePose p = s.trueRobotPose();
  EXPECT_LT(std::hypot(p.x_mm - p0.x_mm, p.y_mm - p0.y_mm), 3.0);
  EXPECT_LT(std::fabs(p.theta_rad - p0.theta_rad), 0.01);
  EXPECT_GT(b.heightMm(), 80.0);
}

TEST(SimLegged, SensorFramesReportTheSimulatedJoints) {
  // The objects outlive the simulation (it stops and destroys them).
  WalkDriver d;
  SensorTap tap;
  Simulation s(emptyFloor(), headless());
  s.add(d);
  s.add(tap);
  wireWalkDriver(s);
  const std::string tap_line = "OVirtualRobotComm.Sensor.OSensorFrameVectorData.S Tap.Sensor.OSensorFrameVectorData.O\n";
  config::Errors errors;
  ASSERT_TRUE(s.runtime().wireText(tap_line.data(), tap_line.size(), "<tap>", host::WireOptions{}, &errors));
  s.start();
  d.setVelocity({120, 0, 0});
  s.advance(2.0);
  ASSERT_GT(tap.frames.size(), 40u);
  // Walking forward moved the body forward.
  EXPECT_GT(s.trueRobotPose().x_mm, 100.0);
  // Stop and stand: the reported angles are what the physics holds (within
  // a few microradians of the last sample), which is not the command: the
  // servos give under the body's weight.
  d.setVelocity({});
  s.advance(1.5);
  double now[ers7::kNumJoints];
  s.leggedBody()->read(now);
  const msg::SensorFrame& f = tap.frames.back();
  double give = 0;
  for (int j = ers7::kLFRotator; j < ers7::kNumJoints; ++j) {
    EXPECT_NEAR(f.joint_urad[f.num_frames - 1][j] * 1e-6, now[j], 1e-3) << ers7::kJoints[j].name;
    const control::LegAngles& st = d.engine().stanceAngles(static_cast<ers7::Leg>((j - ers7::kLFRotator) / 3));
    const double cmd[3] = {st.rotator, st.elevator, st.knee};
    give = std::fmax(give, std::fabs(now[j] - cmd[(j - ers7::kLFRotator) % 3]));
  }
  EXPECT_GT(give, 0.002);
  EXPECT_LT(give, 0.1);
  EXPECT_GT(s.robotComm().counters().frames_played, 200u);
  EXPECT_EQ(s.robotComm().counters().messages_overflow, 0u);
}

TEST(SimLegged, RandomWalkWithoutAFall) {
  WalkDriver d;
  Simulation s(emptyFloor(), headless(7));
  s.add(d);
  wireWalkDriver(s);
  s.start();
  std::uint64_t rng = 0x2545F4914F6CDD1Dull;
  auto uni = [&rng] {
    rng ^= rng << 13; rng ^= rng >> 7; rng ^= rng << 17;
    return static_cast<double>(rng >> 11) / 9007199254740992.0 * 2 - 1;
  };
  const double total = walkSeconds();
  int commands = 0;
  while (s.timeS() < total) {
    // A new command every 1 to 3 s anywhere in the full envelope (robot.h's
    // limits on each axis, scaled into the walk's envelope by the engine);
    // stand still now and then.  The paws must stay reachable through every
    // change of command (no IK failure).
    control::WalkVelocity v{kShare * uni() * ers7::kMaxForwardMmS, kShare * uni() * ers7::kMaxSidewaysMmS,
                            kShare * uni() * ers7::kMaxTurnRadS};
    if (uni() > 0.8) v = {};
    d.setVelocity(v);
    ++commands;
    const std::uint32_t ik_before = d.engine().counters().ik_failures;
    s.advance(2.0 + uni());
    ASSERT_LT(s.stats().first_fall_s, 0) << "fell at " << s.stats().first_fall_s << " s: " << s.stats().first_fall;
    EXPECT_EQ(d.engine().counters().ik_failures, ik_before)
        << "IK failed walking " << v.vx_mm_s << " " << v.vy_mm_s << " " << v.omega_rad_s << " at " << s.timeS() << " s";
  }
  EXPECT_GT(commands, static_cast<int>(total / 3.5));
  EXPECT_EQ(s.stats().fallen_frames, 0u);
  EXPECT_EQ(d.engine().counters().ik_failures, 0u);
}

// The measured speeds become a calibration table (hakobu walk measure
// --legged --out writes the same), the table is loaded as sim::Stack loads
// it (loadLeggedCalibration), and the Locomotion object's odometry through
// it ends nearer the simulated body than without it.
TEST(SimLegged, LoadedCalibrationTableShrinksTheOdometryError) {
  std::vector<control::WalkVelocity> grid;
  for (double k : {1.0 / 3, 2.0 / 3, 1.0})
    for (double sg : {1.0, -1.0}) {
      grid.push_back({sg * k * ers7::kMaxForwardMmS, 0, 0});
      grid.push_back({0, sg * k * ers7::kMaxSidewaysMmS, 0});
      grid.push_back({0, 0, sg * k * ers7::kMaxTurnRadS});
    }
  MeasureOptions mo;   // shorter than hakobu walk measure's: the test's time
  mo.settle_s = 1.0;
  mo.measure_s = 2.2;
  const std::vector<LeggedMeasurement> rows = measureLegged(grid, mo);
  const std::string path = testing::TempDir() + "/legged3fsr.txt";
  std::string err;
  ASSERT_TRUE(writeLeggedCalibrationTable(path, rows, &err)) << err;
  control::WalkCalFitReport rep;
  const control::WalkCalibration cal = loadLeggedCalibration(path, &rep);
  EXPECT_FALSE(cal.isIdentity());
  for (int a = 0; a < control::kNumWalkAxes; ++a) EXPECT_LE(rep.rms_calibrated[a], rep.rms_uncalibrated[a]) << a;

  const OdometryError raw = walkWaypoints(nullptr);
  const OdometryError fitted = walkWaypoints(&cal);
  std::printf("odometry against the simulated body after %.0f mm and 2.5 rad of turns: without the table "
              "%.1f mm %.2f deg, with it %.1f mm %.2f deg\n",
              fitted.walked_mm, raw.position_mm, raw.heading_rad * 180 / ers7::kPi, fitted.position_mm,
              fitted.heading_rad * 180 / ers7::kPi);
  EXPECT_TRUE(raw.done);
  EXPECT_TRUE(fitted.done);
  EXPECT_GT(fitted.walked_mm, 1000);
  EXPECT_LT(fitted.position_mm + 100 * fitted.heading_rad, 0.7 * (raw.position_mm + 100 * raw.heading_rad));
  EXPECT_LT(fitted.position_mm, 0.05 * fitted.walked_mm);
}

TEST(SimLegged, BadCalibrationTablesAreNamed) {
  const std::string path = testing::TempDir() + "/bad-legged.txt";
  std::FILE* f = std::fopen(path.c_str(), "w");
  ASSERT_TRUE(f);
  std::fprintf(f, "# header\n100 0 0 110 0 0\n90 0 x 100 0 0\n");
  std::fclose(f);
  try {
    loadLeggedCalibration(path);
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("bad-legged.txt:3: field 3"), std::string::npos) << e.what();
  }
  try {
    loadLeggedCalibration(testing::TempDir() + "/no-such-table.txt");
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no-such-table.txt: cannot read"), std::string::npos) << e.what();
  }
}
