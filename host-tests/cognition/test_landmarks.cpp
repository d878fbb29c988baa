#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

#include "vision/landmarks.h"

using namespace hakobu::vision;
using hakobu::control::Pose2D;
using hakobu::control::angleDiff;

namespace {

const char* kNames[] = {"unclassified", "unsaturated", "green", "yellow", "orange", "pink", "blue"};
constexpr std::size_t kNumNames = sizeof kNames / sizeof kNames[0];
constexpr std::uint8_t kOrange = 4;
constexpr double kDeg = 3.14159265358979323846 / 180.0;

bool parse(const std::string& s, LandmarkMap* m, SpecError* e) {
  return parseLandmarkMap(s.data(), s.size(), "LANDMARK.CFG", kNames, kNumNames, m, e);
}

// Two orange lines crossing at right angles: y = 500 and x = 600.
LandmarkMap cross() {
  LandmarkMap m;
  SpecError e;
  EXPECT_TRUE(parse("line orange -1000 500 1000 500\nline orange 600 -1000 600 1000\n", &m, &e)) << e.text;
  return m;
}

// What the camera shows of the world segment a-b from the robot's true pose (ego frame).
PlaneLine seen(const Pose2D& truth, double ax, double ay, double bx, double by, float sigma = 5.0f) {
  const Eigen::Vector2d a = truth.inverseTransform({ax, ay}), b = truth.inverseTransform({bx, by});
  PlaneLine l;
  l.a = {static_cast<float>(a.x()), static_cast<float>(a.y())};
  l.b = {static_cast<float>(b.x()), static_cast<float>(b.y())};
  l.sigma_a_mm = l.sigma_b_mm = sigma;
  return l;
}

// Dead reckoning: `steps` odometry steps of `odo_step` while the robot truly
// moves by `true_step` each, reported to the localiser as they happen.
void walk(Localiser* loc, int steps, const Pose2D& odo_step, const Pose2D& true_step, Pose2D* odo, Pose2D* truth,
          double* walked) {
  for (int i = 0; i < steps; ++i) {
    *odo = *odo * odo_step;
    *truth = *truth * true_step;
    *walked += std::hypot(odo_step.x, odo_step.y);
    loc->onOdometry(*odo, *walked);
  }
}

}  // namespace

TEST(LandmarkMap, ParsesLinesWidthAndStart) {
  LandmarkMap m;
  SpecError e;
  ASSERT_TRUE(parse("# floor tape\nline orange -1000 -500 1000 -500   # along x\n\nwidth 25\r\nstart 100 -50 90\n", &m, &e))
      << e.text;
  ASSERT_EQ(m.count, 1u);
  EXPECT_EQ(m.line[0].colour, kOrange);
  EXPECT_FLOAT_EQ(m.line[0].a.x, -1000);
  EXPECT_FLOAT_EQ(m.line[0].b.y, -500);
  EXPECT_FLOAT_EQ(m.tape_width_mm, 25);
  EXPECT_NEAR(m.start.x, 100, 1e-9);
  EXPECT_NEAR(m.start.theta, 90 * kDeg, 1e-9);
  EXPECT_EQ(m.colour_mask, 1u << kOrange);
}

