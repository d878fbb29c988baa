// The projection stage on synthetic LineSets rendered from exact 3-D
// geometry: the box's tape lines projected through the ERS-7 camera model
// (head kinematics, leg posture, distortion) into the image, clipped to it,
// then projected back onto the box top and inferred.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "control/frames.h"
#include "control/head_kinematics.h"
#include "control/leg_kinematics.h"
#include "host-tests/cognition/synthetic_box.h"
#include "vision/camera_model.h"
#include "vision/target_aim.h"
#include "vision/target_infer.h"
#include "vision/target_merge.h"
#include "vision/target_project.h"

using namespace hakobu;
using namespace hakobu::vision;

namespace {

constexpr std::uint8_t kPink = 5, kBlue = 6, kYellow = 3;   // default.col

RoleTable roles() {
  const char* names[] = {"unclassified", "unsaturated", "green", "yellow", "orange", "pink", "blue"};
  RoleTable t;
  SpecError err;
  EXPECT_TRUE(bindRoles(test::defaultSpec(), names, 7, "default.col", &t, &err)) << err.text;
  return t;
}

control::BodyPosture stance() {
  const double zero[ers7::kNumJoints] = {};
  return control::bodyPosture(control::LegSet::fromJoints(zero));
}

// The head angles that look at egocentric point (x, y, top) from the stance.
AimAngles aimAt(float x, float y, float top) {
  const control::BodyPosture p = stance();
  KinematicAimer aim;
  aim.setBody(static_cast<float>(p.height_mm), static_cast<float>(p.pitch_rad), static_cast<float>(p.roll_rad));
  AimAngles a;
  aim.aim(x, y, top, &a);
  return a;
}

// Renders the box's lines as the camera sees them with head angles `a`:
// the visible part of each line (sampled every 0.5 mm), ends valid only
// where the tape's real end is in the image; `noise_px` moves each end.
msg::LineSet render(const TargetSpec& spec, const test::Box& box, const AimAngles& a,
                    float noise_px = 0, std::mt19937* rng = nullptr) {
  msg::LineSet l{};
  l.head_urad[0] = static_cast<std::int32_t>(std::lround(a.tilt_rad * 1e6));
  l.head_urad[1] = static_cast<std::int32_t>(std::lround(a.pan_rad * 1e6));
  l.head_urad[2] = static_cast<std::int32_t>(std::lround(a.nod_rad * 1e6));
  const Eigen::Isometry3d ego_from_cam = CameraProjector::egoFromCamera(l);
  const CameraModel cam;
  const std::uint8_t colour[3] = {kPink, kBlue, kYellow};
  std::normal_distribution<double> N(0, 1);
  for (int r = 0; r < 3; ++r) {
    Vec2 oa, ob;
    box.line(spec, static_cast<LineRole>(r), &oa, &ob);
    const Vec2 A = box.toEgo(oa), B = box.toEgo(ob);
    const double len = norm(B - A);
    const int steps = static_cast<int>(len / 0.5);
    int first = -1, last = -1;
    Eigen::Vector2d uv_first, uv_last;
    for (int k = 0; k <= steps; ++k) {
      const double t = static_cast<double>(k) / steps;
      const Eigen::Vector3d p(A.x + t * (B.x - A.x), A.y + t * (B.y - A.y), spec.height_mm);
      Eigen::Vector2d uv;
      if (cam.pointToImage(ego_from_cam, p, &uv) != ProjectStatus::kOk || !cam.inImage(uv)) continue;
      if (first < 0) { first = k; uv_first = uv; }
      last = k;
      uv_last = uv;
    }
    if (first < 0 || last - first < 10) continue;
    if (noise_px > 0 && rng) {
      uv_first += noise_px * Eigen::Vector2d(N(*rng), N(*rng));
      uv_last += noise_px * Eigen::Vector2d(N(*rng), N(*rng));
    }
    msg::LineSegment& s = l.segments[l.num_segments++];
    bool v1 = first == 0, v2 = last == steps;
    Eigen::Vector2d e1 = uv_first, e2 = uv_last;
    if (e2.x() < e1.x()) { std::swap(e1, e2); std::swap(v1, v2); }
    s.x1_q8 = static_cast<std::int32_t>(std::lround(e1.x() * 256));
    s.y1_q8 = static_cast<std::int32_t>(std::lround(e1.y() * 256));
    s.x2_q8 = static_cast<std::int32_t>(std::lround(e2.x() * 256));
    s.y2_q8 = static_cast<std::int32_t>(std::lround(e2.y() * 256));
    s.color = colour[r];
    s.flags = static_cast<std::uint8_t>((v1 ? msg::LineSegment::kValid1 : 0) | (v2 ? msg::LineSegment::kValid2 : 0));
  }
  return l;
}

struct Scene {
  float cx, cy, heading, length, width;
  float look_x, look_y;   // where the head looks (egocentric, on the top)
  bool whole;             // the whole box top is in the image
};
// Readable test parameters (gtest prints unknown structs as raw bytes).
static void PrintTo(const Scene& c, std::ostream* os) { *os << "box at (" << c.cx << ", " << c.cy << ") heading " << c.heading << ", " << c.length << " x " << c.width << (c.whole ? ", whole" : ", partly seen"); }

const Scene kScenes[] = {
    {600, 0, 3.1416f, 250, 120, 600, 0, true},
    {700, 150, 2.2f, 300, 150, 700, 150, true},
    {800, -250, -2.6f, 200, 100, 800, -250, true},
    {550, 100, 0.4f, 180, 90, 550, 100, true},
    {350, 0, 3.0f, 350, 180, 350, -120, false},
    {300, 80, -1.2f, 300, 160, 300, 0, false},
};

}  // namespace

