// PushToPose (control/pilot_pushto.cpp) against a small exact world: the
// robot walks each waypoint exactly, odometry is the truth, the box is seen
// exactly (unless a test says otherwise) and moves by the Pilot's own
// pushing model when the chest walks into it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "control/pilot.h"
#include "host-tests/pilot/exact_feed.h"
#include "control/pilot_push_model.h"

namespace hakobu::control {
namespace {

using pilot::Box;
using pilot::Pose;
using pilot::Vec2;

constexpr double kHalfPi = 1.5707963267948966;

struct PushWorld {
  Box box;
  Pose robot;
  double distance = 0.0;
  // Views before the robot has walked reveal_after_mm: the model misses
  // points and its centre sits cut_shift off (object frame), as a far box's
  // cut end places it.
  Vec2 cut_shift{0.0, 0.0};
  double reveal_after_mm = -1.0;
  int strokes = 0;         // queues whose forward walk pushed the box
  int out_and_back = 0;    // of them, those that ended where they began
  int faces_used = 0;      // changes of the face pushed (the first counts)
  int last_face = -1;
  double max_stroke_turn = 0.0;   // the most one pushing queue turned the box (rad)
  std::uint64_t now = 0;
  std::uint32_t queue_id = 0, views = 0;
  std::uint8_t queue_state = msg::WaypointStatus::kIdle;
  std::uint64_t busy_until = 0;
  std::vector<msg::PilotEvent> events;

  // The box pushed by the chest for travel_mm (2 mm steps, the primitive
  // read from where the robot stands against the box).
  void push(double travel_mm) {
    const pilot::Footprint fp = pilot::defaultFootprint();
    for (double done = 0.0; done < travel_mm; done += 2.0) {
      const double step = std::min(2.0, travel_mm - done);
      const double rel = angleDiff(robot.theta, box.pose.theta);
      pilot::PushPrimitive prim;
      prim.face = ((static_cast<int>(std::lround(rel / kHalfPi)) % 4) + 4) % 4;
      const double a = pilot::faceAngle(prim.face);
      const Vec2 r = pilot::toObject(box, Vec2(robot.x, robot.y));
      prim.offset_mm = -std::sin(a) * r.x() + std::cos(a) * r.y();
      if (prim.face != last_face) {
        last_face = prim.face;
        ++faces_used;
      }
      const pilot::PushResponse d = pilot::predictPush(box, prim, fp);
      box.pose = box.pose * Pose(d.dx * step, d.dy * step, d.dtheta * step);
      robot = robot * Pose(step, 0.0, 0.0);
    }
  }

  void walk(const msg::WaypointQueue& q) {
    queue_id = q.queue_id;
    if (q.mode == msg::WaypointQueue::kAbort || q.mode == msg::WaypointQueue::kEmergencyStop) {
      queue_state = msg::WaypointStatus::kAborted;
      return;
    }
    const pilot::Footprint fp = pilot::defaultFootprint();
    const Pose start = robot;
    const Box box_before = box;
    bool pushed = false;
    for (std::uint32_t i = 0; i < q.num_waypoints; ++i) {
      const msg::Waypoint& w = q.waypoints[i];
      Pose step(w.x_mm, w.y_mm, w.theta_rad);
      if (w.kind == msg::Waypoint::kTurn) step = Pose(0.0, 0.0, w.theta_rad);
      if (w.kind == msg::Waypoint::kSidestep) step = Pose(0.0, w.y_mm, 0.0);
      distance += std::hypot(step.x, step.y);
      if (w.kind == msg::Waypoint::kEgocentric && w.y_mm == 0.0f && w.theta_rad == 0.0f && w.x_mm > 0.0f) {
        const double gap = pilot::chestGap(box, robot, fp);
        if (gap >= 0.0 && w.x_mm > gap) {
          robot = robot * Pose(gap, 0.0, 0.0);
          push(w.x_mm - gap);
          pushed = true;
          continue;
        }
      }
      robot = robot * step;
    }
    if (pushed) {
      ++strokes;
      max_stroke_turn = std::max(max_stroke_turn, std::fabs(angleDiff(box.pose.theta, box_before.pose.theta)));
      if (std::hypot(robot.x - start.x, robot.y - start.y) < 1.0) ++out_and_back;
    }
    queue_state = msg::WaypointStatus::kRunning;
    busy_until = now + 500000;
  }