TEST(LandmarkMap, BadInputNamesTheLineAndField) {
  LandmarkMap m;
  SpecError e;
  EXPECT_FALSE(parse("line orange 0 0 1000 0\nline purple 0 0 1000 0\n", &m, &e));
  EXPECT_NE(std::strstr(e.text, "LANDMARK.CFG:2: colour: \"purple\""), nullptr) << e.text;
  EXPECT_FALSE(parse("line orange 0 0 1e3x 0\n", &m, &e));
  EXPECT_NE(std::strstr(e.text, "LANDMARK.CFG:1: x2: \"1e3x\" is not a number"), nullptr) << e.text;
  EXPECT_FALSE(parse("line orange 0 0 1000\n", &m, &e));
  EXPECT_NE(std::strstr(e.text, ":1: \"line\" takes"), nullptr) << e.text;
  EXPECT_FALSE(parse("line orange 0 0 50 0\n", &m, &e));
  EXPECT_NE(std::strstr(e.text, "shorter than 100 mm"), nullptr) << e.text;
  EXPECT_FALSE(parse("beacon orange 0 0\n", &m, &e));
  EXPECT_NE(std::strstr(e.text, ":1: unknown record \"beacon\""), nullptr) << e.text;
  EXPECT_FALSE(parse("width 20\n", &m, &e));
  EXPECT_NE(std::strstr(e.text, "no \"line\" record"), nullptr) << e.text;
  EXPECT_FALSE(parse("line orange 0 0 1000 0\nstart 0 0\n", &m, &e));
  EXPECT_NE(std::strstr(e.text, ":2: \"start\" takes"), nullptr) << e.text;
  EXPECT_FALSE(parse("line unclassified 0 0 1000 0\n", &m, &e));   // class 0 is no colour
  // A failed parse leaves the map it was given alone.
  LandmarkMap keep = cross();
  EXPECT_FALSE(parse("line orange 0 0\n", &keep, &e));
  EXPECT_EQ(keep.count, 2u);
}

TEST(Localiser, AFloorLineTakesOutTheWalksHeadingDrift) {
  Localiser loc;
  loc.setMap(cross());
  // Odometry says straight along +x; the robot truly turned 6 deg while it walked 600 mm.
  Pose2D truth, odo;
  loc.onOdometry(odo, 0.0);
  double walked = 0;
  walk(&loc, 60, Pose2D(10.0, 0.0, 0.0), Pose2D(10.0, 0.0, 0.1 * kDeg), &odo, &truth, &walked);
  const double sigma_before = loc.headingSigma();
  EXPECT_GT(sigma_before, 2.0 * kDeg);   // the walk made it uncertain
  EXPECT_NEAR(angleDiff(loc.robot().theta, truth.theta), -6.0 * kDeg, 1e-6);   // dead reckoning alone
  // A piece of the y = 500 line ahead and to the left, in 40 frames (the
  // estimate is never taken as surer than LocaliserParams::min_sigma_*, so
  // each frame moves it part of the way).
  for (int k = 0; k < 40; ++k)
    EXPECT_TRUE(loc.observe(seen(truth, 700.0 + 5 * (k % 20), 500.0, 1000.0 + 5 * (k % 20), 500.0), kOrange, odo, 1000));
  EXPECT_NEAR(angleDiff(loc.robot().theta, truth.theta), 0.0, 0.6 * kDeg);
  EXPECT_NEAR(loc.robot().y, truth.y, 8.0);   // the offset from the line
  EXPECT_LT(loc.headingSigma(), 0.5 * sigma_before);
  // The correction maps the odometry pose onto the truth.
  const Pose2D w = loc.worldFromOdom() * odo;
  EXPECT_NEAR(angleDiff(w.theta, truth.theta), 0.0, 0.6 * kDeg);
  EXPECT_TRUE(loc.fresh(2000));
  EXPECT_FALSE(loc.fresh(1000 + loc.params().fresh_us + 1));
  EXPECT_EQ(loc.counters().accepted, 40u);
}

