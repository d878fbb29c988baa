// Legged mode: the body stands and walks on its paws through real contacts,
// driven only by the walk engine's effector commands.
//
// The 60 s random walk runs 60 simulated seconds on the host build; under
// the sanitizers (Debug, several times slower) 15 s unless
// HAKOBU_LEGGED_WALK_S says otherwise.  The assertions are the same.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "hal/config/errors.h"
#include "tools/sim/legged.h"
#include "tools/sim/legged_drive.h"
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

constexpr double kShare = 0.6;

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
    // A new command every 1 to 3 s, within 60 % of the envelope on each axis
    // (the full envelope falls within a minute with the present gait: see
    // hakobu walk measure --legged; stand still
    // now and then).
    control::WalkVelocity v{kShare * uni() * ers7::kMaxForwardMmS, kShare * uni() * ers7::kMaxSidewaysMmS,
                            kShare * uni() * ers7::kMaxTurnRadS};
    if (uni() > 0.8) v = {};
    d.setVelocity(v);
    ++commands;
    s.advance(2.0 + uni());
    ASSERT_LT(s.stats().first_fall_s, 0) << "fell at " << s.stats().first_fall_s << " s: " << s.stats().first_fall;
  }
  EXPECT_GT(commands, static_cast<int>(total / 3.5));
  EXPECT_EQ(s.stats().fallen_frames, 0u);
  EXPECT_EQ(d.engine().counters().ik_failures, 0u);
}
