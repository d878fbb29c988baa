// Single-view inference, thesis steps 1-7, on exact plane geometry: a table
// of what is in view (figure 4 cases a-d, the unresolved case, noise
// rejection, contradictions), each run for boxes in many poses.
#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <random>
#include <string>

#include "host-tests/cognition/synthetic_box.h"
#include "vision/target_infer.h"
#include "vision/target_json.h"

using namespace hakobu;
using namespace hakobu::vision;
using test::Box;
using test::Sight;
using test::Window;

namespace {

constexpr float kInf = 1e4f;
constexpr float kPiF = 3.14159265f;

enum class Expect { kResolved, kUnresolved, kAbsent };

struct Case {
  const char* name;
  Sight sight;
  float side_from_right;       // layout of the side line (mm from the right tape end)
  Expect expect;
  std::uint8_t cues_required;  // Cue bits that must have been used
  std::uint8_t valid_points;   // FeatureId bits that must be valid
  std::uint8_t seen_points;    // FeatureId bits that must be seen
  bool length_known, width_known;
};

constexpr std::uint8_t bit(FeatureId f) { return static_cast<std::uint8_t>(1u << f); }
constexpr std::uint8_t kAllPoints = 0x3f;

Window rect(float x0, float x1, float y0, float y1) {
  Window w;
  w.x0 = x0; w.x1 = x1; w.y0 = y0; w.y1 = y1;
  return w;
}
Window everything() { return Window{}; }

// Default box: 250 x 120, tape 20, insets 10/5: line centrelines at
// x = +-45, tape ends at y = +-115; side line at y = -65, x in -55..55.
const Case kCases[] = {
    {"full_view", Sight::all(everything()), 50, Expect::kResolved,
     kCueIntersectionEnd | kCueLinePositions | kCueSideDirection, kAllPoints, kAllPoints, true, true},
    // 4a: one end valid (the right one, near the intersection), the other cut.
    {"fig4a_one_valid_end", Sight::all(rect(-kInf, kInf, -kInf, 20))
         .hide(LineRole::kBack).only(LineRole::kSide, rect(35, 55, -kInf, kInf)),
     50, Expect::kResolved, kCueIntersectionEnd,
     bit(kFrontRight) | bit(kFrontIntersection), bit(kFrontLeft) | bit(kFrontRight) | bit(kFrontIntersection),
     false, false},
    // 4b: both ends valid: the end nearer the intersection is right.
    {"fig4b_both_valid", Sight::all(everything()).hide(LineRole::kBack)
         .only(LineRole::kSide, rect(35, 55, -kInf, kInf)),
     50, Expect::kResolved, kCueIntersectionEnd,
     bit(kFrontLeft) | bit(kFrontRight) | bit(kFrontIntersection),
     bit(kFrontLeft) | bit(kFrontRight) | bit(kFrontIntersection), true, false},
    // 4c: the back line has no intersection in view and takes left/right
    // from the front line.
    {"fig4c_other_line", Sight::all(everything()).only(LineRole::kSide, rect(35, 55, -kInf, kInf)),
     50, Expect::kResolved, kCueIntersectionEnd | kCueOtherLine,
     kAllPoints & ~bit(kBackIntersection), kAllPoints & ~bit(kBackIntersection), true, true},
    // 4d: no intersection at all: the front/back lines' positions decide.
    {"fig4d_line_positions", Sight::all(everything()).hide(LineRole::kSide), 50, Expect::kResolved,
     kCueLinePositions, bit(kFrontLeft) | bit(kFrontRight) | bit(kBackLeft) | bit(kBackRight),
     bit(kFrontLeft) | bit(kFrontRight) | bit(kBackLeft) | bit(kBackRight), true, true},
    {"fig4d_partial", Sight::all(rect(-kInf, kInf, -60, 60)).hide(LineRole::kSide), 50,
     Expect::kResolved, kCueLinePositions, 0,
     bit(kFrontLeft) | bit(kFrontRight) | bit(kBackLeft) | bit(kBackRight), false, true},
    // The side line running from the front line into the box decides even
    // when both ends are cut.
    {"side_direction_both_cut", Sight::all(rect(-kInf, kInf, -100, -30)).hide(LineRole::kBack), 50,
     Expect::kResolved, kCueSideDirection, bit(kFrontIntersection),
     bit(kFrontLeft) | bit(kFrontRight) | bit(kFrontIntersection), false, false},
    // Step 6: one line alone without an intersection.
    {"step6_front_alone", Sight::all(everything()).hide(LineRole::kBack).hide(LineRole::kSide), 50,
     Expect::kUnresolved, 0, bit(kFrontLeft) | bit(kFrontRight), bit(kFrontLeft) | bit(kFrontRight),
     true, false},
    {"step6_back_alone_cut", Sight::all(rect(-kInf, kInf, -50, 80)).hide(LineRole::kFront)
         .hide(LineRole::kSide),
     50, Expect::kUnresolved, 0, 0, bit(kBackLeft) | bit(kBackRight), false, false},
    // Only weak evidence: the valid end is farther from the intersection
    // than the cut end (it could be either end), the side line barely seen.
    {"weak_only_is_unresolved", Sight::all(rect(-kInf, kInf, -kInf, -50)).hide(LineRole::kBack)
         .only(LineRole::kSide, rect(35, 55, -kInf, kInf)),
     50, Expect::kUnresolved, 0, bit(kFrontRight), bit(kFrontLeft) | bit(kFrontRight), false, false},
    // A box whose side line sits at the wrong end: the intersection rule and
    // the line positions contradict each other -> unresolved, not a guess.
    {"contradiction_is_unresolved", Sight::all(everything()).only(LineRole::kSide, rect(35, 55, -kInf, kInf)),
     200, Expect::kUnresolved, 0, 0, 0, true, true},
    {"side_line_alone", Sight::all(everything()).hide(LineRole::kFront).hide(LineRole::kBack), 50,
     Expect::kAbsent, 0, 0, 0, false, false},
};

struct Pose {
  float cx, cy, heading;
};
const Pose kPoses[] = {
    {500, 0, kPiF}, {450, 120, 2.6f}, {600, -200, -2.2f}, {350, 0, 0.0f},
    {400, 300, kPiF / 2}, {-300, 500, -0.9f}, {700, 50, 1.3f},
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }
void PrintTo(const Pose& p, std::ostream* os) { *os << "(" << p.cx << "," << p.cy << "," << p.heading << ")"; }

class Inference : public ::testing::TestWithParam<std::tuple<Case, Pose>> {};

TEST_P(Inference, FollowsTheRule) {
  const Case& c = std::get<0>(GetParam());
  const Pose& pose = std::get<1>(GetParam());
  const TargetSpec spec = test::defaultSpec();
  Box box;
  box.cx = pose.cx;
  box.cy = pose.cy;
  box.heading = pose.heading;
  box.side_from_right = c.side_from_right;
  const PlaneView view = test::render(spec, box, c.sight);
  TargetEstimate e;
  const bool present = inferTarget(view, spec, &e);
  if (c.expect == Expect::kAbsent) {
    EXPECT_FALSE(present);
    EXPECT_FALSE(e.present);
    return;
  }
  ASSERT_TRUE(present) << e.why;
  if (c.expect == Expect::kResolved) {
    ASSERT_EQ(e.orientation, OrientationState::kResolved) << e.why;
    EXPECT_LT(test::angleDiff(e.heading_rad, box.heading), 0.01f);
  } else {
    EXPECT_EQ(e.orientation, OrientationState::kUnresolved) << e.why;
    // Either hypothesis, but the axis itself is right.
    const float d = test::angleDiff(e.heading_rad, box.heading);
    EXPECT_TRUE(d < 0.01f || d > kPiF - 0.01f) << d;
  }
  EXPECT_EQ(e.cues & c.cues_required, c.cues_required) << "cues " << int(e.cues);
  for (int f = 0; f < kNumFeatures; ++f) {
    const Feature& p = e.points[f];
    const bool must_valid = c.valid_points & (1u << f);
    const bool must_seen = c.seen_points & (1u << f);
    if (must_seen) {
      EXPECT_TRUE(p.seen) << featureName(FeatureId(f));
    }
    if (c.expect != Expect::kResolved) continue;
    EXPECT_EQ(p.valid, must_valid) << featureName(FeatureId(f));
    if (!p.valid) continue;
    // A valid point sits where the layout puts it, under the right name.
    Vec2 a, b;
    const bool front = f == kFrontLeft || f == kFrontRight || f == kFrontIntersection;
    box.line(spec, front ? LineRole::kFront : LineRole::kBack, &a, &b);
    Vec2 truth = (f == kFrontLeft || f == kBackLeft) ? b : a;
    if (f == kFrontIntersection || f == kBackIntersection) truth.y = a.y + box.side_from_right;
    const Vec2 t = box.toEgo(truth);
    EXPECT_NEAR(p.p.x, t.x, 0.5f) << featureName(FeatureId(f));
    EXPECT_NEAR(p.p.y, t.y, 0.5f) << featureName(FeatureId(f));
  }
  EXPECT_EQ(e.length_known, c.length_known);
  EXPECT_EQ(e.width_known, c.width_known);
  if (c.expect == Expect::kResolved && e.length_known) {
    EXPECT_NEAR(e.length_mm, box.length, 0.5f);
  }
  if (e.width_known) {
    EXPECT_NEAR(e.width_mm, box.width, 0.5f);
  }
  if (c.expect == Expect::kResolved && e.length_known && e.width_known) {
    ASSERT_TRUE(e.centre_known);
    EXPECT_NEAR(e.centre.x, box.cx, 0.5f);
    EXPECT_NEAR(e.centre.y, box.cy, 0.5f);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Table, Inference, ::testing::Combine(::testing::ValuesIn(kCases), ::testing::ValuesIn(kPoses)),
    [](const ::testing::TestParamInfo<std::tuple<Case, Pose>>& i) {
      return std::string(std::get<0>(i.param).name) + "_" + std::to_string(i.index);
    });

TEST(Inference, DropsAMuchShorterLine) {
  const TargetSpec spec = test::defaultSpec();
  Box box;
  // The back line shows only a 20 mm stub: noise, dropped (step 2).
  const Sight s = Sight::all(everything()).only(LineRole::kBack, rect(-kInf, kInf, 0, 20));
  TargetEstimate e;
  ASSERT_TRUE(inferTarget(test::render(spec, box, s), spec, &e));
  EXPECT_EQ(e.dropped, 2);
  EXPECT_FALSE(e.line_seen[static_cast<int>(LineRole::kBack)]);
  EXPECT_FALSE(e.points[kBackLeft].seen);
  EXPECT_EQ(e.orientation, OrientationState::kResolved);
}

TEST(Inference, DropsTapeSeenEndOnAsAStub) {
  // MuJoCo push trial 31 (seed 1): a 118 mm high box 520 mm away seen from
  // its end at a grazing angle.  Its front and back lines, running away from
  // the camera, were 11 px stubs whose long axis is the tape's width: on the
  // plane 21 mm long across the box and some 60 mm wide along it.  Taken for
  // lines they made a model a quarter turn off; they are dropped.
  const TargetSpec spec = test::defaultSpec();
  auto stub = [](float x, float y, float width_mm) {
    PlaneLine l;
    l.a = {x, y - 10.5f};
    l.b = {x, y + 10.5f};
    l.width_mm = width_mm;
    return l;
  };
  PlaneView v;
  v.add(LineRole::kFront, stub(520, 30, 60));
  v.add(LineRole::kBack, stub(520, -30, 60));
  TargetEstimate e;
  EXPECT_FALSE(inferTarget(v, spec, &e));
  EXPECT_EQ(e.dropped, 3);
  // The same pieces as narrow on the plane as the tape: short lines, kept.
  PlaneView w;
  w.add(LineRole::kFront, stub(520, 30, 15));
  w.add(LineRole::kBack, stub(520, -30, 15));
  EXPECT_TRUE(inferTarget(w, spec, &e));
  EXPECT_EQ(e.dropped, 0);
}

TEST(Inference, DropsAShortLineThatClaimsToBeComplete) {
  const TargetSpec spec = test::defaultSpec();
  Box box;
  PlaneView v = test::render(spec, box, Sight::all(everything()).hide(LineRole::kSide));
  // Shrink the back line to 40 % and keep both ends "valid": impossible.
  PlaneLine& b = v.seg[1][0];
  const Vec2 m = 0.5f * (b.a + b.b);
  b.a = m + 0.4f * (b.a - m);
  b.b = m + 0.4f * (b.b - m);
  TargetEstimate e;
  ASSERT_TRUE(inferTarget(v, spec, &e));
  EXPECT_EQ(e.dropped, 2);
  EXPECT_EQ(e.orientation, OrientationState::kUnresolved);
}

TEST(Inference, FusesALineBrokenByAnOccluder) {
  const TargetSpec spec = test::defaultSpec();
  Box box;
  PlaneView v = test::render(spec, box, Sight::all(everything()));
  // Cut the front line in two where the side line crosses it.
  PlaneLine whole = v.seg[0][0];
  PlaneLine left = whole, right = whole;
  const Vec2 d = whole.b - whole.a;
  left.b = whole.a + 0.25f * d;
  left.valid_b = false;
  right.a = whole.a + 0.33f * d;
  right.valid_a = false;
  v.seg[0][0] = left;
  v.seg[0][1] = right;
  v.count[0] = 2;
  TargetEstimate e;
  ASSERT_TRUE(inferTarget(v, spec, &e));
  EXPECT_EQ(e.orientation, OrientationState::kResolved);
  EXPECT_TRUE(e.points[kFrontLeft].valid);
  EXPECT_TRUE(e.points[kFrontRight].valid);
  EXPECT_NEAR(e.length_mm, 250, 0.5f);
}

TEST(Inference, FlipSwapsLeftAndRight) {
  const TargetSpec spec = test::defaultSpec();
  Box box;
  TargetEstimate e;
  ASSERT_TRUE(inferTarget(test::render(spec, box, Sight::all(everything())), spec, &e));
  TargetEstimate f = e;
  flipEstimate(spec, &f);
  EXPECT_NEAR(test::angleDiff(f.heading_rad, e.heading_rad), kPiF, 1e-4f);
  EXPECT_FLOAT_EQ(f.points[kFrontLeft].p.x, e.points[kFrontRight].p.x);
  EXPECT_FLOAT_EQ(f.points[kBackRight].p.y, e.points[kBackLeft].p.y);
}

}  // namespace

// Property: over random boxes and random partial views (with noise), a
// resolved orientation is never the wrong one.
TEST(InferenceProperty, NeverConfidentlyWrong) {
  const TargetSpec spec = test::defaultSpec();
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> U(0, 1);
  int resolved = 0, wrong = 0, present = 0, both_unresolved = 0;
  const int kTrials = 20000;
  for (int t = 0; t < kTrials; ++t) {
    Box box;
    box.length = 150 + 200 * U(rng);
    box.width = 80 + 120 * U(rng);
    box.side_from_right = (0.1f + 0.25f * U(rng)) * box.length;
    box.cx = 300 + 700 * U(rng);
    box.cy = -300 + 600 * U(rng);
    box.heading = 6.2831853f * U(rng) - 3.14159265f;
    const float hl = box.length / 2, hw = box.width / 2;
    Window w = rect(-hw - 20 + (hw + 40) * U(rng), 0, -hl - 20 + (hl + 40) * U(rng), 0);
    w.x1 = w.x0 + 20 + box.width * U(rng);
    w.y1 = w.y0 + 20 + box.length * U(rng);
    Sight s = Sight::all(w);
    for (int r = 0; r < 3; ++r) {
      if (U(rng) < 0.15f) s.hide(static_cast<LineRole>(r));
    }
    const PlaneView v = test::render(spec, box, s, 2.0f * U(rng), &rng);
    TargetEstimate e;
    if (!inferTarget(v, spec, &e)) continue;
    ++present;
    if (e.orientation != OrientationState::kResolved) {
      if (e.line_seen[0] && e.line_seen[1]) ++both_unresolved;
      continue;
    }
    ++resolved;
    if (test::angleDiff(e.heading_rad, box.heading) > 0.5f) ++wrong;
  }
  std::printf("random partial views: %d present, %d resolved, %d wrong, %d unresolved with both lines\n",
              present, resolved, wrong, both_unresolved);
  EXPECT_EQ(wrong, 0);
  EXPECT_GT(resolved, present / 3);
  EXPECT_LT(both_unresolved, present / 50);
}

TEST(TargetJson, WritesTheReplayLayout) {
  const TargetSpec spec = test::defaultSpec();
  Box box;
  TargetEstimate e;
  ASSERT_TRUE(inferTarget(test::render(spec, box, Sight::all(everything())), spec, &e));
  char buf[2048];
  const std::size_t n = targetToJson(e, spec.height_mm, 1, buf, sizeof buf);
  ASSERT_LT(n, sizeof buf);
  const std::string s(buf);
  EXPECT_EQ(s.rfind("{\"x_mm\":500.00,\"y_mm\":0.00,", 0), 0u) << s;
  EXPECT_NE(s.find("\"length_mm\":250.00,\"width_mm\":120.00,\"height_mm\":90.00,\"resolved\":true"), std::string::npos) << s;
  EXPECT_NE(s.find("\"front_left\":{\"x_mm\":455.00,\"y_mm\":-115.00,\"valid\":true"), std::string::npos) << s;
  EXPECT_EQ(s.back(), '}');
  char small[16];
  EXPECT_GT(targetToJson(e, 90, 1, small, sizeof small), sizeof small);
  EXPECT_EQ(std::strlen(small), sizeof small - 1);
  TargetEstimate none;
  targetToJson(none, 90, 0, buf, sizeof buf);
  EXPECT_STREQ(buf, "null");
}
