// hakobu eval in the MuJoCo world: the harness judges from the simulator's
// ground truth (poses, MuJoCo contacts), a trial is reproducible from its
// seed, an impossible request fails with its reason, results survive the
// worker processes' hand-back.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <sys/stat.h>

#include "control/pilot.h"
#include "tools/eval/eval.h"
#include "tools/simdemo/sim_eval.h"

// Mesa's own allocations outlive OSMesa contexts (sanitizer builds).
extern "C" const char* __lsan_default_suppressions() { return "leak:libOSMesa\n"; }

namespace {

using namespace hakobu;
using eval::Pose;

bool haveData() {
  struct stat st;
  return ::stat((std::string(HAKOBU_SHARED_DATA) + "/ers7/7general.tm").c_str(), &st) == 0;
}

simdemo::SimEvalOptions quick() {
  simdemo::SimEvalOptions o;
  o.supersample = 1.0;
  return o;
}

// --- judging (no simulator) ---------------------------------------------

eval::TrialSpec pushSpec() {
  eval::TrialSpec s = eval::makeTrial(eval::Suite::kPush, 0, 1, eval::WorldKind::kSim);
  s.request.push_distance_mm = 400.0f;
  s.request.push_rotation_rad = 0.0f;
  s.request.push_angle_rad = 0.0f;
  return s;
}

eval::TrialOutcome outcome(const eval::TrialSpec& s, double moved_mm, double turned_rad, bool pilot_success) {
  eval::TrialOutcome o;
  o.ended = true;
  o.event.result = pilot_success ? msg::PilotEvent::kSuccess : msg::PilotEvent::kFailure;
  o.event.reason = pilot_success ? msg::PilotEvent::kNone : msg::PilotEvent::kBoxStuck;
  o.box_start = s.world.box;
  o.box_end = s.world.box;
  o.box_end.pose = s.world.box.pose * Pose(moved_mm, 0.0, turned_rad);
  return o;
}

TEST(SimEvalJudge, PushIsScoredFromTheTrueBoxNotTheClaim) {
  const eval::TrialSpec s = pushSpec();
  eval::TrialResult r;
  eval::judge(s, outcome(s, 420.0, 0.05, true), &r);
  EXPECT_TRUE(r.success);
  EXPECT_FALSE(r.claim_wrong);
  EXPECT_NEAR(r.error_mm, 20.0, 1e-6);
  // The demo's failure: 478 mm and +26 deg for 400 mm / 0 deg, Pilot claiming success.
  eval::judge(s, outcome(s, 478.0, 26.0 / 57.29577951308232, true), &r);
  EXPECT_FALSE(r.success);
  EXPECT_TRUE(r.claim_wrong);
  EXPECT_EQ(r.failure, "OUT_OF_TOLERANCE");
  // Within tolerance, but the Pilot says it failed: a failure with its
  // reason, and a wrong claim.
  eval::judge(s, outcome(s, 400.0, 0.0, false), &r);
  EXPECT_FALSE(r.success);
  EXPECT_TRUE(r.claim_wrong);
  EXPECT_EQ(r.failure, "BOX_STUCK");
}

TEST(SimEvalJudge, GotoContactAndHung) {
  eval::TrialSpec s = eval::makeTrial(eval::Suite::kGoto, 3, 1, eval::WorldKind::kSim);
  eval::TrialOutcome o;
  o.ended = true;
  o.event.result = msg::PilotEvent::kSuccess;
  o.box_start = o.box_end = s.world.box;
  const control::pilot::Vec2 g = s.world.box.pose.transform(control::pilot::Vec2(s.request.goal_x_mm, s.request.goal_y_mm));
  o.robot_end = Pose(g.x() + 10.0, g.y(), std::atan2(s.world.box.pose.y - g.y(), s.world.box.pose.x - g.x()));
  eval::TrialResult r;
  eval::judge(s, o, &r);
  EXPECT_TRUE(r.success) << r.failure;
  EXPECT_NEAR(r.error_mm, 10.0, 1e-6);
  o.approach_contacts = 1;
  eval::judge(s, o, &r);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.failure, "CONTACT");
  o.ended = false;
  eval::judge(s, o, &r);
  EXPECT_TRUE(r.hung);
  EXPECT_EQ(r.failure, "HUNG");
}

