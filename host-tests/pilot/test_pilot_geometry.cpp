// Planner geometry of the Pilot: the safe circle around the outline, the
// bearing error and circling direction, the direct approach, the line of
// action, the side-of-line test and the sidestep sign for pushes in every
// direction, and the pushing model's signs.
#include <gtest/gtest.h>

#include <cmath>

#include "control/pilot_geometry.h"
#include "control/pilot_push_model.h"

namespace hakobu::control::pilot {
namespace {

constexpr double kPi = 3.14159265358979323846;

Box makeBox(double x, double y, double th, double l, double w) {
  Box b;
  b.pose = Pose(x, y, th);
  b.size_x_mm = l;
  b.size_y_mm = w;
  return b;
}

GotoParams params(const Vec2& goal) {
  GotoParams p;
  p.goal_object = goal;
  p.goal_theta_object = std::nan("");
  p.safe_distance_mm = 300.0;
  p.subtend_angle_rad = 0.2;
  p.approach_angle_rad = 0.1;
  p.max_walk_mm = 200.0;
  p.arrive_mm = 15.0;
  p.arrive_rad = 0.05;
  return p;
}

TEST(PilotGeometry, OutlineDistanceSignedAndFromTheOutlineNotTheCentre) {
  const Box b = makeBox(100.0, -50.0, 0.3, 600.0, 100.0);
  EXPECT_NEAR(outlineDistance(b, b.pose.transform(Vec2(0.0, 150.0))), 100.0, 1e-9);   // 100 beyond the side
  EXPECT_NEAR(outlineDistance(b, b.pose.transform(Vec2(400.0, 0.0))), 100.0, 1e-9);   // beyond the end
  EXPECT_NEAR(outlineDistance(b, b.pose.transform(Vec2(0.0, 0.0))), -50.0, 1e-9);     // inside
  EXPECT_NEAR(outlineDistance(b, b.pose.transform(Vec2(330.0, 90.0))), 50.0, 1e-9);   // past a corner
}

TEST(PilotGeometry, SafeCircleKeepsTheClearanceFromTheOutlineAllAround) {
  // A long thin box: a circle about the centre with radius 300 would cut it.
  const Box b = makeBox(-200.0, 300.0, 1.1, 700.0, 120.0);
  for (int i = 0; i < 72; ++i) {
    const double bearing = -kPi + i * (2.0 * kPi / 72.0);
    const Vec2 p = safeCirclePoint(b, bearing, 300.0);
    EXPECT_NEAR(outlineDistance(b, p), 300.0, 0.01) << "bearing " << bearing;
    EXPECT_NEAR(normalizeAngle(bearingFromBox(b, p) - bearing), 0.0, 1e-6);
  }
}

TEST(PilotGeometry, BearingErrorTakesTheShorterWayRound) {
  const Box b = makeBox(0.0, 0.0, 0.0, 300.0, 200.0);
  struct Case { double robot_deg, goal_deg; int sign; };
  const Case cases[] = {{0, 90, +1}, {0, -90, -1}, {170, -170, +1}, {-170, 170, -1},
                        {90, -80, -1}, {-100, 60, +1}, {10, 179, +1}, {-10, -179, -1}};
  for (const Case& c : cases) {
    const Vec2 r(500.0 * std::cos(c.robot_deg * kPi / 180), 500.0 * std::sin(c.robot_deg * kPi / 180));
    const Vec2 g(400.0 * std::cos(c.goal_deg * kPi / 180), 400.0 * std::sin(c.goal_deg * kPi / 180));
    const double e = bearingError(b, r, g);
    EXPECT_EQ(e > 0 ? 1 : -1, c.sign) << c.robot_deg << " -> " << c.goal_deg;
    EXPECT_LE(std::fabs(e), kPi + 1e-9);
  }
}

TEST(PilotGeometry, CirclingStepsBySubtendAngleAtSafeDistanceFacingTheBox) {
  const Box b = makeBox(50.0, 20.0, 0.4, 450.0, 200.0);
  const Footprint fp = defaultFootprint();
  const GotoParams p = params(Vec2(-(225.0 + 120.0 + 60.0), 0.0));   // the back
  // Start on the safe circle in front of the box, a bit to its left.
  const double start_bearing = b.pose.theta + 0.3;
  const Vec2 s = safeCirclePoint(b, start_bearing, 300.0);
  Pose r(s.x(), s.y(), std::atan2(b.pose.y - s.y(), b.pose.x - s.x()));
  const GotoStep step = planGotoStep(b, r, p, fp);
  ASSERT_EQ(step.phase, GotoStep::kCircle);
  EXPECT_EQ(step.direction, +1);   // from +0.3 rad the back (pi) is shorter counter-clockwise
  const Vec2 t(step.target.x, step.target.y);
  EXPECT_LE((t - s).norm(), 200.0 + 1e-6);
  EXPECT_NEAR(outlineDistance(b, t), 300.0, 12.0);   // on (or just inside, when clipped) the circle
  EXPECT_NEAR(normalizeAngle(bearingFromBox(b, t) - start_bearing), 0.2, 0.06);
  const double face = std::atan2(b.pose.y - t.y(), b.pose.x - t.x());
  EXPECT_NEAR(angleDiff(step.target.theta, face), 0.0, 1e-9);
}

TEST(PilotGeometry, ApproachWalksAroundWithoutTouchingAndEndsAtTheGoal) {
  const Footprint fp = defaultFootprint();
  for (int k = 0; k < 16; ++k) {
    const Box b = makeBox(0.0, 0.0, 0.2 * k, 600.0 - 20.0 * k, 150.0);
    const GotoParams p = params(Vec2(-(0.5 * b.size_x_mm + 180.0), 0.0));
    const Vec2 s = safeCirclePoint(b, b.pose.theta + 0.15 + 0.19 * k, 500.0);
    Pose r(s.x(), s.y(), 0.0);
    int n = 0;
    for (; n < 200; ++n) {
      const GotoStep st = planGotoStep(b, r, p, fp);
      if (st.phase == GotoStep::kArrived) break;
      // Walk the straight step in 10 pieces, checking the footprint.
      for (int i = 1; i <= 10; ++i) {
        const double f = i / 10.0;
        const Pose q(r.x + (st.target.x - r.x) * f, r.y + (st.target.y - r.y) * f,
                     r.theta + angleDiff(st.target.theta, r.theta) * f);
        ASSERT_FALSE(footprintTouches(b, q, fp)) << "box " << k << " step " << n;
      }
      r = st.target;
    }
    EXPECT_LT(n, 200) << "box " << k;
    const Pose g = gotoGoal(b, p);
    EXPECT_LT(std::hypot(r.x - g.x, r.y - g.y), 15.0);
    EXPECT_LT(std::fabs(angleDiff(g.theta, r.theta)), 0.05);
  }
}

// Walks planGotoStep's steps from r (straight, in 10 pieces each) planning
// around `plan` and counts the pieces where the footprint overlaps `truth`.
int touchesOnTheWay(const Box& plan, const Box& truth, Pose r, const GotoParams& p, Pose* end) {
  const Footprint fp = defaultFootprint();
  int touches = 0;
  for (int n = 0; n < 200; ++n) {
    const GotoStep st = planGotoStep(plan, r, p, fp);
    if (st.phase == GotoStep::kArrived) break;
    for (int i = 1; i <= 10; ++i) {
      const double f = i / 10.0;
      const Pose q(r.x + (st.target.x - r.x) * f, r.y + (st.target.y - r.y) * f,
                   r.theta + angleDiff(st.target.theta, r.theta) * f);
      if (footprintTouches(truth, q, fp)) ++touches;
    }
    r = st.target;
  }
  *end = r;
  return touches;
}

TEST(PilotGeometry, ModelWithoutDepthIsPlannedAroundAsADeepBoxBehindTheSeenLine) {
  // MuJoCo goto trial 187 (seed 1): a 190 mm deep box whose model had only
  // its back line (width 0, centre on the back edge) while the robot came
  // round its front: 300 mm from the back edge is 110 mm from the front face,
  // and the chest reaches 120 mm ahead of the robot's origin.
  const double depth = 190.0;
  int depthless_touches = 0;
  for (int k = 0; k < 8; ++k) {
    const Box truth = makeBox(-120.0 + 10.0 * k, 110.0, -0.83 + 0.8 * k, depth, 260.0);
    for (int seen = -1; seen <= 1; seen += 2) {
      // The model: the seen line's edge, no depth (seen = -1: the back line).
      const Vec2 edge = fromObject(truth, Vec2(0.5 * depth * seen, 0.0));
      const Box model = makeBox(edge.x(), edge.y(), truth.pose.theta, 0.0, 260.0);
      const Box assumed = assumedOutline(model, seen, 200.0);
      ASSERT_NEAR(assumed.size_x_mm, 200.0, 1e-9);
      ASSERT_NEAR(assumed.size_y_mm, 260.0, 1e-9);
      ASSERT_NEAR(angleDiff(assumed.pose.theta, truth.pose.theta), 0.0, 1e-12);
      // The seen edge stays; the true box lies inside the assumed outline.
      EXPECT_NEAR(outlineDistance(assumed, edge), 0.0, 1e-6);
      for (double ox : {-0.5, 0.5})
        for (double oy : {-0.5, 0.5})
          EXPECT_LE(outlineDistance(assumed, fromObject(truth, Vec2(ox * depth, oy * 260.0))), 1e-6);
      // Start on the unseen side, 440 mm out; goal beside the box (object +y).
      const Vec2 s = fromObject(truth, Vec2(-440.0 * seen, 40.0));
      const Vec2 goal_world = fromObject(truth, Vec2(-250.0 * seen, 304.0));
      const Pose r0(s.x(), s.y(), std::atan2(truth.pose.y - s.y(), truth.pose.x - s.x()));
      GotoParams p = params(toObject(assumed, goal_world));
      Pose end;
      EXPECT_EQ(touchesOnTheWay(assumed, truth, r0, p, &end), 0) << "box " << k << " seen " << seen;
      EXPECT_LT(std::hypot(end.x - goal_world.x(), end.y - goal_world.y()), 15.0);
      p = params(toObject(model, goal_world));
      depthless_touches += touchesOnTheWay(model, truth, r0, p, &end);
    }
  }
  EXPECT_GT(depthless_touches, 0);   // what the depthless model did
  // seen_line 0 (not known): deep on both sides; a box with a depth unchanged.
  const Box flat = makeBox(10.0, 20.0, 0.5, 0.0, 300.0);
  const Box both = assumedOutline(flat, 0, 200.0);
  EXPECT_NEAR(both.size_x_mm, 400.0, 1e-9);
  EXPECT_NEAR(both.pose.x, 10.0, 1e-9);
  EXPECT_NEAR(both.pose.y, 20.0, 1e-9);
  const Box deep = makeBox(10.0, 20.0, 0.5, 150.0, 300.0);
  const Box same = assumedOutline(deep, 1, 200.0);
  EXPECT_EQ(same.size_x_mm, 150.0);
  EXPECT_EQ(same.pose.x, 10.0);
  // The front line seen: the box lies behind it (toward its own -x).
  const Box front = assumedOutline(flat, 1, 200.0);
  EXPECT_NEAR(toObject(flat, Vec2(front.pose.x, front.pose.y)).x(), -100.0, 1e-9);
}

TEST(PilotGeometry, DirectApproachWithinApproachAngleAndBackOffWhenTooClose) {
  const Box b = makeBox(0.0, 0.0, 0.0, 300.0, 200.0);
  const Footprint fp = defaultFootprint();
  const GotoParams p = params(Vec2(-330.0, 0.0));
  // On the goal's bearing, far out: direct, clipped to 200 mm.
  Pose r(-900.0, 30.0, 0.0);
  GotoStep st = planGotoStep(b, r, p, fp);
  EXPECT_EQ(st.phase, GotoStep::kDirect);
  EXPECT_NEAR(std::hypot(st.target.x - r.x, st.target.y - r.y), 200.0, 1e-6);
  // Close to the front face and far from the goal bearing: back out radially first.
  r = Pose(300.0, 0.0, kPi);
  st = planGotoStep(b, r, p, fp);
  EXPECT_EQ(st.phase, GotoStep::kBackOff);
  EXPECT_GT(st.target.x, r.x);
  EXPECT_NEAR(st.target.y, 0.0, 1e-6);
}

// MuJoCo goto trial 123 (seed 1): a few cm from a goal 168 mm in front of
// the box, a jittering model put the bearing error past the approach angle
// and the robot backed out to the safe circle, came back, and again, until
// the time limit.  Near the goal, with the straight way no nearer the box
// than the goal, it walks there; farther off or past the box it backs off.
TEST(PilotGeometry, NearTheGoalInsideTheSafeCircleWalksToItInsteadOfBackingOff) {
  const Box b = makeBox(0.0, 0.0, 0.4, 112.0, 330.0);
  const Footprint fp = defaultFootprint();
  const GotoParams p = params(Vec2(224.0, 0.0));
  const Pose g = gotoGoal(b, p);
  for (double side : {-1.0, 1.0}) {
    // 60 mm beside the goal, along the face: bearing error about 0.27 rad.
    const Vec2 s = b.pose.transform(Vec2(224.0, 60.0 * side));
    const Pose r(s.x(), s.y(), g.theta + 0.1);
    ASSERT_GT(std::fabs(bearingError(b, s, Vec2(g.x, g.y))), p.approach_angle_rad);
    const GotoStep st = planGotoStep(b, r, p, fp);
    EXPECT_EQ(st.phase, GotoStep::kDirect) << side;
    EXPECT_NEAR(std::hypot(st.target.x - g.x, st.target.y - g.y), 0.0, 1e-6);
    EXPECT_NEAR(angleDiff(st.target.theta, g.theta), 0.0, 1e-9);
    Pose end;
    EXPECT_EQ(touchesOnTheWay(b, b, r, p, &end), 0);
  }
  // 150 mm off the goal: back off as before.
  const Vec2 far = b.pose.transform(Vec2(224.0, 150.0));
  EXPECT_EQ(planGotoStep(b, Pose(far.x(), far.y(), g.theta), p, fp).phase, GotoStep::kBackOff);
}

// Pushes in every direction: the box heading and the push angle both sweep
// the full circle, the robot sits left or right of the line.
TEST(PilotGeometry, SideOfLineAndSidestepSignForPushesInAllDirections) {
  for (int bi = 0; bi < 12; ++bi) {
    for (int ai = 0; ai < 16; ++ai) {
      for (double side : {-1.0, 1.0}) {
        const double box_th = -kPi + bi * (2.0 * kPi / 12.0);
        const double alpha = -kPi + ai * (2.0 * kPi / 16.0);
        const Box b = makeBox(120.0, -80.0, box_th, 300.0, 200.0);
        const Vec2 start(-400.0 * std::cos(alpha), -400.0 * std::sin(alpha));
        const LineOfAction line = lineOfAction(b, start, alpha);
        EXPECT_NEAR(angleDiff(line.heading, box_th + alpha), 0.0, 1e-9);
        // The robot faces along the line, 70 mm to one side of it.
        const Vec2 left(-std::sin(line.heading), std::cos(line.heading));
        const Vec2 pos = line.origin + side * 70.0 * left;
        const Pose robot(pos.x(), pos.y(), line.heading);
        EXPECT_NEAR(sideOfLine(line, pos), side * 70.0, 1e-6);
        bool ok = false;
        const double s = sidestepOntoLine(line, robot, &ok);
        ASSERT_TRUE(ok);
        // Left of the line means step right (negative), and vice versa.
        EXPECT_NEAR(s, -side * 70.0, 1e-6) << "box " << box_th << " alpha " << alpha;
        const Pose after = robot * Pose(0.0, s, 0.0);
        EXPECT_NEAR(sideOfLine(line, Vec2(after.x, after.y)), 0.0, 1e-6);
      }
    }
  }
}

TEST(PilotGeometry, SidestepIsExactWhenTheHeadingIsOff) {
  const LineOfAction line{Vec2(10.0, 20.0), 2.0};
  for (double off : {-1.2, -0.5, -0.1, 0.0, 0.3, 0.9, 1.3}) {
    const Pose robot(200.0, -150.0, 2.0 + off);
    bool ok = false;
    const double s = sidestepOntoLine(line, robot, &ok);
    ASSERT_TRUE(ok);
    const Pose after = robot * Pose(0.0, s, 0.0);
    EXPECT_NEAR(sideOfLine(line, Vec2(after.x, after.y)), 0.0, 1e-6) << off;
  }
  bool ok = true;
  sidestepOntoLine(line, Pose(0.0, 0.0, 2.0 + kPi / 2), &ok);
  EXPECT_FALSE(ok);   // perpendicular: turn first
}

TEST(PilotGeometry, ChestGapAlongTheHeading) {
  const Box b = makeBox(0.0, 0.0, 0.0, 300.0, 200.0);
  const Footprint fp = defaultFootprint();
  EXPECT_NEAR(chestGap(b, Pose(-150.0 - fp.front_mm - 60.0, 0.0, 0.0), fp), 60.0, 1e-6);
  EXPECT_NEAR(chestGap(b, Pose(0.0, -100.0 - fp.front_mm - 25.0, kPi / 2), fp), 25.0, 1e-6);
  EXPECT_LT(chestGap(b, Pose(-400.0, 0.0, kPi), fp), 0.0);   // facing away
}

TEST(PilotPushModel, CentredPushTranslatesOffsetPushTurns) {
  const Box b = makeBox(0.0, 0.0, 0.0, 400.0, 200.0);
  const Footprint fp = defaultFootprint();
  for (int face = 0; face < 4; ++face) {
    PushPrimitive p;
    p.face = face;
    const PushResponse r = predictPush(b, p, fp);
    EXPECT_NEAR(r.dtheta, 0.0, 1e-12);
    EXPECT_NEAR(r.dx, std::cos(faceAngle(face)), 1e-9);
    EXPECT_NEAR(r.dy, std::sin(faceAngle(face)), 1e-9);
    // Offset to the left of the centre (looking along the push): clockwise.
    p.offset_mm = faceHalfLength(b, face) - 5.0;
    if (p.offset_mm > fp.chest_half_width_mm + 5.0) {
      const PushResponse l = predictPush(b, p, fp);
      EXPECT_LT(l.dtheta, 0.0) << face;
      p.offset_mm = -p.offset_mm;
      EXPECT_GT(predictPush(b, p, fp).dtheta, 0.0) << face;
    }
  }
  // Start position: behind the face on the line of action.
  PushPrimitive p;
  p.face = 1;   // push +y, on the right face
  p.offset_mm = 30.0;
  const Vec2 s = pushStart(b, p, fp, 60.0);
  EXPECT_NEAR(s.y(), -(100.0 + fp.front_mm + 60.0), 1e-9);
  EXPECT_NEAR(s.x(), -30.0, 1e-9);   // left of +y is -x
}

TEST(PilotPushModel, OnlyTheChestsFlatHoldsABoxSquare) {
  // A line of action within the chest's flat translates the box; one past
  // the flat but still under the chest's rounded side turns it (MuJoCo's
  // strokes 60-80 mm off the centre turned boxes 5-20 deg per 100 mm),
  // less the nearer the flat's end is to the centre line, and the model
  // has no jump where the flat's end crosses it.
  const Box b = makeBox(0.0, 0.0, 0.0, 300.0, 200.0);
  const Footprint fp = defaultFootprint();
  ASSERT_LT(fp.chest_flat_half_width_mm, fp.chest_half_width_mm);
  PushPrimitive p;
  p.face = 0;   // the back, 200 mm long: half length 100
  p.offset_mm = fp.chest_flat_half_width_mm - 5.0;
  EXPECT_EQ(predictPush(b, p, fp).dtheta, 0.0);
  p.offset_mm = fp.chest_flat_half_width_mm + 1.0;
  const double just_past = predictPush(b, p, fp).dtheta;
  EXPECT_LT(just_past, 0.0);
  EXPECT_GT(just_past, -0.0002);   // under 1.2 deg per 100 mm
  p.offset_mm = 0.5 * (fp.chest_flat_half_width_mm + fp.chest_half_width_mm);
  const double under_the_side = predictPush(b, p, fp).dtheta;
  EXPECT_LT(under_the_side, 10.0 * just_past);
  p.offset_mm = 95.0;
  EXPECT_LT(predictPush(b, p, fp).dtheta, under_the_side);
  p.offset_mm = -p.offset_mm;   // mirrored: the other way
  EXPECT_GT(predictPush(b, p, fp).dtheta, -under_the_side);
}

TEST(PilotPushModel, FaceForAPushDirectionAndTheOffsetOnIt) {
  // Each face's own direction, and directions up to 45 deg off it.
  for (int f = 0; f < 4; ++f) {
    EXPECT_EQ(faceForAngle(faceAngle(f)), f);
    EXPECT_EQ(faceForAngle(faceAngle(f) + 0.7), f);
    EXPECT_EQ(faceForAngle(faceAngle(f) - 0.7), f);
    EXPECT_EQ(faceForAngle(faceAngle(f) + 2.0 * 3.14159265358979), f);
  }
  // Pushing along +x (face 0): left is +y; along +y (face 1): left is -x.
  EXPECT_NEAR(faceOffset(0, Vec2(-300.0, 40.0)), 40.0, 1e-9);
  EXPECT_NEAR(faceOffset(1, Vec2(25.0, -300.0)), -25.0, 1e-9);
  EXPECT_NEAR(faceOffset(2, Vec2(300.0, 40.0)), -40.0, 1e-9);
  EXPECT_NEAR(faceOffset(3, Vec2(25.0, 300.0)), 25.0, 1e-9);
}

TEST(PilotPushModel, AdaptationFollowsObservations) {
  PushAdaptation a;
  PushResponse pred;
  pred.dx = 1.0;
  pred.dtheta = -0.002;
  PushResponse obs;
  obs.dx = 50.0;          // half of the predicted 100 mm
  obs.dtheta = -0.4;      // twice the predicted rotation
  for (int i = 0; i < 6; ++i) a.update(pred, obs, 100.0);
  EXPECT_NEAR(a.translation, 0.5, 0.02);
  EXPECT_NEAR(a.rotation, 2.0, 0.05);
}

}  // namespace
}  // namespace hakobu::control::pilot