class Projection : public ::testing::TestWithParam<Scene> {};

TEST_P(Projection, RenderedLinesProjectBackOntoTheBox) {
  const Scene& sc = GetParam();
  const TargetSpec spec = test::defaultSpec();
  test::Box box;
  box.cx = sc.cx;
  box.cy = sc.cy;
  box.heading = sc.heading;
  box.length = sc.length;
  box.width = sc.width;
  const msg::LineSet l = render(spec, box, aimAt(sc.look_x, sc.look_y, spec.height_mm));
  ASSERT_GT(l.num_segments, 0u);
  PlaneView v;
  CameraProjector proj;
  EXPECT_EQ(proj.project(l, roles(), spec.height_mm, &v), static_cast<int>(l.num_segments));
  TargetEstimate e;
  ASSERT_TRUE(inferTarget(v, spec, &e)) << e.why;
  if (sc.whole) {
    ASSERT_EQ(e.orientation, OrientationState::kResolved) << e.why;
    EXPECT_LT(test::angleDiff(e.heading_rad, box.heading), 0.01f);
    ASSERT_TRUE(e.length_known && e.width_known);
    EXPECT_NEAR(e.length_mm, box.length, 1.5f);
    EXPECT_NEAR(e.width_mm, box.width, 1.5f);
    EXPECT_NEAR(e.centre.x, box.cx, 1.5f);
    EXPECT_NEAR(e.centre.y, box.cy, 1.5f);
    for (const Feature& f : e.points) {
      EXPECT_TRUE(f.valid);
      EXPECT_GT(f.sigma_mm, 0.1f);
      EXPECT_LT(f.sigma_mm, 0.03f * norm(f.p));   // ~0.7 px at this range, foreshortened
    }
  } else if (e.orientation == OrientationState::kResolved) {
    EXPECT_LT(test::angleDiff(e.heading_rad, box.heading), 0.02f);   // never confidently wrong
  }
}

INSTANTIATE_TEST_SUITE_P(Scenes, Projection, ::testing::ValuesIn(kScenes));

TEST(Projection, FartherPointsAreLessCertain) {
  const TargetSpec spec = test::defaultSpec();
  test::Box box;
  box.cx = 500;
  box.heading = 1.5708f;   // the lines run away from the robot
  box.length = 350;
  const msg::LineSet l = render(spec, box, aimAt(500, 0, spec.height_mm));
  PlaneView v;
  CameraProjector().project(l, roles(), spec.height_mm, &v);
  TargetEstimate e;
  ASSERT_TRUE(inferTarget(v, spec, &e));
  // The box's left end (+y object) is at egocentric -x: nearer the robot.
  const Feature& near_end = e.points[kFrontLeft];
  const Feature& far_end = e.points[kFrontRight];
  ASSERT_TRUE(near_end.valid && far_end.valid);
  EXPECT_LT(norm(near_end.p), norm(far_end.p));
  EXPECT_LT(near_end.sigma_mm, far_end.sigma_mm);
}

