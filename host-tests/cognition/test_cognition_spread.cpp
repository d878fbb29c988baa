// The box model over a seeded spread of MuJoCo scenes (tools/sim/spread.h),
// rendered into the build directory at test time and replayed through
// Vision and Cognition (tools/replay/cogeval.h, what `hakobu cogeval` runs):
// issue #5's accuracy targets.
//   - single views: median length and width error <= 5 mm, median
//     orientation error <= 2 deg, no confidently wrong orientation;
//   - merging a look-around: length and width better than the look-around's
//     own median single view, orientation about it (a per-scene bias), at
//     least as good in most look-arounds;
//   - close behind the box (push positions, the box partly in view): no
//     confident wrong size and no confidently wrong orientation, single or
//     merged.
// HAKOBU_SPREAD_SCENES scales the scene count (the sanitizer build defaults
// to fewer: it renders and replays several times slower).
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <sys/stat.h>

#include "tools/replay/cogeval.h"
#include "tools/sim/spread.h"
#include "tools/sim/stack.h"

using namespace hakobu;

#ifndef HAKOBU_SPREAD_SCENES_DEFAULT
#define HAKOBU_SPREAD_SCENES_DEFAULT 64
#endif

namespace {

int scenesWanted(int full) {
  int n = full;
  if (const char* e = std::getenv("HAKOBU_SPREAD_SCENES")) n = std::atoi(e);
  else n = full * HAKOBU_SPREAD_SCENES_DEFAULT / 64;
  return n < 4 ? 4 : n;
}

bool haveColourTable() {
  struct stat st;
  return ::stat(sim::defaultTmPath().c_str(), &st) == 0 && ::stat(sim::defaultColPath().c_str(), &st) == 0;
}

replay::CogEval run(const sim::SpreadOptions& o, const std::string& dir) {
  ::mkdir(dir.c_str(), 0755);
  replay::CogEval eval;
  for (const sim::SpreadScene& s : sim::makeSpread(o)) {
    char name[40];
    std::snprintf(name, sizeof name, "/scene_%03d.hlog", s.index);
    sim::recordScene(s, dir + name, o.frames_per_look, o.seed);
    eval.addLogFile(dir + name);
    std::remove((dir + name).c_str());
  }
  std::fputs(eval.report().c_str(), stdout);
  return eval;
}

}  // namespace

