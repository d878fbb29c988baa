// The Pilot closed-loop in the plan-level world (noisy odometry, noisy
// observed model, quasi-static box pushing): small versions of the
// evaluation suites, the world's own physics, and the suite's outputs.
#include <gtest/gtest.h>

#include <cmath>
#include <csignal>
#include <string>
#include <unistd.h>

#include "tools/eval/eval.h"

namespace hakobu::eval {
namespace {

TEST(PlanWorld, ExecutorOdometryErrorAndPushing) {
  WorldConfig c;
  c.box.pose = Pose(600.0, 0.0, 0.0);
  c.box.size_x_mm = 300.0;
  c.box.size_y_mm = 200.0;
  c.robot = Pose(0.0, 0.0, 0.0);
  c.odo_scale_error = 0.1;   // walks 10 % further than it believes
  c.odo_noise_mm_per_sqrt_mm = 0.0;
  c.odo_noise_rad_per_sqrt_mm = 0.0;
  c.push_rot_noise_rad_per_sqrt_mm = 0.0;
  PlanWorld w(c);
  msg::WaypointQueue q{};
  q.queue_id = 3;
  q.num_waypoints = 1;
  q.waypoints[0].kind = msg::Waypoint::kEgocentric;
  q.waypoints[0].x_mm = 300.0f;
  w.command(q);
  std::uint64_t now = 0;
  for (int i = 0; i < 200; ++i) w.step(now += 32000, 0.032);
  EXPECT_EQ(w.status().state, msg::WaypointStatus::kDone);
  EXPECT_EQ(w.status().queue_id, 3u);
  EXPECT_NEAR(w.odometry().x_mm, 300.0, 0.5);
  EXPECT_NEAR(w.trueRobot().x, 330.0, 0.5);
  EXPECT_FALSE(w.touching());
  // Walk into the back face (at x = 450): the chest (120 mm ahead) meets it
  // at true x = 330, then the box moves with it, centred: no rotation.
  q.queue_id = 4;
  q.waypoints[0].x_mm = 200.0f;
  w.command(q);
  for (int i = 0; i < 200; ++i) w.step(now += 32000, 0.032);
  EXPECT_NEAR(w.trueRobot().x, 550.0, 1.0);
  EXPECT_NEAR(w.trueBox().pose.x, 550.0 + 120.0 + 150.0, 2.0);
  EXPECT_NEAR(w.trueBox().pose.theta, 0.0, 1e-3);
  EXPECT_TRUE(w.chestContact() || w.touching());
}

TEST(PlanWorld, OffCentrePushTurnsTheBoxClockwiseWhenPushedLeftOfCentre) {
  WorldConfig c;
  c.box.pose = Pose(400.0, 0.0, 0.0);
  c.box.size_x_mm = 200.0;
  c.box.size_y_mm = 400.0;      // a wide back face
  c.robot = Pose(0.0, 150.0, 0.0);   // chest 150 mm left of the centre line
  c.odo_noise_mm_per_sqrt_mm = 0.0;
  c.odo_noise_rad_per_sqrt_mm = 0.0;
  c.push_rot_noise_rad_per_sqrt_mm = 0.0;
  PlanWorld w(c);
  msg::WaypointQueue q{};
  q.queue_id = 1;
  q.num_waypoints = 1;
  q.waypoints[0].kind = msg::Waypoint::kEgocentric;
  q.waypoints[0].x_mm = 300.0f;
  w.command(q);
  std::uint64_t now = 0;
  for (int i = 0; i < 200; ++i) w.step(now += 32000, 0.032);
  EXPECT_LT(w.trueBox().pose.theta, -0.05);
  EXPECT_GT(w.trueBox().pose.x, 420.0);
}

TEST(PlanWorld, ViewsAreInTheOdometryFrame) {
  WorldConfig c;
  c.box.pose = Pose(800.0, 0.0, 0.0);
  c.box.size_x_mm = 300.0;
  c.box.size_y_mm = 200.0;
  c.robot = Pose(0.0, 0.0, 0.0);
  c.odo_turn_error = 0.2;
  c.obs_sigma_mm = c.obs_sigma_per_m = c.obs_sigma_rad = 0.0;
  c.odo_noise_mm_per_sqrt_mm = c.odo_noise_rad_per_sqrt_mm = 0.0;
  PlanWorld w(c);
  msg::WaypointQueue q{};
  q.num_waypoints = 1;
  q.waypoints[0].kind = msg::Waypoint::kTurn;
  q.waypoints[0].theta_rad = 0.5f;
  w.command(q);
  std::uint64_t now = 0;
  msg::TargetModel m{};
  bool seen = false;
  for (int i = 0; i < 100; ++i) {
    w.step(now += 32000, 0.032);
    seen = w.view(&m) || seen;
  }
  ASSERT_TRUE(seen);
  // The robot turned 0.6 rad but believes 0.5: the box appears rotated by -0.1 about the robot.
  EXPECT_NEAR(m.x_mm, 800.0 * std::cos(-0.1), 1.0);
  EXPECT_NEAR(m.y_mm, 800.0 * std::sin(-0.1), 1.0);
  EXPECT_NEAR(m.orientation_rad, -0.1, 1e-4);
}

TEST(PilotEval, SmallSuitesMeetTheirTargets) {
  struct Case { Suite s; int n; double min_rate; };
  const Case cases[] = {{Suite::kGoto, 12, 0.9}, {Suite::kPush, 12, 0.8}, {Suite::kPushTo, 6, 0.5},
                        {Suite::kFaults, 12, 0.9}};
  for (const Case& c : cases) {
    SuiteOptions o;
    o.suite = c.s;
    o.trials = c.n;
    o.seed = 5;
    const SuiteResult r = runSuite(o, nullptr);
    EXPECT_GE(r.success_rate, c.min_rate) << resultsTable(r);
    EXPECT_EQ(r.hung, 0) << suiteName(c.s);
    if (c.s == Suite::kGoto) {
      EXPECT_EQ(r.contacts_during_approach, 0);
    }
  }
}

TEST(PilotEval, JsonHasTheIssuesShape) {
  SuiteOptions o;
  o.suite = Suite::kGoto;
  o.trials = 3;
  o.seed = 2;
  const SuiteResult r = runSuite(o, nullptr);
  const std::string j = resultsJson(r);
  for (const char* key : {"{\"suite\":\"goto\"", "\"trials\":3", "\"success_rate\":", "\"error_mm\":{\"median\":",
                          "\"p95\":", "\"error_deg\":{\"median\":", "\"contacts_during_approach\":", "\"hung\":0",
                          "\"failures\":{"})
    EXPECT_NE(j.find(key), std::string::npos) << key << " in " << j;
  // Exactly the issue's keys: the world is named in the table and report only.
  EXPECT_EQ(j.find("world"), std::string::npos) << j;
  // Same seed, same numbers.
  EXPECT_EQ(resultsJson(runSuite(o, nullptr)), j);
}

TEST(PilotEval, WorkerProcessesGiveTheSameResultsAndACrashIsOneFailedTrial) {
  SuiteOptions o;
  o.suite = Suite::kGoto;
  o.trials = 4;
  o.seed = 3;
  const SuiteResult serial = runSuite(o, nullptr);
  o.jobs = 2;
  int calls = 0;
  const SuiteResult parallel = runSuite(o, [&](int, int) { ++calls; });
  EXPECT_EQ(calls, 4);
  ASSERT_EQ(parallel.results.size(), 4u);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(parallel.results[static_cast<std::size_t>(i)].index, i);
    EXPECT_DOUBLE_EQ(parallel.results[static_cast<std::size_t>(i)].error_mm,
                     serial.results[static_cast<std::size_t>(i)].error_mm);
  }
  EXPECT_EQ(resultsJson(parallel), resultsJson(serial));
  // A trial whose process dies is counted, with the signal, and the others still run.
  o.runner = [](const TrialSpec& spec, bool rec) {
    if (spec.index == 2) ::kill(::getpid(), SIGKILL);
    return runTrial(spec, rec);
  };
  const SuiteResult crashed = runSuite(o, nullptr);
  ASSERT_EQ(crashed.results.size(), 4u);
  EXPECT_EQ(crashed.results[2].failure, "CRASHED");
  EXPECT_NE(crashed.results[2].text.find("signal 9"), std::string::npos) << crashed.results[2].text;
  EXPECT_EQ(crashed.failures.at("CRASHED"), 1);
  EXPECT_EQ(crashed.results[3].error_mm, serial.results[3].error_mm);
}

TEST(PilotEval, BeliefAttributionSplitsThePushsErrorBetweenStrokesAndStandingUpdates) {
  BeliefAttribution a;
  a.decision(true, Pose(1.0, 0.0, 0.0), Pose(0.0, 0.0, 0.0));   // before the push began: nothing
  EXPECT_FALSE(a.started());
  a.start(Pose(10.0, 5.0, 0.3), Pose(0.0, 0.0, 0.0));   // the belief's world may be offset from the truth's
  // A stroke: the box went 100 mm and turned 0.05 rad; the belief says 90 mm, no turn.
  a.decision(true, Pose(100.0, 5.0, 0.3), Pose(100.0, 0.0, 0.05));
  // A re-measure while it stood: the belief moves 5 mm on and turns 0.02 rad.
  a.decision(false, Pose(105.0, 5.0, 0.32), Pose(100.0, 0.0, 0.05));
  // A model flipped end for end while it stood is the same box.
  a.decision(false, Pose(105.0, 5.0, 0.32 + 3.14159265358979), Pose(100.0, 0.0, 0.05));
  // Another stroke: the box at 200 mm, no more turn; the belief at 190 mm, turned 0.01 rad less.
  a.decision(true, Pose(200.0, 5.0, 0.31 + 3.14159265358979), Pose(200.0, 0.0, 0.05));
  EXPECT_EQ(a.strokes(), 2);
  EXPECT_NEAR(a.strokeMm(), -15.0, 1e-9);
  EXPECT_NEAR(a.strokeRad(), -0.06, 1e-9);
  EXPECT_NEAR(a.standMm(), 5.0, 1e-9);
  EXPECT_NEAR(a.standRad(), 0.02, 1e-9);
  // They add up to the belief's error of the push: 190 mm for 200, 0.01 rad for 0.05.
  EXPECT_NEAR(a.strokeMm() + a.standMm(), -10.0, 1e-9);
  EXPECT_NEAR(a.strokeRad() + a.standRad(), -0.04, 1e-9);
  // A runner steps it: the push begins at the first pushing step, a cycle
  // change is a decision, a stroke's when the robot touched the box since.
  BeliefAttribution b;
  b.step(false, 3, true, Pose(), Pose());
  EXPECT_FALSE(b.started());
  b.step(true, 3, false, Pose(0.0, 0.0, 0.0), Pose(0.0, 0.0, 0.0));
  b.step(true, 3, true, Pose(50.0, 0.0, 0.0), Pose(60.0, 0.0, 0.0));   // pushing, same decision
  b.step(true, 4, false, Pose(90.0, 0.0, 0.0), Pose(100.0, 0.0, 0.0)); // the stroke's end
  b.step(true, 5, false, Pose(95.0, 0.0, 0.0), Pose(100.0, 0.0, 0.0)); // a re-measure
  TrialResult fin;
  b.finish(Pose(95.0, 0.0, 0.0), Pose(100.0, 0.0, 0.0), &fin);
  EXPECT_EQ(fin.strokes, 1);
  EXPECT_NEAR(fin.stroke_err_mm, -10.0, 1e-9);
  EXPECT_NEAR(fin.stand_err_mm, 5.0, 1e-9);
  // The split travels from the worker processes with the rest of the result.
  TrialResult r;
  r.strokes = a.strokes();
  r.stroke_err_mm = a.strokeMm();
  r.stroke_err_deg = -3.4;
  r.stand_err_mm = a.standMm();
  r.stand_err_deg = 1.1;
  TrialResult back;
  ASSERT_TRUE(parseResult(serializeResult(r), &back));
  EXPECT_EQ(back.strokes, 2);
  EXPECT_DOUBLE_EQ(back.stroke_err_mm, r.stroke_err_mm);
  EXPECT_DOUBLE_EQ(back.stroke_err_deg, -3.4);
  EXPECT_DOUBLE_EQ(back.stand_err_mm, r.stand_err_mm);
  EXPECT_DOUBLE_EQ(back.stand_err_deg, 1.1);
}

TEST(PilotEval, Percentile) {
  EXPECT_DOUBLE_EQ(percentile({3.0, 1.0, 2.0}, 0.5), 2.0);
  EXPECT_DOUBLE_EQ(percentile({1.0, 2.0, 3.0, 4.0, 5.0}, 0.95), 4.8);
  EXPECT_DOUBLE_EQ(percentile({}, 0.5), 0.0);
}

}  // namespace
}  // namespace hakobu::eval
