// Line extraction on synthetic frames with exact truth: endpoint accuracy,
// width, validity of each end, bridging, crossings, no allocation.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "hal/ers7/robot.h"
#include "host-tests/vision/alloc_count.h"
#include "host-tests/vision/line_rig.h"
#include "host-tests/vision/render.h"
#include "vision/fixed_math.h"
#include "vision/lines.h"

using namespace hakobu;
using namespace hakobu::vision;
using vtest::Scene;
using vtest::TruthLine;

namespace {

using Rig = vtest::LineRig;

double px(std::int32_t q8) { return q8 / 256.0; }

// Either way round: a near-vertical line's "smaller x" end may flip with noise.
double endError(const Line& l, const TruthLine& t) {
  const double e1 = std::hypot(px(l.x1_q8) - t.x1, px(l.y1_q8) - t.y1);
  const double e2 = std::hypot(px(l.x2_q8) - t.x2, px(l.y2_q8) - t.y2);
  const double f1 = std::hypot(px(l.x2_q8) - t.x1, px(l.y2_q8) - t.y1);
  const double f2 = std::hypot(px(l.x1_q8) - t.x2, px(l.y1_q8) - t.y2);
  return std::min(std::max(e1, e2), std::max(f1, f2));
}

// The detected line of the truth's colour whose ends are nearest.
const Line* match(const LineBuffers& b, const TruthLine& t) {
  const Line* best = nullptr;
  double best_e = 1e9;
  for (std::uint32_t i = 0; i < b.num_lines; ++i) {
    if (b.lines[i].color != t.color) continue;
    const double e = endError(b.lines[i], t);
    if (e < best_e) {
      best_e = e;
      best = &b.lines[i];
    }
  }
  return best;
}

std::string describe(const LineBuffers& b) {
  std::string s;
  char buf[200];
  for (std::uint32_t i = 0; i < b.num_lines; ++i) {
    const Line& l = b.lines[i];
    std::snprintf(buf, sizeof buf, "  c%d (%.2f,%.2f)-(%.2f,%.2f) w %.2f e%d/%d f%d n%u\n", l.color, px(l.x1_q8),
                  px(l.y1_q8), px(l.x2_q8), px(l.y2_q8), px(l.width_q8), int(l.end1), int(l.end2), l.flags,
                  l.pixels);
    s += buf;
  }
  return s;
}

}  // namespace

TEST(FixedMath, AtanSinCosSqrt) {
  for (int a = -12800; a <= 12800; a += 97) {
    std::int32_t c, s;
    fx::sinCosQ14(a, c, s);
    EXPECT_NEAR(c / 16384.0, std::cos(a / 4096.0), 2e-4) << a;
    EXPECT_NEAR(s / 16384.0, std::sin(a / 4096.0), 2e-4) << a;
    const std::int32_t back = fx::atan2Q12(s, c);
    EXPECT_NEAR(back, a, 3) << a;
  }
  EXPECT_EQ(fx::atan2Q12(0, -5), 12868);
  EXPECT_NEAR(fx::atan2Q12(-1000000000000LL, 1), -6434, 2);
  for (std::uint64_t v : {0ull, 1ull, 2ull, 3ull, 4ull, 99ull, 100ull, 1ull << 40, (1ull << 62) + 12345})
    EXPECT_EQ(fx::isqrt64(v), static_cast<std::uint32_t>(std::floor(std::sqrt(static_cast<long double>(v)))));
}

TEST(Lines, BoxTopEndpointsWithinOnePixelClean) {
  auto rig = std::make_unique<Rig>();
  const double scales[] = {0.7, 1.0, 1.5};
  const double angles[] = {0.0, 0.35, -0.8, 1.2, 2.6};
  double worst = 0;
  int tested = 0;
  for (double sc : scales)
    for (double an : angles) {
      const Scene s = vtest::boxScene(104, 80, sc, an);
      if (!vtest::allInside(s, 3)) continue;
      ++tested;
      rig->run(s, 0);
      for (const TruthLine& t : s.truth) {
        const Line* l = match(rig->lines, t);
        ASSERT_NE(l, nullptr) << "scale " << sc << " angle " << an << " colour " << t.color << "\n"
                              << describe(rig->lines);
        const double e = endError(*l, t);
        worst = std::max(worst, e);
        EXPECT_LE(e, 1.0) << "scale " << sc << " angle " << an << " colour " << t.color << "\n"
                          << describe(rig->lines);
        EXPECT_NEAR(px(l->width_q8), t.width, 1.1) << describe(rig->lines);
        EXPECT_EQ((l->flags & Line::kValid1) != 0, t.valid1) << "scale " << sc << " angle " << an << "\n"
                                                           << describe(rig->lines);
        EXPECT_EQ((l->flags & Line::kValid2) != 0, t.valid2) << "scale " << sc << " angle " << an << "\n"
                                                           << describe(rig->lines);
      }
      EXPECT_EQ(rig->lines.num_lines, s.truth.size()) << describe(rig->lines);
    }
  EXPECT_GE(tested, 12);
  std::printf("worst clean endpoint error %.3f px over %d frames\n", worst, tested);
}

