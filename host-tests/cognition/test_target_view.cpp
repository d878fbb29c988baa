// View planning on synthetic scenes: a pan/tilt camera whose view is the set
// of box-top points within the ERS-7's field of view, the box's lines
// clipped to it (an end is valid only if it is in view), inference, merging,
// and the planner choosing the next look, until complete or stuck.
#include <gtest/gtest.h>

#include <cmath>

#include "hal/ers7/robot.h"
#include "host-tests/cognition/synthetic_box.h"
#include "vision/target_infer.h"
#include "vision/target_merge.h"
#include "vision/target_view.h"

using namespace hakobu;
using namespace hakobu::vision;
using control::Pose2D;
using test::Box;

namespace {

// A simplified head for these tests: the camera at a fixed height above the
// egocentric origin, pan about z and elevation (tilt + nod), limited to the
// ERS-7's pan range and its combined tilt + nod range.
struct PanTiltHead final : HeadAimer {
  float camera_z = 200;
  AimStatus aim(float x, float y, float z, AimAngles* out) const override {
    const float r = std::hypot(x, y);
    if (r < 40) return AimStatus::kTooClose;
    const float pan = std::atan2(y, x);
    const float elev = std::atan2(z - camera_z, r);
    const auto& j = ers7::kJoints;
    if (std::fabs(pan) > j[ers7::kHeadPan].max_rad) return AimStatus::kOutOfRange;
    if (elev < j[ers7::kHeadTilt].min_rad + j[ers7::kHeadNod].min_rad ||
        elev > j[ers7::kHeadNod].max_rad) {
      return AimStatus::kOutOfRange;
    }
    out->pan_rad = pan;
    out->tilt_rad = std::fmax(elev, static_cast<float>(j[ers7::kHeadTilt].min_rad));
    out->nod_rad = elev - out->tilt_rad;
    return AimStatus::kOk;
  }
  // Is the egocentric point (x, y, z) in the image for these angles?
  bool sees(const AimAngles& a, float x, float y, float z) const {
    const float e = a.tilt_rad + a.nod_rad, p = a.pan_rad;
    const float d[3] = {x, y, z - camera_z};
    const float ax[3] = {std::cos(e) * std::cos(p), std::cos(e) * std::sin(p), std::sin(e)};
    const float rt[3] = {std::sin(p), -std::cos(p), 0};
    const float up[3] = {-std::sin(e) * std::cos(p), -std::sin(e) * std::sin(p), std::cos(e)};
    const float f = d[0] * ax[0] + d[1] * ax[1] + d[2] * ax[2];
    if (f <= 0) return false;
    const float h = std::atan2(d[0] * rt[0] + d[1] * rt[1], f);
    const float v = std::atan2(d[0] * up[0] + d[1] * up[1] + d[2] * up[2], f);
    return std::fabs(h) < ers7::kHorizontalFov / 2 && std::fabs(v) < ers7::kVerticalFov / 2;
  }
};

// The lines of `box` (egocentric) as seen with head angles `a`: the part of
// each line in the field of view (sampled every mm), ends valid only where
// the tape's real end is in view.  `hide` masks roles (e.g. a shadow).
PlaneView look(const TargetSpec& spec, const Box& box, const PanTiltHead& head, const AimAngles& a,
               std::uint8_t hide = 0) {
  PlaneView v;
  for (int r = 0; r < 3; ++r) {
    if (hide & (1u << r)) continue;
    Vec2 oa, ob;
    box.line(spec, static_cast<LineRole>(r), &oa, &ob);
    const Vec2 A = box.toEgo(oa), B = box.toEgo(ob);
    const float len = norm(B - A);
    float t0 = -1, t1 = -1;
    for (float t = 0; t <= len; t += 1.0f) {
      const Vec2 p = A + (t / len) * (B - A);
      if (head.sees(a, p.x, p.y, spec.height_mm)) {
        if (t0 < 0) t0 = t;
        t1 = t;
      }
    }
    if (t0 < 0 || t1 - t0 < 10) continue;
    PlaneSegment s;
    s.a = A + (t0 / len) * (B - A);
    s.b = A + (t1 / len) * (B - A);
    s.valid_a = t0 == 0;
    s.valid_b = t1 + 1.0f > len;
    v.add(static_cast<LineRole>(r), s);
  }
  return v;
}

struct LoopResult {
  ViewPlan last;
  int looks = 0;
  bool within_limits = true;
  TargetEstimate model;
};

LoopResult closeTheLoop(const TargetSpec& spec, const Box& box, AimAngles start, std::uint8_t hide = 0,
                 int max_steps = 30) {
  PanTiltHead head;
  TargetTracker tracker(spec);
  ViewPlanner planner(spec);
  const Pose2D robot;   // world = egocentric here
  LoopResult run;
  AimAngles a = start;
  for (int step = 0; step < max_steps; ++step) {
    TargetEstimate e;
    inferTarget(look(spec, box, head, a, hide), spec, &e);
    tracker.merge(e, robot);
    if (step > 0) planner.looked(run.last.point, tracker.model().points[run.last.point].valid);
    run.last = planner.plan(tracker.model(), robot, head);
    if (run.last.status != ViewPlan::Status::kLook) break;
    a = run.last.head;
    ++run.looks;
    const auto& j = ers7::kJoints;
    for (int k = 0; k < 3; ++k) {
      const float v = k == 0 ? a.tilt_rad : (k == 1 ? a.pan_rad : a.nod_rad);
      if (v < j[k].min_rad - 1e-6 || v > j[k].max_rad + 1e-6) run.within_limits = false;
    }
  }
  run.model = tracker.model();
  return run;
}

}  // namespace