TEST(Localiser, TheWalksGainErrorsWidenItWithTheDistanceNotItsSquareRoot) {
  // Walking sideways turns the body (hal/ers7/robot.h: 0.5 mrad per mm, a
  // gain error that lasts the walk): 400 mm to the left in 10 mm steps,
  // odometry saying no turn, the robot truly turning 10 deg.  The localiser
  // must hold that as likely (a random walk per step would be sure to a few
  // degrees and refuse the lines that show the truth), then take it out.
  Localiser loc;
  loc.setMap(cross());
  Pose2D truth, odo;
  loc.onOdometry(odo, 0.0);
  double walked = 0;
  walk(&loc, 40, Pose2D(0.0, 10.0, 0.0), Pose2D(0.0, 10.0, 0.25 * kDeg), &odo, &truth, &walked);
  EXPECT_GT(loc.headingSigma(), 0.9 * loc.params().heading_per_mm_sideways * 400.0);
  for (int k = 0; k < 40; ++k)
    EXPECT_TRUE(loc.observe(seen(truth, 300.0 + 5 * (k % 20), 500.0, 600.0 + 5 * (k % 20), 500.0), kOrange, odo, 1000))
        << k;
  EXPECT_NEAR(angleDiff(loc.robot().theta, truth.theta), 0.0, 1.0 * kDeg);
  // Turning in place: 8 % of the angle, however finely odometry reports it.
  loc.reset(Pose2D(), odo, 10.0, 0.01);
  walk(&loc, 90, Pose2D(0.0, 0.0, 1.0 * kDeg), Pose2D(0.0, 0.0, 1.0 * kDeg), &odo, &truth, &walked);
  EXPECT_GT(loc.headingSigma(), 0.9 * loc.params().heading_per_rad * 90.0 * kDeg);
}

TEST(Localiser, TwoLinesAtRightAnglesFixThePosition) {
  Localiser loc;
  LandmarkMap m = cross();
  m.start = Pose2D(0, 0, 0);
  loc.setMap(m, 60.0, 0.05);
  // The robot truly stands 40 mm ahead and 30 mm right of where odometry starts it.
  const Pose2D truth(40.0, -30.0, 2.0 * kDeg), odo;
  loc.onOdometry(odo, 0.0);
  for (int k = 0; k < 20; ++k) {
    EXPECT_TRUE(loc.observe(seen(truth, 200.0, 500.0, 500.0, 500.0), kOrange, odo, 10));
    EXPECT_TRUE(loc.observe(seen(truth, 600.0, -100.0, 600.0, 200.0), kOrange, odo, 10));
  }
  EXPECT_NEAR(loc.robot().x, 40.0, 6.0);
  EXPECT_NEAR(loc.robot().y, -30.0, 6.0);
  EXPECT_NEAR(angleDiff(loc.robot().theta, truth.theta), 0.0, 0.5 * kDeg);
}

TEST(Localiser, RefusesSegmentsNoMapLineExplains) {
  Localiser loc;
  loc.setMap(cross(), 20.0, 0.03);
  const Pose2D odo;
  loc.onOdometry(odo, 0.0);
  // 150 mm off the y = 500 line: far outside the 20 mm / 1.7 deg the robot is sure of.
  EXPECT_FALSE(loc.observe(seen(odo, 200.0, 650.0, 500.0, 650.0), kOrange, odo, 10));
  // The right place but another colour (a box's pink tape).
  EXPECT_FALSE(loc.observe(seen(odo, 200.0, 500.0, 500.0, 500.0), 5, odo, 10));
  // Across the line, not along it.
  EXPECT_FALSE(loc.observe(seen(odo, 300.0, 420.0, 320.0, 650.0), kOrange, odo, 10));
  // Too short to carry a heading.
  EXPECT_FALSE(loc.observe(seen(odo, 200.0, 500.0, 240.0, 500.0), kOrange, odo, 10));
  EXPECT_EQ(loc.counters().accepted, 0u);
  EXPECT_EQ(loc.counters().rejected, 2u);
  EXPECT_EQ(loc.counters().short_, 1u);
  EXPECT_FALSE(loc.fresh(10));
  EXPECT_NEAR(loc.robot().x, 0.0, 1e-9);
  EXPECT_NEAR(loc.robot().theta, 0.0, 1e-9);
}