  int run(Pilot& p, double max_s, const msg::PilotRequest* req) {
    p.request(*req, now);
    const std::uint64_t end = now + static_cast<std::uint64_t>(max_s * 1e6);
    while (now < end) {
      now += 32000;
      if (queue_state == msg::WaypointStatus::kRunning && now >= busy_until) queue_state = msg::WaypointStatus::kDone;
      testing::feedOdometryAndStatus(p, now, robot, distance, queue_id, queue_state);
      if (now % 256000 == 0) {
        msg::TargetModel m{};
        m.views = ++views;
        m.timestamp_us = now;
        m.present = 1;
        m.resolved = 1;
        Pose b = box.pose;
        if (reveal_after_mm > 0.0 && distance < reveal_after_mm) {
          const Vec2 c = box.pose.transform(cut_shift);
          b = Pose(c.x(), c.y(), box.pose.theta);
          m.missing = 0x30;
        }
        m.x_mm = static_cast<float>(b.x);
        m.y_mm = static_cast<float>(b.y);
        m.orientation_rad = static_cast<float>(b.theta);
        m.length_mm = static_cast<float>(box.size_y_mm);
        m.width_mm = static_cast<float>(box.size_x_mm);
        m.height_mm = 100.0f;
        p.onTarget(m);
      }
      p.tick(now);
      msg::WaypointQueue q;
      while (p.popWaypoints(&q)) walk(q);
      msg::HeadCommand h;
      while (p.popHead(&h)) {}
      msg::PilotEvent e;
      while (p.popEvent(&e)) events.push_back(e);
      if (!events.empty() && !p.busy()) break;
    }
    return static_cast<int>(events.size());
  }
};

// A long box, the robot 700 mm in front of it, facing it.
PushWorld longBox() {
  PushWorld w;
  w.box.pose = Pose(600.0, 100.0, 0.5);
  w.box.size_x_mm = 150.0;
  w.box.size_y_mm = 380.0;
  const Vec2 p = w.box.pose.transform(Vec2(700.0, 100.0));
  w.robot = Pose(p.x(), p.y(), w.box.pose.theta + 3.14159);
  return w;
}

msg::PilotRequest poseRequest(const Box& box, const Pose& goal_in_box) {
  msg::PilotRequest r = makePilotRequest(msg::PilotRequest::kPushToPose, 41);
  const Pose g = box.pose * goal_in_box;
  r.world_x_mm = static_cast<float>(g.x);
  r.world_y_mm = static_cast<float>(g.y);
  r.world_theta_rad = static_cast<float>(normalizeAngle(g.theta));
  return r;
}

double poseError(const PushWorld& w, const msg::PilotRequest& r, double* err_rad) {
  *err_rad = std::fabs(angleDiff(r.world_theta_rad, w.box.pose.theta));
  return std::hypot(w.box.pose.x - r.world_x_mm, w.box.pose.y - r.world_y_mm);
}

// Every stroke walks to the face, through it and back along the same line
// to where it began: the walk's gain error (the simulator's, and the
// walkcal's) then mostly cancels, and the model after it is taken from the
// push start, not with the chest at the box (MuJoCo: 26-94 mm off there).
TEST(PilotPushTo, EveryStrokeWalksOutAndBack) {
  PushWorld w = longBox();
  Pilot p;
  const msg::PilotRequest r = poseRequest(w.box, Pose(250.0, 0.0, 0.0));
  ASSERT_EQ(w.run(p, 600.0, &r), 1);
  EXPECT_EQ(w.events[0].result, msg::PilotEvent::kSuccess) << w.events[0].text;
  double err_rad = 0.0;
  EXPECT_LT(poseError(w, r, &err_rad), 36.0);
  EXPECT_LT(err_rad, 0.11);
  EXPECT_GE(w.strokes, 2);   // 250 mm in strokes of at most max_walk_mm
  EXPECT_EQ(w.out_and_back, w.strokes);
}

// A goal turned 0.35 rad and 300 mm along the box: planned as pushes for
// their whole travel (an off-centre push that turns and a centred one),
// not one greedy 150 mm push after another: few strokes and faces.
TEST(PilotPushTo, TurnAndTranslateTakesFewStrokesAndFaces) {
  for (const double turn : {0.35, -0.35}) {
    PushWorld w = longBox();
    Pilot p;
    const msg::PilotRequest r = poseRequest(w.box, Pose(300.0, 60.0, turn));
    ASSERT_EQ(w.run(p, 900.0, &r), 1);
    EXPECT_EQ(w.events[0].result, msg::PilotEvent::kSuccess) << w.events[0].text;
    double err_rad = 0.0;
    EXPECT_LT(poseError(w, r, &err_rad), 36.0) << turn;
    EXPECT_LT(err_rad, 0.11) << turn;
    EXPECT_LE(w.strokes, 6) << turn;
    EXPECT_LE(w.faces_used, 3) << turn << " strokes " << w.strokes << " " << w.events[0].text;
  }
}

// The responses are linear in the travel only while the box turns little:
// a goal far to the side and turned a little must not be planned as two
// long pushes that turn the box a long way and back (MuJoCo pushto trial
// 19, seed 1: the first of them turned it 33 deg the wrong way, and it
// ended 83 deg off).
TEST(PilotPushTo, NoStrokeIsPlannedToTurnTheBoxFar) {
  // Goals 400 mm away all round the box, turned +-0.3 rad: no stroke turns
  // the box more than 20 deg.
  for (int k = 0; k < 12; ++k) {
    for (const double turn : {-0.3, 0.3}) {
      PushWorld w = longBox();
      Pilot p;
      const double dir = k * kHalfPi / 3.0;
      const msg::PilotRequest r = poseRequest(w.box, Pose(400.0 * std::cos(dir), 400.0 * std::sin(dir), turn));
      ASSERT_EQ(w.run(p, 900.0, &r), 1);
      EXPECT_EQ(w.events[0].result, msg::PilotEvent::kSuccess) << w.events[0].text;
      // Without the limit: strokes of 0.52 rad toward goals at 0 and 180 deg.
      EXPECT_LT(w.max_stroke_turn, 0.35) << "goal at " << k * 30 << " deg, turned " << turn;
    }
  }
}

// The first views of a far box miss points and place it 40 mm off along
// it (MuJoCo pushto trial 14, seed 1: 26 mm): the first complete model,
// taken before the robot has walked far, re-anchors the world, so the
// drift correction ends near the identity (odometry is exact here).
TEST(PilotPushTo, AFirstModelMissingPointsDoesNotAnchorTheWorld) {
  PushWorld w = longBox();
  w.cut_shift = Vec2(0.0, 40.0);
  w.reveal_after_mm = 150.0;
  Pilot p;
  const msg::PilotRequest r = poseRequest(w.box, Pose(200.0, 0.0, 0.0));
  ASSERT_EQ(w.run(p, 600.0, &r), 1);
  EXPECT_EQ(w.events[0].result, msg::PilotEvent::kSuccess) << w.events[0].text;
  const Pose& c = p.worldFromOdom();
  EXPECT_LT(std::hypot(c.x, c.y), 5.0);
  EXPECT_LT(std::fabs(c.theta), 0.01);
  double err_rad = 0.0;
  EXPECT_LT(poseError(w, r, &err_rad), 36.0);
}

TEST(PilotPushTo, ClaimBandNarrowsWithTheBeliefsUncertainty) {
  const PoseClaimBand sure = poseClaimBand(0.0, 0.0);
  EXPECT_DOUBLE_EQ(sure.mm, 35.0);
  EXPECT_DOUBLE_EQ(sure.rad, 0.105);
  // 10 mm and 1.7 deg: 50 - 20 - 8 = 22 mm, below the floor of 25.
  const PoseClaimBand some = poseClaimBand(100.0, 0.03 * 0.03);
  EXPECT_DOUBLE_EQ(some.mm, 25.0);
  EXPECT_NEAR(some.rad, 0.1745 - 0.06 - 0.02, 1e-9);
  const PoseClaimBand lost = poseClaimBand(1e6, 1.0);
  EXPECT_DOUBLE_EQ(lost.mm, 25.0);
  EXPECT_DOUBLE_EQ(lost.rad, 0.06);
  double prev = 1e9;
  for (double v = 0.0; v < 400.0; v += 25.0) {
    const double mm = poseClaimBand(v, 0.0).mm;
    EXPECT_LE(mm, prev);
    prev = mm;
  }
}

}  // namespace
}  // namespace hakobu::control
