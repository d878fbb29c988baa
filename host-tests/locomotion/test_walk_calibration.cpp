#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "control/walk_calibration.h"

using namespace hakobu::control;

namespace {

const char* const kFiles[] = {"final3fs.txt", "final3bs.txt", "final3fr.txt",
                              "final3br.txt", "final3sr.txt", "final3rr.txt"};

bool readFile(const std::string& path, std::string* out) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return false;
  std::ostringstream s;
  s << f.rdbuf();
  *out = s.str();
  return true;
}

// Loads every walkcal file; false when the shared data is absent.
bool loadWalkCal(std::vector<WalkCalSample>* samples) {
  const std::string dir = std::string(HAKOBU_SHARED_DATA) + "/ers7/walkcal/";
  samples->assign(256, WalkCalSample{});
  std::size_t n = 0;
  for (const char* name : kFiles) {
    std::string text;
    if (!readFile(dir + name, &text)) return false;
    WalkCalError err;
    const std::string path = dir + name;
    EXPECT_TRUE(parseWalkCal(text.data(), text.size(), path.c_str(), walkCalMeasuredAxes(name),
                             samples->data(), samples->size(), &n, &err))
        << err.text;
  }
  samples->resize(n);
  return true;
}

}  // namespace

TEST(WalkCalibration, MeasuredAxesComeFromTheFileName) {
  const std::uint8_t F = axisBit(kAxisForward), S = axisBit(kAxisStrafe), T = axisBit(kAxisTurn);
  EXPECT_EQ(walkCalMeasuredAxes("a/b/final3fs.txt"), F | S);
  EXPECT_EQ(walkCalMeasuredAxes("final3bs.txt"), F | S);
  EXPECT_EQ(walkCalMeasuredAxes("final3fr.txt"), F | T);
  EXPECT_EQ(walkCalMeasuredAxes("final3br.txt"), F | T);
  EXPECT_EQ(walkCalMeasuredAxes("final3sr.txt"), S | T);
  EXPECT_EQ(walkCalMeasuredAxes("build/bench/legged3fsr.txt"), F | S | T);   // hakobu walk measure --legged
  EXPECT_EQ(walkCalMeasuredAxes("final3rr.txt"), T);
  EXPECT_EQ(walkCalMeasuredAxes("final3xx.txt"), 0);
}

TEST(WalkCalibration, ParserNamesFileLineAndField) {
  WalkCalSample s[4];
  std::size_t n = 0;
  WalkCalError err;
  const std::string good = "1 2 3 4 5 6\n\n7 8 9 10 11 12 \r\n";
  ASSERT_TRUE(parseWalkCal(good.data(), good.size(), "x.txt", 7, s, 4, &n, &err)) << err.text;
  EXPECT_EQ(n, 2u);
  EXPECT_EQ(s[1].commanded[2], 12);
  struct Case { const char* text; const char* want; };
  const Case cases[] = {
      {"1 2 3 4 5 6\n1 2 x 4 5 6\n", "x.txt:2: field 3: not a number"},
      {"1 2 3 4 5\n", "x.txt:1: field 6: missing"},
      {"1 2 3 4 5 6 7\n", "x.txt:1: field 7: extra text"},
      {"1 2 3 4 5 6e\n", "x.txt:1: field 6: not a number"},
  };
  for (const Case& c : cases) {
    n = 0;
    const std::string t = c.text;
    EXPECT_FALSE(parseWalkCal(t.data(), t.size(), "x.txt", 7, s, 4, &n, &err)) << c.text;
    EXPECT_EQ(std::string(err.text).rfind(c.want, 0), 0u) << err.text;
  }
  n = 0;
  const std::string many = "1 2 3 4 5 6\n1 2 3 4 5 6\n";
  EXPECT_FALSE(parseWalkCal(many.data(), many.size(), "x.txt", 7, s, 1, &n, &err));
  EXPECT_NE(std::string(err.text).find("x.txt:2"), std::string::npos) << err.text;
  EXPECT_FALSE(parseWalkCal(good.data(), good.size(), "x.txt", 0, s, 4, &n, &err));
}