TEST(Localiser, ASegmentTwoParallelLinesExplainIsNotUsed) {
  // Lines y = 500 and y = 800; the robot truly at the origin.  Unsure by
  // 200 mm, a segment on y = 500 could as well be y = 800 seen by a robot
  // 300 mm further left: neither line is taken.  Sure to 20 mm, it is.
  LandmarkMap m;
  SpecError e;
  ASSERT_TRUE(parse("line orange -1000 500 1000 500\nline orange -1000 800 1000 800\n", &m, &e)) << e.text;
  Localiser loc;
  loc.setMap(m, 200.0, 0.03);
  const Pose2D odo;
  loc.onOdometry(odo, 0.0);
  loc.reset(Pose2D(0.0, 150.0, 0.0), odo, 200.0, 0.03);   // believed halfway between the two explanations
  EXPECT_FALSE(loc.observe(seen(odo, 200.0, 500.0, 500.0, 500.0), kOrange, odo, 10));
  EXPECT_EQ(loc.counters().ambiguous, 1u);
  EXPECT_EQ(loc.counters().rejected, 0u);
  EXPECT_NEAR(loc.robot().y, 150.0, 1e-9);
  loc.reset(Pose2D(0.0, 30.0, 0.0), odo, 20.0, 0.03);
  EXPECT_TRUE(loc.observe(seen(odo, 200.0, 500.0, 500.0, 500.0), kOrange, odo, 20));
  EXPECT_LT(std::fabs(loc.robot().y), 30.0);
}

TEST(Localiser, AViewTakenBeforeTheLatestOdometryIsPlacedWhereTheRobotWasThen) {
  Localiser loc;
  loc.setMap(cross(), 20.0, 0.03);
  Pose2D odo;
  loc.onOdometry(odo, 0.0);
  const Pose2D at_exposure = odo;
  // The view arrives after the robot turned 20 deg on the spot.
  odo = Pose2D(0.0, 0.0, 20.0 * kDeg);
  loc.onOdometry(odo, 0.0);
  EXPECT_TRUE(loc.observe(seen(at_exposure, 200.0, 500.0, 500.0, 500.0), kOrange, at_exposure, 10));
  EXPECT_NEAR(loc.robot().theta, 20.0 * kDeg, 0.3 * kDeg);
  EXPECT_NEAR(loc.robot().x, 0.0, 3.0);
}

TEST(Localiser, LinesItKeepsRefusingWidenItUntilTheyCatchItAgain) {
  // A slip: the robot truly stands 120 mm and 8 deg from where odometry says.
  Localiser loc;
  loc.setMap(cross(), 10.0, 0.01);
  const Pose2D odo, truth(0.0, 120.0, 8.0 * kDeg);
  loc.onOdometry(odo, 0.0);
  int accepted = 0;
  for (int k = 0; k < 200; ++k)
    accepted += loc.observe(seen(truth, 150.0 + (k % 10) * 10, 500.0, 500.0 + (k % 10) * 10, 500.0), kOrange, odo, 10) ? 1 : 0;
  EXPECT_GE(loc.counters().widened, 1u);
  EXPECT_GT(accepted, 100);
  EXPECT_NEAR(angleDiff(loc.robot().theta, truth.theta), 0.0, 1.0 * kDeg);
  EXPECT_NEAR(loc.robot().y, truth.y, 15.0);
}

TEST(LandmarkMap, LoadsFromAFileAndNamesAMissingOne) {
  const std::string path = ::testing::TempDir() + "LANDMARK.CFG";
  std::FILE* f = std::fopen(path.c_str(), "wb");
  ASSERT_NE(f, nullptr);
  std::fputs("line orange 0 -500 0 500\nwidth 40\n", f);
  std::fclose(f);
  LandmarkMap m;
  SpecError e;
  ASSERT_TRUE(loadLandmarkMap(path.c_str(), kNames, kNumNames, &m, &e)) << e.text;
  EXPECT_EQ(m.count, 1u);
  EXPECT_FLOAT_EQ(m.tape_width_mm, 40);
  EXPECT_FALSE(loadLandmarkMap("/nonexistent/LANDMARK.CFG", kNames, kNumNames, &m, &e));
  EXPECT_NE(std::strstr(e.text, "/nonexistent/LANDMARK.CFG: cannot open the landmark map"), nullptr) << e.text;
  std::remove(path.c_str());
}