TEST(SimEvalJudge, ResultsSurviveTheWorkersLine) {
  eval::TrialResult r;
  r.index = 17;
  r.success = false;
  r.pilot_success = true;
  r.claim_wrong = true;
  r.failure = "OUT_OF_TOLERANCE";
  r.text = "pushed 478 mm, turned -8.4 deg 100%";
  r.fault = "nudge";
  r.error_mm = std::nan("");
  r.error_deg = 26.25;
  r.time_s = 27.6;
  r.cycles = 13;
  r.approach_contacts = 2;
  r.box_end.pose = Pose(1.5, -2.25, 0.125);
  r.box_end.size_x_mm = 150;
  r.path.push_back({0.5, Pose(1, 2, 3), Pose(4, 5, 0.75), 2});
  eval::TrialResult back;
  ASSERT_TRUE(eval::parseResult(eval::serializeResult(r), &back));
  EXPECT_EQ(back.index, 17);
  EXPECT_EQ(back.text, r.text);
  EXPECT_EQ(back.failure, r.failure);
  EXPECT_EQ(back.fault, r.fault);
  EXPECT_TRUE(std::isnan(back.error_mm));
  EXPECT_DOUBLE_EQ(back.error_deg, 26.25);
  EXPECT_TRUE(back.claim_wrong);
  EXPECT_EQ(back.approach_contacts, 2);
  EXPECT_DOUBLE_EQ(back.box_end.pose.y, -2.25);
  ASSERT_EQ(back.path.size(), 1u);
  EXPECT_EQ(back.path[0].phase, 2);
  EXPECT_DOUBLE_EQ(back.path[0].box.theta, 0.75);
  EXPECT_FALSE(eval::parseResult("R 1 2", &back));
}

TEST(SimEvalJudge, JsonHasExactlyTheIssuesKeys) {
  eval::SuiteResult r;
  r.suite = eval::Suite::kPush;
  r.trials = 2;
  r.world = "MuJoCo simulator";
  r.failures["TIMEOUT"] = 1;
  const std::string j = eval::resultsJson(r);
  EXPECT_EQ(j.find("world"), std::string::npos) << j;
  EXPECT_EQ(j.rfind("{\"suite\":\"push\",\"trials\":2,\"success_rate\":", 0), 0u) << j;
  EXPECT_NE(j.find("\"failures\":{\"TIMEOUT\":1}}"), std::string::npos) << j;
}

// --- closed loop in MuJoCo ---------------------------------------------

TEST(SimEvalTrial, ScenarioMatchesTheSpec) {
  if (!haveData()) GTEST_SKIP() << "no shared ERS-7 data";
  eval::TrialSpec s = eval::makeTrial(eval::Suite::kPushTo, 2, 1, eval::WorldKind::kSim);
  const sim::Scenario sc = simdemo::trialScenario(s, quick());
  EXPECT_DOUBLE_EQ(sc.world.box.length_mm, s.world.box.size_y_mm);
  EXPECT_DOUBLE_EQ(sc.world.box.width_mm, s.world.box.size_x_mm);
  EXPECT_GE(sc.world.box.length_mm, 150.0);
  EXPECT_LE(sc.world.box.length_mm, 350.0);
  EXPECT_GE(sc.world.box.height_mm, 50.0);
  EXPECT_LE(sc.world.box.height_mm, 120.0);
  EXPECT_NEAR(sc.robot_start.x_mm, s.world.robot.x, 1e-6) << simdemo::trialScenarioJson(s, quick());
  // The PushToPose goal goes to the Pilot in its odometry frame (zero at the start).
  const Pose g = s.world.robot * Pose(sc.request.world_x_mm, sc.request.world_y_mm, sc.request.world_theta_rad);
  EXPECT_NEAR(g.x, s.request.world_x_mm, 0.05);
  EXPECT_NEAR(g.y, s.request.world_y_mm, 0.05);
}