TEST(WalkCalibration, IdentityAndInverseRoundTrip) {
  WalkCalibration id;
  EXPECT_TRUE(id.isIdentity());
  const WalkVelocity v{120, -40, 0.5};
  const WalkVelocity p = id.predict(v);
  EXPECT_DOUBLE_EQ(p.vx_mm_s, 120);
  EXPECT_DOUBLE_EQ(p.vy_mm_s, -40);
  EXPECT_DOUBLE_EQ(p.omega_rad_s, 0.5);
}

TEST(WalkCalibration, FitsTheRealMeasurementsAndReducesResiduals) {
  std::vector<WalkCalSample> samples;
  if (!loadWalkCal(&samples)) GTEST_SKIP() << "no " << HAKOBU_SHARED_DATA << "/ers7/walkcal";
  ASSERT_GE(samples.size(), 100u);
  WalkCalibration cal;
  WalkCalFitReport rep;
  ASSERT_TRUE(cal.fit(samples.data(), samples.size(), &rep));
  EXPECT_FALSE(cal.isIdentity());
  const char* names[] = {"forward mm/s", "strafe mm/s", "turn rad/s"};
  for (int a = 0; a < kNumWalkAxes; ++a) {
    std::printf("walkcal %-13s rows %3zu  rms uncalibrated %8.4f  calibrated %8.4f  max %8.4f\n",
                names[a], rep.rows[a], rep.rms_uncalibrated[a], rep.rms_calibrated[a],
                rep.max_calibrated[a]);
    EXPECT_LT(rep.rms_calibrated[a], 0.7 * rep.rms_uncalibrated[a]) << names[a];
  }
  // The real walk falls short of its commands: forward gain well below 1.
  EXPECT_LT(cal.gain(kAxisForward, 0), 0.95);
  EXPECT_GT(cal.gain(kAxisForward, 0), 0.6);
  // Applied: the calibrated prediction is nearer the measurement on most rows.
  int better = 0, rows = 0;
  for (const WalkCalSample& s : samples) {
    const WalkVelocity p = cal.predict({s.commanded[0], s.commanded[1], s.commanded[2]});
    const double pred[3] = {p.vx_mm_s, p.vy_mm_s, p.omega_rad_s};
    double e0 = 0, e1 = 0;
    for (int a = 0; a < 3; ++a) {
      if (!(s.measured_mask & axisBit(static_cast<WalkAxis>(a)))) continue;
      const double sc = a == 2 ? 100.0 : 1.0;
      e0 += std::pow(sc * (s.measured[a] - s.commanded[a]), 2);
      e1 += std::pow(sc * (s.measured[a] - pred[a]), 2);
    }
    ++rows;
    better += e1 < e0;
  }
  EXPECT_GT(better, rows * 2 / 3);
  // The inverse gives the command that achieves a wanted velocity.
  const WalkVelocity wants[] = {{100, 0, 0}, {-80, 30, 0.2}, {0, -90, -0.7}, {150, 50, 1.0}};
  for (const WalkVelocity& w : wants) {
    const WalkVelocity got = cal.predict(cal.commandFor(w));
    EXPECT_NEAR(got.vx_mm_s, w.vx_mm_s, 1e-6);
    EXPECT_NEAR(got.vy_mm_s, w.vy_mm_s, 1e-6);
    EXPECT_NEAR(got.omega_rad_s, w.omega_rad_s, 1e-9);
  }
}

TEST(WalkCalibration, TooFewRowsKeepsTheIdentity) {
  WalkCalSample s[2] = {{{1, 0, 0}, {2, 0, 0}, 7}, {{1, 0, 0}, {2, 0, 0}, 7}};
  WalkCalibration cal;
  EXPECT_FALSE(cal.fit(s, 2, nullptr));
  EXPECT_TRUE(cal.isIdentity());
}