TEST(Lines, BoxTopEndpointsWithinTwoPixelsNoisy) {
  auto rig = std::make_unique<Rig>();
  const double scales[] = {0.8, 1.3};
  const double angles[] = {0.2, -0.6, 1.4};
  double worst = 0;
  std::uint32_t seed = 11;
  for (double sc : scales)
    for (double an : angles) {
      const Scene s = vtest::boxScene(100, 82, sc, an);
      ASSERT_TRUE(vtest::allInside(s, 3));
      rig->run(s, 24, seed++);
      for (const TruthLine& t : s.truth) {
        const Line* l = match(rig->lines, t);
        ASSERT_NE(l, nullptr) << describe(rig->lines);
        const double e = endError(*l, t);
        worst = std::max(worst, e);
        EXPECT_LE(e, 2.0) << "scale " << sc << " angle " << an << " colour " << t.color << "\n"
                          << describe(rig->lines);
      }
    }
  std::printf("worst noisy endpoint error %.3f px\n", worst);
}

TEST(Lines, ThinFarLineTwoPixels) {
  auto rig = std::make_unique<Rig>();
  Scene s;
  s.background = vtest::prototype(vtest::kSurface);
  vtest::addTape(s, 30.3, 40.6, 170.8, 95.2, 2.0, 2.0, vtest::kPink, true, true);
  vtest::addTape(s, 40.5, 130.2, 180.1, 128.7, 2.0, 2.0, vtest::kBlue, true, true);
  rig->run(s, 0);
  ASSERT_EQ(rig->lines.num_lines, 2u) << describe(rig->lines);
  for (const TruthLine& t : s.truth) {
    const Line* l = match(rig->lines, t);
    ASSERT_NE(l, nullptr);
    EXPECT_LE(endError(*l, t), 1.0) << describe(rig->lines);
    EXPECT_NEAR(px(l->width_q8), 2.0, 0.5) << describe(rig->lines);
    EXPECT_EQ(l->flags & 3, 3) << describe(rig->lines);
    EXPECT_LT(l->residual_q8, 256);
  }
}

TEST(Lines, ThickNearLineWithPerspective) {
  auto rig = std::make_unique<Rig>();
  Scene s;
  s.background = vtest::prototype(vtest::kSurface);
  vtest::addTape(s, 20.0, 120.0, 185.0, 60.0, 22.0, 12.0, vtest::kOrange, true, true);
  rig->run(s, 0);
  ASSERT_EQ(rig->lines.num_lines, 1u) << describe(rig->lines);
  const Line* l = match(rig->lines, s.truth[0]);
  EXPECT_LE(endError(*l, s.truth[0]), 1.0) << describe(rig->lines);
  EXPECT_NEAR(px(l->width_q8), 17.0, 1.0) << describe(rig->lines);
  const double angle = std::atan2(60.0 - 120.0, 185.0 - 20.0);
  EXPECT_NEAR(l->angle_q12 / 4096.0, angle, 0.01);
}