TEST(SimEvalTrial, NoBoxInTheWorldFailsWithTargetLost) {
  if (!haveData()) GTEST_SKIP() << "no shared ERS-7 data";
  eval::TrialSpec s = eval::makeTrial(eval::Suite::kGoto, 1, 1, eval::WorldKind::kSim);
  s.world.box_removed_at_s = 0.0;   // gone before the request: nothing to find
  s.request.time_limit_s = 40.0f;
  simdemo::SimEvalOptions o = quick();
  o.render = false;   // nothing to see anyway
  const eval::TrialResult r = simdemo::runSimTrial(s, false, o);
  EXPECT_FALSE(r.hung);
  EXPECT_FALSE(r.success);
  EXPECT_FALSE(r.pilot_success);
  EXPECT_EQ(r.failure, "TARGET_LOST") << r.text;
  EXPECT_EQ(r.approach_contacts, 0);
}

TEST(SimEvalTrial, StartingInTheBoxCountsAMuJoCoContact) {
  if (!haveData()) GTEST_SKIP() << "no shared ERS-7 data";
  eval::TrialSpec s = eval::makeTrial(eval::Suite::kGoto, 4, 1, eval::WorldKind::kSim);
  // Facing the box's front face with the chest 40 mm inside it.
  const double front = 0.5 * s.world.box.size_x_mm;
  s.world.robot = s.world.box.pose * Pose(front + control::pilot::defaultFootprint().front_mm - 40.0, 0.0, 3.14159265358979);
  s.request.time_limit_s = 20.0f;
  simdemo::SimEvalOptions o = quick();
  o.render = false;   // the contact is MuJoCo's, whatever the Pilot sees
  const eval::TrialResult r = simdemo::runSimTrial(s, true, o);
  EXPECT_GE(r.approach_contacts, 1);
  EXPECT_FALSE(r.success);
  ASSERT_FALSE(r.path.empty());
}

TEST(SimEvalTrial, ATrialIsReproducibleFromItsSeed) {
  if (!haveData()) GTEST_SKIP() << "no shared ERS-7 data";
  eval::TrialSpec s = eval::makeTrial(eval::Suite::kGoto, 0, 1, eval::WorldKind::kSim);
  s.request.time_limit_s = 25.0f;
  eval::TrialResult a = simdemo::runSimTrial(s, true, quick());
  // A fresh spec from the same seed and index: the same trial.
  eval::TrialSpec again = eval::makeTrial(eval::Suite::kGoto, 0, 1, eval::WorldKind::kSim);
  again.request.time_limit_s = 25.0f;
  eval::TrialResult b = simdemo::runSimTrial(again, true, quick());
  a.wall_s = b.wall_s = 0.0;
  EXPECT_EQ(eval::serializeResult(a), eval::serializeResult(b));
  EXPECT_FALSE(a.path.empty());
}


TEST(SimEvalTrial, LeggedTrialsWalkPhysicallyAndEndInOneEvent) {
  if (!haveData()) GTEST_SKIP() << "no shared ERS-7 data";
  std::string why;
  ASSERT_TRUE(simdemo::simHasLeggedMode(&why)) << why;
  eval::TrialSpec s = eval::makeTrial(eval::Suite::kGoto, 0, 1, eval::WorldKind::kSim);
  s.request.time_limit_s = 12.0f;
  simdemo::SimEvalOptions o = quick();
  o.legged = true;
  const eval::TrialResult r = simdemo::runSimTrial(s, true, o);
  EXPECT_FALSE(r.hung) << r.text;
  EXPECT_NE(r.failure, "EXTRA_EVENTS");
  EXPECT_NE(r.failure, "CRASHED");
  if (r.failure == "FELL") {
    EXPECT_FALSE(r.success);
  }
  // The legs carried the body somewhere: its true pose changed.
  ASSERT_GE(r.path.size(), 2u);
  const Pose& a = r.path.front().robot;
  const Pose& b = r.path.back().robot;
  EXPECT_GT(std::hypot(b.x - a.x, b.y - a.y) + 300.0 * std::fabs(b.theta - a.theta), 30.0) << r.text;
}

}  // namespace
