// The set-up the OPEN-R objects run in DoInit (firmware/setup): a stick's
// OPEN-R/MW/DATA directory, written here file by file, configures the
// vision and cognition objects, and every bad file is named and refused.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cstdio>
#include <fstream>
#include <memory>
#include <string>

#include "firmware/setup/stick_setup.h"

namespace hakobu::setup {
namespace {

const char* const kClasses[] = {"unclassified", "orange", "pink", "blue", "yellow"};

class StickSetup : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = ::testing::TempDir() + "hakobu_stick_" + ::testing::UnitTest::GetInstance()->current_test_info()->name();
    ::mkdir(dir_.c_str(), 0755);   // exists already when a test runs twice
    for (const char* f : {kColourTableFile, kColourClassesFile, kTargetFile, kLandmarkFile, kWalkCalFile})
      std::remove((dir_ + "/" + f).c_str());
  }
  void write(const char* name, const std::string& text) {
    std::ofstream(dir_ + "/" + name, std::ios::binary) << text;
  }
  // A table whose only non-background cell is pink, at (Y, U, V) = (120, 200, 220).
  void writeTable() {
    auto t = std::make_unique<vision::ColorTable>();
    vision::ColorClass cls[5] = {};
    for (int i = 0; i < 5; ++i) {
      std::snprintf(cls[i].name, sizeof cls[i].name, "%s", kClasses[i]);
      cls[i].min_area = 10;
    }
    ASSERT_TRUE(t->setClasses(cls, 5));
    t->cells()[vision::ColorTable::cellOf(120, 200, 220)] = 2;
    vision::LoadError e;
    ASSERT_TRUE(t->writeTm((dir_ + "/" + kColourTableFile).c_str(), e)) << e.text;
    ASSERT_TRUE(t->writeCol((dir_ + "/" + kColourClassesFile).c_str(), e)) << e.text;
  }
  std::string logText(const SetupLog& log) const {
    std::string s;
    for (std::size_t i = 0; i < log.size(); ++i) s += std::string(log.line(i)) + "\n";
    return s;
  }
  std::string dir_;
};

TEST_F(StickSetup, TheVisionObjectSegmentsWithTheSticksColourTable) {
  writeTable();
  vision::VisionObject vision;
  SetupLog log;
  ASSERT_TRUE(setUpVision(vision, dir_.c_str(), &log)) << logText(log);
  ASSERT_NE(vision.colorTable(), nullptr);
  EXPECT_EQ(vision.colorTable()->lookup(120, 200, 220), 2);
  EXPECT_EQ(vision.colorTable()->lookup(120, 100, 100), 0);
  EXPECT_STREQ(vision.colorTable()->colorClass(2).name, "pink");
  EXPECT_EQ(log.errors(), 0u);
}

TEST_F(StickSetup, AMissingOrBadColourTableIsNamedAndNoTableIsUsed) {
  vision::VisionObject vision;
  SetupLog log;
  EXPECT_FALSE(setUpVision(vision, dir_.c_str(), &log));
  EXPECT_EQ(vision.colorTable(), nullptr);
  EXPECT_NE(logText(log).find(dir_ + "/COLOR.TM: cannot open"), std::string::npos) << logText(log);
  writeTable();
  write(kColourClassesFile, "0 (0 0 0) \"unclassified\" 0 0.5\n1 (255 128 0) orange 10 0.5\n");
  SetupLog log2;
  EXPECT_FALSE(setUpVision(vision, dir_.c_str(), &log2));
  EXPECT_EQ(vision.colorTable(), nullptr);
  EXPECT_NE(logText(log2).find("COLOR.COL:2: field 3 (name) must be in double quotes"), std::string::npos)
      << logText(log2);
  EXPECT_EQ(log2.errors(), 1u);
}

TEST_F(StickSetup, AFailedReloadLeavesTheTableItHad) {
  writeTable();
  vision::VisionObject vision;
  SetupLog log;
  ASSERT_TRUE(setUpVision(vision, dir_.c_str(), &log)) << logText(log);
  // A good .tm with every cell orange, then a .col that fails on its last line.
  auto t = std::make_unique<vision::ColorTable>();
  vision::ColorClass cls[2] = {};
  std::snprintf(cls[0].name, sizeof cls[0].name, "unclassified");
  std::snprintf(cls[1].name, sizeof cls[1].name, "orange");
  ASSERT_TRUE(t->setClasses(cls, 2));
  for (std::size_t i = 0; i < vision::ColorTable::kCells; ++i) t->cells()[i] = 1;
  vision::LoadError e;
  ASSERT_TRUE(t->writeTm((dir_ + "/" + kColourTableFile).c_str(), e)) << e.text;
  write(kColourClassesFile, "0 (0 0 0) \"unclassified\" 0 0.5\n1 (255 128 0) \"orange\" 10 0.5\n2 (1 2 3) \"x\" y 0.5\n");
  SetupLog log2;
  EXPECT_FALSE(setUpVision(vision, dir_.c_str(), &log2));
  ASSERT_NE(vision.colorTable(), nullptr);
  EXPECT_EQ(vision.colorTable()->lookup(120, 200, 220), 2);
  EXPECT_EQ(vision.colorTable()->lookup(120, 100, 100), 0);
  EXPECT_EQ(vision.colorTable()->numClasses(), 5);
  EXPECT_STREQ(vision.colorTable()->colorClass(2).name, "pink");
  EXPECT_NE(logText(log2).find("COLOR.COL:3: field 4 (minArea) is not a number; the table it had is kept"),
            std::string::npos)
      << logText(log2);
}