TEST(CognitionSpread, SingleViewsAndMergedLookAroundsMeetTheTargets) {
  if (!haveColourTable()) GTEST_SKIP() << "no colour table at " << sim::defaultTmPath();
  sim::SpreadOptions o;
  o.scenes = scenesWanted(64);
  o.push_scenes = 0;
  o.seed = 5;
  const replay::CogEval eval = run(o, "spread_views.logs");
  const replay::Summary v = replay::summarize(eval.views()), m = replay::summarize(eval.merged());
  ASSERT_GE(v.n, static_cast<std::size_t>(o.scenes));   // the box is seen in (nearly) every scene, several times
  ASSERT_GE(v.length_n, v.n / 4);
  ASSERT_GE(v.width_n, v.n / 2);
  ASSERT_GE(v.resolved, v.n / 2);
  EXPECT_LE(v.length_med, 5.0);
  EXPECT_LE(v.width_med, 5.0);
  EXPECT_LE(v.heading_med, 2.0);
  EXPECT_EQ(v.wrong, 0u) << "a confidently wrong orientation in a single view";
  ASSERT_GE(m.n, static_cast<std::size_t>(o.scenes) * 9 / 10);
  EXPECT_EQ(m.wrong, 0u) << "a confidently wrong merged orientation";
  ASSERT_GE(m.length_n, m.n / 2);
  ASSERT_GE(m.width_n, m.n / 2);
  // Merging against each look-around's own single views (same scene, same
  // robot pose): the width (lines' spacing averaged over views) is better;
  // the length is better too, as the merged front and back lines' ends are
  // precise enough to show a cut end taken for real that one view's noise
  // hides (TargetTracker: merged_end_disagree_mm); the orientation carries
  // the scene's own bias (the projection's error at this robot pose, the
  // same in every view of the look-around), which averaging views cannot
  // remove: merged is about the look-around's median single view there
  // (medians over the logs, seed 5: length 3.65 vs 4.27 mm, orientation
  // 0.81 vs 0.88 deg, width 1.22 vs 1.60 mm), asserted with that margin; and
  // in most look-arounds merging is at least as good as their median single
  // view (length 30 of 49, orientation 39 of 62, width 44 of 61).
  const replay::PairedSummary p = replay::comparePerLog(eval.views(), eval.merged());
  std::printf("paired medians: length merged %.2f vs single %.2f mm (%zu of %zu), width %.2f vs %.2f mm, "
              "orientation %.3f vs %.3f deg\n",
              p.length.merged_med, p.length.single_med, p.length.wins, p.length.n, p.width.merged_med,
              p.width.single_med, p.heading.merged_med, p.heading.single_med);
  ASSERT_GE(p.width.n, m.n / 2);
  ASSERT_GE(p.length.n, m.n / 2);
  // The paired medians are statistics of the whole set.  The sanitizer
  // build records a quarter of the scenes (HAKOBU_SPREAD_SCENES_DEFAULT) to
  // check memory and undefined behaviour; over its 15 look-arounds the
  // orientation's median is within noise of the single views' (seed 5,
  // 16 scenes: 0.476 vs 0.447 deg, 7 of 15), so the comparison is asserted
  // on the full 64-scene set only.
  if (o.scenes >= 64) {
    EXPECT_LT(p.width.merged_med, 0.9 * p.width.single_med) << "merging must beat the look-around's single views";
    EXPECT_LT(p.length.merged_med, p.length.single_med) << "merging must beat the look-around's single views";
    EXPECT_LE(p.heading.merged_med, 1.05 * p.heading.single_med);
    EXPECT_GT(2 * p.length.wins, p.length.n);
    EXPECT_GT(2 * p.width.wins, p.width.n);
    EXPECT_GT(2 * p.heading.wins, p.heading.n);
  } else {
    std::printf("paired comparison not asserted on a %d-scene subset (the full set is 64)\n", o.scenes);
  }
  EXPECT_LE(m.heading_med, 2.0);
  EXPECT_LT(m.heading_p95, v.heading_p95) << "merging must at least cut the tail";
  EXPECT_LT(m.centre_med, v.centre_med);
}

TEST(CognitionSpread, PushPositionsGiveNoConfidentWrongModel) {
  if (!haveColourTable()) GTEST_SKIP() << "no colour table at " << sim::defaultTmPath();
  sim::SpreadOptions o;
  o.scenes = 0;
  o.push_scenes = scenesWanted(24);
  o.seed = 7;
  const replay::CogEval eval = run(o, "spread_push.logs");
  const replay::Summary v = replay::summarize(eval.views()), m = replay::summarize(eval.merged());
  ASSERT_GE(v.n, static_cast<std::size_t>(o.push_scenes));
  EXPECT_EQ(v.wrong, 0u);
  EXPECT_EQ(v.length_bad, 0u) << "a single view measured a wrong length close up";
  EXPECT_EQ(v.width_bad, 0u) << "a single view measured a wrong width close up";
  ASSERT_GE(m.n, static_cast<std::size_t>(o.push_scenes) * 9 / 10);
  EXPECT_EQ(m.wrong, 0u);
  EXPECT_EQ(m.length_bad, 0u);
  EXPECT_EQ(m.width_bad, 0u);
  if (m.width_n) {
    EXPECT_LE(m.width_med, 5.0);
  }
  if (m.length_n) {
    EXPECT_LE(m.length_med, 5.0);
  }
  EXPECT_LE(m.centre_med, 15.0);
}

// Mesa's OSMesa keeps allocations past exit (as in host-tests/sim).
extern "C" const char* __lsan_default_suppressions() { return "leak:libOSMesa\n"; }
