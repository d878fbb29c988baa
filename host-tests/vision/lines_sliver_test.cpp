// Regression for the SIGFPE fixed in 9c2a8a8 (vision/lines.cpp endAlong:
// the end slab held a sliver of less than 1/256 px of width, w_in == 0, and
// the area was divided by it; MuJoCo eval push seed 1 trial 14 crashed).
// The frame: a pink tape whose region continues, out of the line's band and
// back, to a small blob on the line's axis 9 px beyond its end, so the slab
// just inside the far end holds only the ramp's sliver of the tape's last
// pixels.  Found by a seeded search with a probe on that branch; before the
// fix extractLines dies with SIGFPE on it (checked by hand: lines.cpp with
// the guard removed), after it the end is not extrapolated.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "hal/ers7/robot.h"
#include "host-tests/vision/line_rig.h"
#include "host-tests/vision/render.h"
#include "vision/lines.h"

using namespace hakobu;
using namespace hakobu::vision;

TEST(LinesSliver, EndSlabWithoutWidthDoesNotDivideByZero) {
  auto rig = std::make_unique<vtest::LineRig>();
  vtest::Scene s;
  s.background = vtest::prototype(vtest::kSurface);
  const vtest::Yuv pink = vtest::prototype(vtest::kPink);
  // Corners (px) as the search printed them: the tape, the blob beyond its
  // end, and the connector (out of the band, along, and back in).
  const double q[5][8] = {
      {31.007057896501561, 81.322770167543439, 112.74239144624545, 61.626693934899279, 112.51647046941321,
       60.669685038901392, 30.601880917885598, 79.60642678754391},
      {124.35545496815649, 59.35929254021989, 127.9457502886781, 57.919415741790878, 127.77270065760122,
       57.186371653933939, 123.9175115654007, 57.504149479767726},
      {122.74240168721737, 58.867110462366817, 127.79832364871166, 75.055760958612012, 130.58648680783412,
       74.18498205386598, 125.53056484633983, 57.996331557620799},
      {128.85685110589156, 73.19895289912057, 106.34741643097395, 78.512752479213376, 107.01852467573663,
       81.355589693450227, 129.52795935065421, 76.041790113357422},
      {108.14117167223002, 79.852458647730856, 107.17985136752694, 62.697196022894559, 104.26344912977748,
       62.86062090009645, 105.22476943448056, 80.015883524932747}};
  for (const auto& p : q) s.polys.push_back(vtest::quad(p[0], p[1], p[2], p[3], p[4], p[5], p[6], p[7], pink));
  rig->run(s, 0, 1);   // SIGFPE in extractLines here before 9c2a8a8

  // Sane output: lines inside the frame, of sensible width, and the tape's
  // line from its start to no further than the blob's far side.
  ASSERT_GE(rig->lines.num_lines, 1u);
  const Line* tape = nullptr;
  for (std::uint32_t i = 0; i < rig->lines.num_lines; ++i) {
    const Line& l = rig->lines.lines[i];
    EXPECT_EQ(l.color, vtest::kPink);
    for (std::int32_t v : {l.x1_q8, l.x2_q8}) {
      EXPECT_GE(v, -256);
      EXPECT_LE(v, 209 * 256);
    }
    for (std::int32_t v : {l.y1_q8, l.y2_q8}) {
      EXPECT_GE(v, -256);
      EXPECT_LE(v, 161 * 256);
    }
    EXPECT_GT(l.width_q8, 0);
    EXPECT_LT(l.width_q8, 8 * 256);
    if (std::hypot(l.x1_q8 / 256.0 - 30.80, l.y1_q8 / 256.0 - 80.46) < 1.5) tape = &l;
  }
  ASSERT_NE(tape, nullptr) << "the tape's line starts at its start";
  // The far end is the blob's outermost pixel, not extrapolated past it.
  const double fx = tape->x2_q8 / 256.0, fy = tape->y2_q8 / 256.0;
  EXPECT_GE(fx, 123.9 - 1.0);
  EXPECT_LE(fx, 127.95 + 1.0);
  EXPECT_GE(fy, 57.19 - 1.0);
  EXPECT_LE(fy, 59.36 + 1.0);
}