TEST_F(StickSetup, WithoutATargetFileCognitionRunsTheDefaultTargetAndThePilot) {
  writeTable();
  cognition::CognitionObject cog;
  auto parts = std::make_unique<CognitionParts>();
  SetupLog log;
  ASSERT_TRUE(parts->setUp(cog, dir_.c_str(), &log)) << logText(log);
  EXPECT_TRUE(cog.hasTarget());
  EXPECT_TRUE(cog.hasPilot());
  EXPECT_TRUE(cog.hasProjector());
  const vision::TargetSpec d = vision::defaultTargetSpec();
  EXPECT_STREQ(parts->spec.front, d.front);
  EXPECT_EQ(parts->spec.height_mm, d.height_mm);
  // Roles by the .col names: pink (class 2) is the front line, blue the back.
  EXPECT_EQ(parts->roles.of(2), vision::LineRole::kFront);
  EXPECT_EQ(parts->roles.of(3), vision::LineRole::kBack);
  EXPECT_EQ(parts->roles.of(4), vision::LineRole::kSide);
  EXPECT_EQ(parts->roles.of(1), vision::LineRole::kNone);
  EXPECT_TRUE(parts->landmarks.empty());
  EXPECT_NE(logText(log).find("no " + dir_ + "/TARGET.CFG: the default target"), std::string::npos) << logText(log);
  EXPECT_NE(logText(log).find("no floor landmarks"), std::string::npos) << logText(log);
}

TEST_F(StickSetup, TheSticksTargetAndLandmarksAreUsed) {
  writeTable();
  // The roles swapped against the default, a taller box.
  write(kTargetFile, "{\"height_mm\":110,\"front\":\"blue\",\"back\":\"pink\",\"side\":\"orange\","
                     "\"tape_width_mm\":25,\"end_inset_mm\":10,\"edge_inset_mm\":5}\n");
  write(kLandmarkFile, "# two tapes\nline orange -1000 -500 1000 -500\nline yellow 800 -1000 800 1000\nwidth 30\n");
  cognition::CognitionObject cog;
  auto parts = std::make_unique<CognitionParts>();
  SetupLog log;
  ASSERT_TRUE(parts->setUp(cog, dir_.c_str(), &log)) << logText(log);
  EXPECT_TRUE(cog.hasTarget());
  EXPECT_EQ(parts->spec.height_mm, 110.0f);
  EXPECT_EQ(parts->roles.of(3), vision::LineRole::kFront);
  EXPECT_EQ(parts->roles.of(2), vision::LineRole::kBack);
  EXPECT_EQ(parts->roles.of(1), vision::LineRole::kSide);
  ASSERT_EQ(parts->landmarks.count, 2u);
  EXPECT_EQ(parts->landmarks.line[1].colour, 4);
  EXPECT_EQ(parts->landmarks.tape_width_mm, 30.0f);
  EXPECT_NE(logText(log).find("2 floor landmarks"), std::string::npos) << logText(log);
}

TEST_F(StickSetup, ABadTargetFileIsNamedAndTheBoxIsNotModelledWithAGuess) {
  writeTable();
  // A colour the .col does not list.
  write(kTargetFile, "{\"height_mm\":90,\"front\":\"purple\",\"back\":\"blue\",\"side\":\"yellow\","
                     "\"tape_width_mm\":20,\"end_inset_mm\":10,\"edge_inset_mm\":5}\n");
  cognition::CognitionObject cog;
  auto parts = std::make_unique<CognitionParts>();
  SetupLog log;
  EXPECT_FALSE(parts->setUp(cog, dir_.c_str(), &log));
  EXPECT_FALSE(cog.hasTarget());
  EXPECT_TRUE(cog.hasPilot());   // the Pilot still answers requests (they fail: no model)
  EXPECT_NE(logText(log).find("\"front\": colour \"purple\" is not a class in " + dir_ + "/COLOR.COL"),
            std::string::npos)
      << logText(log);
  // Not JSON at all: the file and the place.
  write(kTargetFile, "height 90\n");
  SetupLog log2;
  EXPECT_FALSE(parts->setUp(cog, dir_.c_str(), &log2));
  EXPECT_FALSE(cog.hasTarget());
  EXPECT_NE(logText(log2).find(dir_ + "/TARGET.CFG"), std::string::npos) << logText(log2);
  EXPECT_EQ(log2.errors(), 1u);
}