TEST(ViewPlanning, CompletesAModelFromAPartialStart) {
  const TargetSpec spec = test::defaultSpec();
  Box box;
  // Close and long: no single look shows the whole box top.
  box.cx = 240;
  box.cy = 40;
  box.heading = 3.0f;
  box.length = 350;
  box.width = 150;
  PanTiltHead head;
  // The head starts turned to the right: only the box's right part is in view.
  AimAngles start;
  ASSERT_EQ(head.aim(240, -200, spec.height_mm, &start), AimStatus::kOk);
  {
    TargetEstimate e;
    inferTarget(look(spec, box, head, start), spec, &e);
    ASSERT_TRUE(e.present);
    int valid = 0;
    for (const Feature& f : e.points) valid += f.valid;
    ASSERT_LT(valid, 6) << "the start must show only part of the box";
  }
  const LoopResult run = closeTheLoop(spec, box, start);
  EXPECT_EQ(run.last.status, ViewPlan::Status::kComplete) << viewStatusName(run.last.status);
  EXPECT_TRUE(run.within_limits);
  EXPECT_GE(run.looks, 2);
  EXPECT_LE(run.looks, 10);
  EXPECT_EQ(run.model.orientation, OrientationState::kResolved);
  EXPECT_NEAR(run.model.length_mm, box.length, 1.0f);
  EXPECT_NEAR(run.model.width_mm, box.width, 1.0f);
  std::printf("completed after %d looks\n", run.looks);
}

TEST(ViewPlanning, ReportsPointsThatStayHidden) {
  const TargetSpec spec = test::defaultSpec();
  Box box;
  box.cx = 400;
  PanTiltHead head;
  AimAngles start;
  ASSERT_EQ(head.aim(400, 0, spec.height_mm, &start), AimStatus::kOk);
  // The back line is never segmented (say, in the robot's shadow).
  const LoopResult run = closeTheLoop(spec, box, start, 1u << 1);
  ASSERT_EQ(run.last.status, ViewPlan::Status::kStuck);
  for (FeatureId f : {kBackLeft, kBackRight, kBackIntersection}) {
    EXPECT_TRUE(run.last.unseeable & (1u << f)) << featureName(f);
    EXPECT_EQ(run.last.reason[f], Unseeable::kNotFound) << featureName(f);
  }
  for (FeatureId f : {kFrontLeft, kFrontRight, kFrontIntersection}) {
    EXPECT_TRUE(run.model.points[f].valid) << featureName(f);
  }
}

TEST(ViewPlanning, ReportsPointsOutOfTheHeadsRange) {
  const TargetSpec spec = test::defaultSpec();
  Box box;
  box.cx = 400;
  PanTiltHead head;
  TargetTracker tracker(spec);
  AimAngles a;
  ASSERT_EQ(head.aim(400, 60, spec.height_mm, &a), AimStatus::kOk);
  TargetEstimate e;
  // A partial first view, then the robot turns its back on the box.
  test::Window w;
  w.y0 = -40;
  inferTarget(test::render(spec, box, test::Sight::all(w)), spec, &e);
  tracker.merge(e, Pose2D());
  ViewPlanner planner(spec);
  const ViewPlan p = planner.plan(tracker.model(), Pose2D(0, 0, 3.14159), head);
  EXPECT_EQ(p.status, ViewPlan::Status::kStuck);
  EXPECT_NE(p.unseeable, 0);
  EXPECT_EQ(p.unseeable, p.missing);
  for (int f = 0; f < kNumFeatures; ++f) {
    if (p.missing & (1u << f)) {
      EXPECT_EQ(p.reason[f], Unseeable::kOutOfHeadRange);
    }
  }
}

TEST(ViewPlanning, NothingToDoWhenComplete) {
  const TargetSpec spec = test::defaultSpec();
  Box box;
  TargetTracker tracker(spec);
  TargetEstimate e;
  inferTarget(test::render(spec, box, test::Sight::all(test::Window{})), spec, &e);
  tracker.merge(e, Pose2D());
  ViewPlanner planner(spec);
  PanTiltHead head;
  EXPECT_EQ(planner.plan(tracker.model(), Pose2D(), head).status, ViewPlan::Status::kComplete);
  EXPECT_EQ(planner.plan(TargetEstimate{}, Pose2D(), head).status, ViewPlan::Status::kNoModel);
}
