// Telling a change of the Pilot's success rate from chance: the Wilson
// interval of a rate, McNemar's exact test on the trials two runs disagree
// on, and the trials.csv that carries a run's trials between the two.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

#include "tools/eval/compare.h"

namespace hakobu::eval {
namespace {

// A directory of its own, removed when the test ends.
class TempDir {
 public:
  TempDir() {
    char tmpl[] = "/tmp/hakobu-compare-XXXXXX";
    const char* d = ::mkdtemp(tmpl);
    path_ = d ? d : "";
  }
  ~TempDir() {
    std::error_code ec;
    if (!path_.empty()) std::filesystem::remove_all(path_, ec);
  }
  operator std::string() const { return path_; }
  std::string operator+(const char* s) const { return path_ + s; }

 private:
  std::string path_;
};

void writeFile(const std::string& path, const std::string& text) {
  std::ofstream f(path);
  f << text;
}

TrialResult trial(int index, bool success, const std::string& failure, const std::string& text) {
  TrialResult t;
  t.index = index;
  t.success = success;
  t.pilot_success = true;
  t.failure = failure;
  t.text = text;
  t.error_mm = 10.0 + index;
  t.error_deg = 0.5 * index;
  t.time_s = 30.0;
  t.cycles = 12;
  t.strokes = 3;
  t.stroke_err_mm = -7.0;
  return t;
}

// A run of the push suite with the given outcomes, written as a report's trials.csv.
std::string writeRun(const std::string& dir, std::uint64_t seed, const std::vector<bool>& outcomes) {
  SuiteResult r;
  r.suite = Suite::kPush;
  r.world = "plan-level 2-D world";
  SuiteOptions o;
  o.seed = seed;
  o.command = "hakobu eval --suite push";
  for (std::size_t i = 0; i < outcomes.size(); ++i)
    r.results.push_back(trial(static_cast<int>(i), outcomes[i], outcomes[i] ? "" : "OUT_OF_TOLERANCE", "pushed 400 mm"));
  writeFile(dir + "/trials.csv", trialsCsv(r, o));
  return dir;
}

TEST(EvalCompare, WilsonIntervalOfASuccessRate) {
  // 182 of 200 (91 %): anything from 86 % to 94 % at 95 % confidence.
  const Interval a = wilsonInterval(182, 200);
  EXPECT_NEAR(a.lo, 0.8622, 5e-4);
  EXPECT_NEAR(a.hi, 0.9423, 5e-4);
  // All or none: the interval stays inside [0, 1] and is not empty.
  const Interval all = wilsonInterval(10, 10);
  EXPECT_DOUBLE_EQ(all.hi, 1.0);
  EXPECT_NEAR(all.lo, 0.7225, 5e-4);
  const Interval none = wilsonInterval(0, 10);
  EXPECT_DOUBLE_EQ(none.lo, 0.0);
  EXPECT_NEAR(none.hi, 0.2775, 5e-4);
  // More trials, a narrower interval around the same rate.
  const Interval big = wilsonInterval(1820, 2000);
  EXPECT_LT(big.hi - big.lo, 0.5 * (a.hi - a.lo));
}

TEST(EvalCompare, McNemarExactTestOnTheTrialsThatDiffer) {
  EXPECT_NEAR(mcnemarExactP(0, 6), 0.03125, 1e-12);   // six of six one way: 2 / 2^6
  EXPECT_NEAR(mcnemarExactP(14, 10), 0.54126, 1e-5);
  EXPECT_NEAR(mcnemarExactP(27, 11), 0.013853, 1e-5);
  EXPECT_NEAR(mcnemarExactP(11, 27), mcnemarExactP(27, 11), 1e-12);
  EXPECT_DOUBLE_EQ(mcnemarExactP(3, 3), 1.0);
  EXPECT_DOUBLE_EQ(mcnemarExactP(0, 0), 1.0);
  EXPECT_GT(mcnemarExactP(400, 600), 0.0);   // large counts do not underflow to nothing
  EXPECT_LT(mcnemarExactP(400, 600), 1e-8);
}

TEST(EvalCompare, TrialsCsvRoundTripsEveryField) {
  const TempDir tmp;
  const std::string dir = tmp;
  SuiteResult r;
  r.suite = Suite::kFaults;
  r.world = "MuJoCo simulator, kinematic mode";
  SuiteOptions o;
  o.seed = 7;
  o.command = "hakobu eval --suite faults --seed 7";
  r.results.push_back(trial(0, true, "", "pushed 452 mm, turned -0.4 deg"));   // a comma in the text
  TrialResult hung = trial(1, false, "HUNG", "say \"no\"");                    // quotes in the text
  hung.hung = true;
  hung.fault = "frame drops";
  hung.error_mm = std::nan("");
  hung.strokes = -1;
  r.results.push_back(hung);
  writeFile(dir + "/trials.csv", trialsCsv(r, o));

  TrialsFile f;
  std::string error;
  ASSERT_TRUE(readTrials(dir, &f, &error)) << error;   // a report directory names its trials.csv
  EXPECT_EQ(f.suite, "faults");
  EXPECT_EQ(f.seed, 7u);
  EXPECT_EQ(f.world, "MuJoCo simulator, kinematic mode");
  EXPECT_EQ(f.command, "hakobu eval --suite faults --seed 7");
  ASSERT_EQ(f.rows.size(), 2u);
  EXPECT_TRUE(f.rows[0].success);
  EXPECT_EQ(f.rows[0].pilot_said, "success");
  EXPECT_EQ(f.rows[0].text, "pushed 452 mm, turned -0.4 deg");
  EXPECT_NEAR(f.rows[0].error_mm, 10.0, 1e-9);
  EXPECT_EQ(f.rows[0].strokes, 3);
  EXPECT_NEAR(f.rows[0].stroke_err_mm, -7.0, 1e-9);
  EXPECT_FALSE(f.rows[1].success);
  EXPECT_EQ(f.rows[1].pilot_said, "-");
  EXPECT_EQ(f.rows[1].failure, "HUNG");
  EXPECT_EQ(f.rows[1].fault, "frame drops");
  EXPECT_EQ(f.rows[1].text, "say \"no\"");
  EXPECT_TRUE(std::isnan(f.rows[1].error_mm));
  EXPECT_EQ(f.rows[1].strokes, -1);
}

TEST(EvalCompare, ABadTrialsFileIsNamedWithItsLineAndField) {
  const TempDir tmp;
  const std::string dir = tmp;
  writeRun(dir, 1, {true, false, true});
  std::ifstream in(dir + "/trials.csv");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string good_row = "1,,0,success,OUT_OF_TOLERANCE,";
  const std::size_t at = text.find(good_row);
  ASSERT_NE(at, std::string::npos) << text;
  // Row of trial 1 (line 8: five comment lines, the header, trial 0): success "maybe".
  std::string bad = text;
  bad.replace(at, good_row.size(), "1,,maybe,success,OUT_OF_TOLERANCE,");
  writeFile(dir + "/bad.csv", bad);
  TrialsFile f;
  std::string error;
  EXPECT_FALSE(readTrials(dir + "/bad.csv", &f, &error));
  EXPECT_NE(error.find(dir + "/bad.csv:8: success 'maybe'"), std::string::npos) << error;
  // A row cut short.
  writeFile(dir + "/short.csv", text.substr(0, text.rfind(",")) + "\n");
  EXPECT_FALSE(readTrials(dir + "/short.csv", &f, &error));
  EXPECT_NE(error.find(dir + "/short.csv:9: 15 fields, expected 16"), std::string::npos) << error;
  // A trial twice.
  writeFile(dir + "/twice.csv", text + text.substr(text.rfind("\n2,") + 1));
  EXPECT_FALSE(readTrials(dir + "/twice.csv", &f, &error));
  EXPECT_NE(error.find("trial 2 again (first on line 9)"), std::string::npos) << error;
  // Not a trials file at all, and no file.
  writeFile(dir + "/other.csv", "a,b,c\n");
  EXPECT_FALSE(readTrials(dir + "/other.csv", &f, &error));
  EXPECT_NE(error.find("other.csv"), std::string::npos) << error;
  EXPECT_FALSE(readTrials(dir + "/none.csv", &f, &error));
  EXPECT_NE(error.find("none.csv: cannot open"), std::string::npos) << error;
}

TEST(EvalCompare, TwoRunsAreComparedTrialByTrial) {
  const TempDir ta, tb, tc;
  const std::string a = ta, b = tb, c = tc;
  // A: trials 0-9 succeed but 8, 9. B: 1, 2, 3 fail, 8 succeeds.
  writeRun(a, 1, {true, true, true, true, true, true, true, true, false, false});
  writeRun(b, 1, {true, false, false, false, true, true, true, true, true, false});
  writeRun(c, 2, {true, true, true, true, true, true, true, true, false, false});
  TrialsFile fa, fb, fc;
  std::string error, text;
  ASSERT_TRUE(readTrials(a, &fa, &error)) << error;
  ASSERT_TRUE(readTrials(b, &fb, &error)) << error;
  ASSERT_TRUE(readTrials(c, &fc, &error)) << error;
  ASSERT_TRUE(compareTrials(fa, fb, &text, &error)) << error;
  EXPECT_NE(text.find("10 trials in both"), std::string::npos) << text;
  EXPECT_NE(text.find("8 of 10, 80.0 %"), std::string::npos) << text;
  EXPECT_NE(text.find("6 of 10, 60.0 %"), std::string::npos) << text;
  EXPECT_NE(text.find("B fails where A succeeded: 3 trials: 1 2 3\n"), std::string::npos) << text;
  EXPECT_NE(text.find("B succeeds where A failed: 1 trials: 8\n"), std::string::npos) << text;
  EXPECT_NE(text.find("p = 0.625"), std::string::npos) << text;   // 3 against 1 is chance
  EXPECT_NE(text.find("not evidence of a change"), std::string::npos) << text;
  // Runs of another seed ran other trials: refused.
  EXPECT_FALSE(compareTrials(fa, fc, &text, &error));
  EXPECT_NE(error.find("not the same trials"), std::string::npos) << error;
  EXPECT_NE(error.find("seed 2"), std::string::npos) << error;
}

TEST(EvalCompare, ALopsidedSplitIsReportedAsUnlikelyByChance) {
  const TempDir ta, tb;
  const std::string a = ta, b = tb;
  std::vector<bool> before(40, true), after(40, true);
  for (int i = 0; i < 8; ++i) after[static_cast<std::size_t>(i * 5)] = false;   // eight trials lost, none gained
  writeRun(a, 3, before);
  writeRun(b, 3, after);
  TrialsFile fa, fb;
  std::string error, text;
  ASSERT_TRUE(readTrials(a + "/trials.csv", &fa, &error)) << error;
  ASSERT_TRUE(readTrials(b + "/trials.csv", &fb, &error)) << error;
  ASSERT_TRUE(compareTrials(fa, fb, &text, &error)) << error;
  EXPECT_NE(text.find("p = 0.00781"), std::string::npos) << text;   // 2 / 2^8
  EXPECT_NE(text.find("unlikely by chance"), std::string::npos) << text;
}

TEST(EvalCompare, TheFinalErrorsAndTheBeliefSplitAreComparedTrialByTrial) {
  // The same outcomes, but B ends 1 mm nearer in eight trials and 1 mm
  // farther in two; its strokes' belief error is half A's.
  const TempDir ta, tb;
  const std::string a = ta, b = tb;
  SuiteResult ra, rb;
  ra.suite = rb.suite = Suite::kPush;
  SuiteOptions o;
  o.seed = 4;
  for (int i = 0; i < 10; ++i) {
    TrialResult x = trial(i, true, "", "pushed");
    TrialResult y = x;
    y.error_mm = x.error_mm + (i < 8 ? -1.0 : 1.0);
    y.stroke_err_mm = 0.5 * x.stroke_err_mm;
    ra.results.push_back(x);
    rb.results.push_back(y);
  }
  rb.results[9].error_mm = std::nan("");   // no number: left out
  writeFile(a + "/trials.csv", trialsCsv(ra, o));
  writeFile(b + "/trials.csv", trialsCsv(rb, o));
  TrialsFile fa, fb;
  std::string error, text;
  ASSERT_TRUE(readTrials(a, &fa, &error)) << error;
  ASSERT_TRUE(readTrials(b, &fb, &error)) << error;
  ASSERT_TRUE(compareTrials(fa, fb, &text, &error)) << error;
  EXPECT_NE(text.find("position median -1.00 mm, B nearer in 8 and A in 1 of 9 (sign test p = 0.0391)"),
            std::string::npos) << text;
  EXPECT_NE(text.find("angle median +0.00 deg, B nearer in 0 and A in 0 of 10 (sign test p = 1)"), std::string::npos)
      << text;
  EXPECT_NE(text.find("strokes 7 mm, 0.0 deg -> 4 mm, 0.0 deg"), std::string::npos) << text;
}

}  // namespace
}  // namespace hakobu::eval