TEST_F(StickSetup, ABadLandmarkMapIsNamedByLineAndTheTargetStillLoads) {
  writeTable();
  write(kLandmarkFile, "line orange -1000 -500 1000 -500\nline purple 0 0 100 0\n");
  cognition::CognitionObject cog;
  auto parts = std::make_unique<CognitionParts>();
  SetupLog log;
  EXPECT_FALSE(parts->setUp(cog, dir_.c_str(), &log));
  EXPECT_TRUE(cog.hasTarget());
  EXPECT_TRUE(parts->landmarks.empty());
  EXPECT_NE(logText(log).find("LANDMARK.CFG:2: colour: \"purple\""), std::string::npos) << logText(log);
  EXPECT_EQ(log.errors(), 1u);
}

// Walkcal rows (measured forward, strafe, turn, then commanded) of a walk
// that reaches 90 % forward, 85 % backward, 80 % sideways, 110 % of a turn.
std::string walkcalRows(double forward_gain) {
  std::string t;
  char row[128];
  for (double vx : {-150.0, -75.0, 0.0, 75.0, 150.0})
    for (double vy : {-100.0, 0.0, 100.0})
      for (double w : {-1.0, 0.0, 1.0}) {
        const double fx = vx > 0 ? forward_gain * vx : 0.85 * vx;
        std::snprintf(row, sizeof row, "%.3f %.3f %.4f %.1f %.1f %.2f\n", fx, 0.8 * vy, 1.1 * w, vx, vy, w);
        t += row;
      }
  return t;
}

TEST_F(StickSetup, TheLocomotionObjectWalksWithTheSticksCalibration) {
  locomotion::LocomotionObject loco;
  SetupLog log;
  ASSERT_TRUE(setUpLocomotion(loco, dir_.c_str(), &log)) << logText(log);
  EXPECT_TRUE(loco.calibration().isIdentity());
  EXPECT_FALSE(loco.compensating());
  EXPECT_NE(logText(log).find("no " + dir_ + "/WALKCAL.TXT: the walk as commanded"), std::string::npos) << logText(log);
  write(kWalkCalFile, walkcalRows(0.9));
  SetupLog log2;
  ASSERT_TRUE(setUpLocomotion(loco, dir_.c_str(), &log2)) << logText(log2);
  EXPECT_TRUE(loco.compensating());
  const control::WalkVelocity v = loco.calibration().predict(control::WalkVelocity{100.0, 50.0, 0.5});
  EXPECT_NEAR(v.vx_mm_s, 90.0, 2.0);
  EXPECT_NEAR(v.vy_mm_s, 40.0, 1.5);
  EXPECT_NEAR(v.omega_rad_s, 0.55, 0.02);
  EXPECT_NE(logText(log2).find("walk calibration from " + dir_ + "/WALKCAL.TXT (45 rows"), std::string::npos)
      << logText(log2);
}

TEST_F(StickSetup, ABadWalkCalibrationIsNamedByLineAndTheWalkIsAsCommanded) {
  write(kWalkCalFile, "90 0 0 100 0 0\n45 0 0 50 0 x\n");
  locomotion::LocomotionObject loco;
  SetupLog log;
  EXPECT_FALSE(setUpLocomotion(loco, dir_.c_str(), &log));
  EXPECT_TRUE(loco.calibration().isIdentity());
  EXPECT_NE(logText(log).find("WALKCAL.TXT:2: field 6"), std::string::npos) << logText(log);
  // Good rows, too few to fit.
  write(kWalkCalFile, "90 0 0 100 0 0\n45 0 0 50 0 0\n");
  SetupLog log2;
  EXPECT_FALSE(setUpLocomotion(loco, dir_.c_str(), &log2));
  EXPECT_TRUE(loco.calibration().isIdentity());
  EXPECT_NE(logText(log2).find("2 rows: too few to fit"), std::string::npos) << logText(log2);
}

TEST(SetupLogTest, KeepsItsFirstLinesWhenFull) {
  SetupLog log;
  for (int i = 0; i < 20; ++i) log.add("line %d", i);
  ASSERT_EQ(log.size(), SetupLog::kMaxLines);
  EXPECT_STREQ(log.line(0), "line 0");
  EXPECT_STREQ(log.line(SetupLog::kMaxLines - 1), "line 11");
  char path[16];
  EXPECT_FALSE(stickPath("/MS/OPEN-R/MW/DATA", "LANDMARK.CFG", path, sizeof path, &log));
  EXPECT_EQ(log.errors(), 1u);
}

}  // namespace
}  // namespace hakobu::setup