// The table of validity cases: every end judged as the truth says.
TEST(Lines, ValidityCases) {
  struct Case {
    const char* name;
    Scene scene;
    EndState want1, want2;   // of the pink line
    bool bridged;
  };
  std::vector<Case> cases;
  using namespace vtest;
  const Yuv surface = prototype(kSurface);
  auto base = [&]() {
    Scene s;
    s.background = surface;
    return s;
  };
  {  // free ends
    Scene s = base();
    addTape(s, 40, 60, 160, 90, 6, 6, kPink, true, true);
    cases.push_back({"free", s, EndState::kFree, EndState::kFree, false});
  }
  {  // runs off the left border
    Scene s = base();
    addTape(s, -20, 60, 150, 100, 6, 6, kPink, false, true);
    s.truth[0].x1 = 0;   // visible end
    cases.push_back({"border left", s, EndState::kBorder, EndState::kFree, false});
  }
  {  // runs off the bottom border
    Scene s = base();
    addTape(s, 60, 40, 120, 175, 6, 6, kPink, true, false);
    cases.push_back({"border bottom", s, EndState::kFree, EndState::kBorder, false});
  }
  {  // shadow (unclassified) over end 1
    Scene s = base();
    addTape(s, 40, 60, 160, 90, 6, 6, kPink, false, true);
    s.polys.push_back(quad(10, 30, 60, 30, 60, 110, 10, 110, kShadow));
    cases.push_back({"shadow on end 1", s, EndState::kOccluded, EndState::kFree, false});
  }
  {  // another class's region over end 2
    Scene s = base();
    addTape(s, 40, 60, 160, 90, 6, 6, kPink, true, false);
    s.polys.push_back(quad(150, 50, 200, 50, 200, 130, 150, 130, prototype(kBlue)));
    cases.push_back({"blue region on end 2", s, EndState::kFree, EndState::kOccluded, false});
  }
  {  // another line ends it (T junction with an orange line)
    Scene s = base();
    addTape(s, 40, 60, 150, 60, 6, 6, kPink, true, false);
    addTape(s, 153, 20, 153, 120, 6, 6, kOrange, true, true);
    cases.push_back({"other line at end 2", s, EndState::kFree, EndState::kOccluded, false});
  }
  {  // a crossing line slanted by perspective ends it: near the end its edge
     // flanks one side of the line, deeper in only the surface does (the
     // box's side line cutting the front line, the rest out of the image)
    Scene s = base();
    addTape(s, 40, 63, 150, 63, 6, 6, kPink, true, false);
    s.polys.push_back(tape(115, 10, 185, 120, 12, 12, prototype(kOrange)));
    s.truth[0].x2 = 141.6;   // visible end: the orange tape's left edge
    cases.push_back({"slanted line at end 2", s, EndState::kFree, EndState::kOccluded, false});
  }
  {  // occluder across the middle: one segment bridged, both ends free
    Scene s = base();
    addTape(s, 30, 50, 180, 110, 6, 6, kPink, true, true);
    s.polys.push_back(tape(100, 20, 110, 140, 10, 10, prototype(kOrange)));
    cases.push_back({"bridged under an orange line", s, EndState::kFree, EndState::kFree, true});
  }
  {  // shadow gap
    Scene s = base();
    addTape(s, 30, 100, 180, 70, 5, 5, kPink, true, true);
    s.polys.push_back(quad(95, 0, 112, 0, 112, 160, 95, 160, kShadow));
    cases.push_back({"bridged across a shadow", s, EndState::kFree, EndState::kFree, true});
  }
  auto rig = std::make_unique<Rig>();
  for (const Case& c : cases) {
    rig->run(c.scene, 0);
    int pink = 0;
    const Line* l = nullptr;
    for (std::uint32_t i = 0; i < rig->lines.num_lines; ++i)
      if (rig->lines.lines[i].color == vtest::kPink) {
        ++pink;
        l = &rig->lines.lines[i];
      }
    ASSERT_EQ(pink, 1) << c.name << "\n" << describe(rig->lines);
    EXPECT_EQ(l->end1, c.want1) << c.name << "\n" << describe(rig->lines);
    EXPECT_EQ(l->end2, c.want2) << c.name << "\n" << describe(rig->lines);
    EXPECT_EQ((l->flags & Line::kBridged) != 0, c.bridged) << c.name << "\n" << describe(rig->lines);
    EXPECT_EQ((l->flags & Line::kValid1) != 0, c.want1 == EndState::kFree) << c.name;
    EXPECT_EQ((l->flags & Line::kValid2) != 0, c.want2 == EndState::kFree) << c.name;
    if (c.want1 == EndState::kFree) {
      const TruthLine& t = c.scene.truth[0];
      EXPECT_LE(std::hypot(px(l->x1_q8) - t.x1, px(l->y1_q8) - t.y1), 1.0) << c.name << describe(rig->lines);
    }
    if (c.want2 == EndState::kFree) {
      const TruthLine& t = c.scene.truth[0];
      EXPECT_LE(std::hypot(px(l->x2_q8) - t.x2, px(l->y2_q8) - t.y2), 1.0) << c.name << describe(rig->lines);
    }
  }
}

TEST(Lines, CrossingLinesOfOneColour) {
  auto rig = std::make_unique<Rig>();
  using namespace vtest;
  for (double tilt : {0.0, 0.3}) {
    Scene s;
    s.background = prototype(kSurface);
    addTape(s, 30, 30 + 40 * tilt, 180, 130, 6, 6, kPink, true, true);
    addTape(s, 40, 140, 170, 20 + 30 * tilt, 5, 5, kPink, true, true);
    rig->run(s, 0);
    ASSERT_EQ(rig->lines.num_lines, 2u) << describe(rig->lines);
    for (const TruthLine& t : s.truth) {
      const Line* l = match(rig->lines, t);
      EXPECT_LE(endError(*l, t), 1.0) << describe(rig->lines);
      EXPECT_EQ(l->flags & 3, 3) << describe(rig->lines);
    }
  }
}

TEST(Lines, NoHeapAllocationPerFrame) {
  auto rig = std::make_unique<Rig>();
  const Scene s = vtest::boxScene(104, 80, 1.2, 0.4);
  rig->run(s, 16);   // warm-up (static tables)
  const long before = vtest::allocationCount();
  for (int i = 0; i < 5; ++i) {
    segment(rig->table, bandView(rig->frame.data()), rig->seg);
    extractLines(rig->seg, rig->table, rig->params, rig->lines);
  }
  EXPECT_EQ(vtest::allocationCount() - before, 0);
  EXPECT_EQ(rig->lines.num_lines, 3u);
}