TEST(Projection, MergingNoisyViewsBeatsTheMedianView) {
  const TargetSpec spec = test::defaultSpec();
  test::Box box;
  box.cx = 650;
  box.cy = 50;
  box.heading = 2.8f;
  box.length = 280;
  box.width = 140;
  std::mt19937 rng(3);
  TargetTracker tracker(spec);
  std::vector<float> len_err, wid_err;
  CameraProjector proj;
  for (int k = 0; k < 15; ++k) {
    const msg::LineSet l = render(spec, box, aimAt(650 + 20.0f * (k % 5 - 2), 50 + 15.0f * (k % 3 - 1), spec.height_mm),
                                  0.7f, &rng);
    PlaneView v;
    proj.project(l, roles(), spec.height_mm, &v);
    TargetEstimate e;
    ASSERT_TRUE(inferTarget(v, spec, &e));
    if (e.length_known) len_err.push_back(std::fabs(e.length_mm - box.length));
    if (e.width_known) wid_err.push_back(std::fabs(e.width_mm - box.width));
    tracker.merge(e, control::Pose2D());
  }
  ASSERT_FALSE(len_err.empty());
  std::sort(len_err.begin(), len_err.end());
  std::sort(wid_err.begin(), wid_err.end());
  const TargetEstimate& m = tracker.model();
  std::printf("camera-level, 0.7 px noise: single-view median length %.2f width %.2f mm; merged %.2f %.2f mm\n",
              len_err[len_err.size() / 2], wid_err[wid_err.size() / 2], std::fabs(m.length_mm - box.length),
              std::fabs(m.width_mm - box.width));
  EXPECT_LT(std::fabs(m.length_mm - box.length), len_err[len_err.size() / 2]);
  EXPECT_LT(std::fabs(m.width_mm - box.width), wid_err[wid_err.size() / 2]);
  EXPECT_EQ(m.orientation, OrientationState::kResolved);
}

// The border strip: scraps along the image border are dropped, a line
// crossing the image's corner (a box near the corner) is kept.
struct BorderCase {
  const char* name;
  float x1, y1, x2, y2;   // px
  bool valid1, valid2;
  bool kept;
};
void PrintTo(const BorderCase& c, std::ostream* os) { *os << c.name; }

class BorderStrip : public ::testing::TestWithParam<BorderCase> {};

TEST_P(BorderStrip, ScrapsGoLinesStay) {
  const BorderCase& c = GetParam();
  // Looking down ahead: every pixel's ray meets the box-top plane.
  const AimAngles a = aimAt(450, 0, 90);
  msg::LineSet l{};
  l.head_urad[0] = static_cast<std::int32_t>(std::lround(a.tilt_rad * 1e6));
  l.head_urad[1] = static_cast<std::int32_t>(std::lround(a.pan_rad * 1e6));
  l.head_urad[2] = static_cast<std::int32_t>(std::lround(a.nod_rad * 1e6));
  msg::LineSegment& g = l.segments[0];
  g.x1_q8 = static_cast<std::int32_t>(c.x1 * 256);
  g.y1_q8 = static_cast<std::int32_t>(c.y1 * 256);
  g.x2_q8 = static_cast<std::int32_t>(c.x2 * 256);
  g.y2_q8 = static_cast<std::int32_t>(c.y2 * 256);
  g.width_q8 = 6 * 256;
  g.pixels = 200;
  g.color = kPink;
  g.flags = static_cast<std::uint8_t>((c.valid1 ? msg::LineSegment::kValid1 : 0) |
                                      (c.valid2 ? msg::LineSegment::kValid2 : 0));
  l.num_segments = 1;
  PlaneView v;
  const int added = CameraProjector().project(l, roles(), 90, &v);
  EXPECT_EQ(added, c.kept ? 1 : 0) << c.name;
  if (c.kept) {
    TargetEstimate e;
    EXPECT_TRUE(inferTarget(v, test::defaultSpec(), &e)) << c.name << ": a line in view makes a model";
  }
}

const BorderCase kBorderCases[] = {
    {"across the bottom-right corner", 150, 158.5f, 206.5f, 100, false, false, true},
    {"across the top-left corner", 1, 60, 70, 1, false, false, true},
    {"along the bottom border", 20, 158, 180, 158.5f, false, false, false},
    {"along the right border", 206, 10, 206.5f, 150, false, false, false},
    {"short scrap in the corner", 200, 158, 206, 150, false, false, false},
    {"short piece into the border, no real end", 100, 158, 108, 148, false, false, false},
    {"short piece into the border, real end", 100, 158, 108, 148, false, true, true},
    {"long piece from the border", 60, 158.5f, 120, 80, false, true, true},
};
INSTANTIATE_TEST_SUITE_P(Cases, BorderStrip, ::testing::ValuesIn(kBorderCases));
