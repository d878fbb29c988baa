// The Pilot's state machine against a tiny exact world: each waypoint is
// walked exactly, the box is seen exactly, a pushed box moves with the
// chest.  Checks termination and that every request ends in exactly one
// event (success, failure with a reason, abort on stop).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "control/pilot.h"
#include "control/pilot_push_model.h"
#include "host-tests/pilot/exact_feed.h"

namespace hakobu::control {
namespace {

using pilot::Box;
using pilot::Pose;
using pilot::Vec2;

struct ExactWorld {
  Box box;
  Pose robot;
  bool visible = true;
  bool stuck = false;
  double flip_after_s = -1.0;   // report the orientation turned by pi from then on
  double nudge_after_s = -1.0;  // someone moves the box by nudge_mm then
  Vec2 nudge_mm{0.0, 0.0};
  // As cognition does: the model goes out with every frame and counts the
  // views merged into it.  count_views: fill TargetModel::views.
  bool count_views = false;
  std::uint32_t views = 0;
  bool blind_after_contact = false;   // no view merges once the box was pushed (stale model)
  bool pushed = false;
  double close_shrink_mm = -1.0;      // views with the box centre nearer than this shrink its size
  int back_walks = 0;                 // backward walks (stepping back to re-model)
  // Someone moves the box by this the moment the Pilot first decides the
  // goal is met (before it has confirmed that with a re-model).
  Vec2 shift_at_first_claim{0.0, 0.0};
  bool shifted = false;
  // The model's missing points and view-planning status (TargetModel v2).
  std::uint8_t missing = 0, view_status = 0;
  // The model's orientation stays unresolved while the box centre is nearer
  // the robot than this (one face seen up close).
  double unresolved_within_mm = -1.0;
  double lent_s = 0.0;        // time the Pilot lent the head to view planning
  int head_while_lent = 0;    // head commands the Pilot sent while it had lent the head
  // Views taken with the chest nearer the outline than odd_near_mm: the
  // first odd_views of them place the box odd_shift off (object frame), as
  // MuJoCo views from close beside a box jump along it.
  double odd_near_mm = -1.0;
  int odd_views = 0;
  // Views with the box centre nearer than cut_near_mm miss points and
  // place it cut_shift off (object frame), as a long face's ends out of
  // view do, from behind the box (its -x side, where a push along +x
  // starts), until the robot has once seen it from cut_clear_mm or farther
  // after that (the merged model then keeps the real ends).
  double cut_near_mm = -1.0, cut_clear_mm = -1.0;
  Vec2 cut_shift{0.0, 0.0};
  bool cut_seen_near = false, cut_cleared = false;
  bool cut_at_first_push = false;   // the model was cut when the first push queue came
  bool cutNow() const { return cut_near_mm > 0.0 && cut_seen_near && !cut_cleared; }
  Vec2 odd_shift{0.0, 0.0};
  // Views with the box centre farther than far_from_mm turn its heading by
  // far_heading_rad, as MuJoCo views of a box top seen at a grazing angle
  // are turned 2-3 deg, the same way for a while.
  double far_from_mm = -1.0, far_heading_rad = 0.0;
  // Views from off the box's -x axis (the robot's bearing from its centre
  // more than 0.01 rad off it) turn the box's heading by view_sway_rad,
  // toward the robot's side, as MuJoCo views along a box from beyond the
  // end of a face turn with the viewpoint.
  double view_sway_rad = 0.0;
  // Views with the box centre farther than far_cut_from_mm report it 40 %
  // short, as a far end lost in a distant view does.
  double far_cut_from_mm = -1.0;
  double blind_from_mm = -1.0;   // no views with the box centre farther than this
  double max_range_after_push = 0.0;   // the farthest the box centre was from the robot after a walk, once pushed
  int touches = 0;            // waypoints that ended with the footprint on the box
  // Odometry that drifts: each push stroke adds odo_turn_per_push_mm per mm
  // pushed to the odometry's heading (the walk turns the chest and the box
  // with it while odometry counts a straight walk; here the truth walks
  // straight and the error is all the odometry's).  odom_from_world: the
  // frame the odometry and the box's model are in.  With give_fix, a floor
  // landmark fix tells the Pilot that frame exactly while the robot stands.
  double odo_turn_per_push_mm = 0.0;
  Pose odom_from_world;
  bool give_fix = false;
  // A pushed box also turns: by push_turn_rad_per_mm per mm pushed whatever
  // the contact (uneven friction under it), and, with push_model_turns, as
  // the pushing model predicts for where the chest meets the face.  The
  // largest lateral offset of the robot from the box's centre line at the
  // start of a push, along the pushed face.
  double push_turn_rad_per_mm = 0.0;
  bool push_model_turns = false;
  double max_push_offset_mm = 0.0;
  // Push strokes (queues that moved the box): the chest's gap to the box
  // when each ended (the least), and the box centre's distance from the
  // robot when the first began.
  int push_queues = 0;
  std::vector<Pose> push_moves;        // what each stroke did to the box (after * before^-1)
  std::vector<BoxMotion> box_motions;  // what the Pilot expected of each (popBoxMotion)
  int moving_while_idle = 0;           // steps the Pilot said the box moves with no walk running
  double min_gap_after_push = 1e9;
  double first_push_from_mm = -1.0;
  std::uint64_t now = 0;
  std::uint32_t queue_id = 0;
  std::uint8_t queue_state = msg::WaypointStatus::kIdle;
  std::uint64_t busy_until = 0;
  double distance = 0.0;
  int aborts = 0, queues = 0, scans = 0;
  std::vector<msg::PilotEvent> events;
  Box seen;   // the box as last merged into the model

  void walk(const msg::WaypointQueue& q) {
    ++queues;
    queue_id = q.queue_id;
    if (q.mode == msg::WaypointQueue::kAbort || q.mode == msg::WaypointQueue::kEmergencyStop) {
      ++aborts;
      queue_state = msg::WaypointStatus::kAborted;
      return;
    }
    const pilot::Footprint fp = pilot::defaultFootprint();
    const Pose robot_before = robot;
    const Box box_before_queue = box;
    bool pushed_here = false;
    for (std::uint32_t i = 0; i < q.num_waypoints; ++i) {
      const msg::Waypoint& w = q.waypoints[i];
      Pose step(w.x_mm, w.y_mm, w.theta_rad);
      if (w.kind == msg::Waypoint::kTurn) step = Pose(0.0, 0.0, w.theta_rad);
      if (w.kind == msg::Waypoint::kSidestep) step = Pose(0.0, w.y_mm, 0.0);
      if (w.kind == msg::Waypoint::kEgocentric && w.y_mm == 0.0f && w.theta_rad == 0.0f && w.x_mm > 0.0f) {
        // Forward: the box moves with the chest beyond the gap.
        const double gap = pilot::chestGap(box, robot, fp);
        if (gap >= 0.0 && w.x_mm > gap) {
          const double push = w.x_mm - gap;
          pushed = true;
          pushed_here = true;
          // The face pushed and where on it the robot's centre line meets it.
          pilot::PushPrimitive prim;
          prim.face = pilot::faceForAngle(robot.theta - box.pose.theta);
          prim.offset_mm = pilot::faceOffset(prim.face, box.pose.inverseTransform(Vec2(robot.x, robot.y)));
          max_push_offset_mm = std::max(max_push_offset_mm, std::fabs(prim.offset_mm));
          double turn = push_turn_rad_per_mm * push;
          if (push_model_turns) turn += pilot::predictPush(box, prim, fp).dtheta * push;
          if (odo_turn_per_push_mm != 0.0) {
            const Pose believed = odom_from_world * robot;
            odom_from_world = believed * Pose(0.0, 0.0, odo_turn_per_push_mm * push) * robot.inverse();
          }
          if (stuck) step = Pose(gap, 0.0, 0.0);
          else box.pose = Pose(box.pose.x + push * std::cos(robot.theta), box.pose.y + push * std::sin(robot.theta),
                               normalizeAngle(box.pose.theta + turn));
        }
      }
      if (w.kind == msg::Waypoint::kEgocentric && w.x_mm < 0.0f && w.y_mm == 0.0f) ++back_walks;
      distance += std::hypot(step.x, step.y);
      robot = robot * step;
      if (pilot::footprintTouches(box, robot, fp)) ++touches;
    }
    if (pushed_here) {
      if (push_queues == 0) cut_at_first_push = cutNow();
      if (push_queues++ == 0) first_push_from_mm = std::hypot(box_before_queue.pose.x - robot_before.x,
                                                              box_before_queue.pose.y - robot_before.y);
      min_gap_after_push = std::min(min_gap_after_push, pilot::chestGap(box, robot, fp));
      push_moves.push_back(box.pose * box_before_queue.pose.inverse());
    }
    if (push_queues > 0)
      max_range_after_push = std::max(max_range_after_push, std::hypot(box.pose.x - robot.x, box.pose.y - robot.y));
    queue_state = msg::WaypointStatus::kRunning;
    busy_until = now + 500000;
  }

  // Runs until an event or max_s; returns the number of events seen.
  int run(Pilot& p, double max_s, const msg::PilotRequest* req = nullptr) {
    if (req) p.request(*req, now);
    const std::uint64_t end = now + static_cast<std::uint64_t>(max_s * 1e6);
    const std::size_t before = events.size();
    while (now < end) {
      now += 32000;
      if (nudge_after_s >= 0.0 && now > nudge_after_s * 1e6) {
        box.pose = Pose(box.pose.x + nudge_mm.x(), box.pose.y + nudge_mm.y(), box.pose.theta);
        nudge_after_s = -1.0;
      }
      if (queue_state == msg::WaypointStatus::kRunning && now >= busy_until) queue_state = msg::WaypointStatus::kDone;
      testing::feedOdometryAndStatus(p, now, odom_from_world * robot, distance, queue_id, queue_state);
      if (give_fix && queue_state != msg::WaypointStatus::kRunning) p.onLocalisation(odom_from_world.inverse(), 5.0, 0.005, now);
      const bool too_far = blind_from_mm > 0.0 && std::hypot(box.pose.x - robot.x, box.pose.y - robot.y) > blind_from_mm;
      if (visible && !too_far && now % 256000 == 0) {
        const bool merged = !(blind_after_contact && pushed);
        if (merged) {
          ++views;
          seen = box;
        }
        msg::TargetModel m{};
        if (count_views) m.views = views;
        m.timestamp_us = now;
        m.present = 1;
        m.resolved = 1;
        Box b = count_views ? seen : box;
        if (odd_near_mm > 0.0 && odd_views > 0 &&
            pilot::outlineDistance(box, Vec2(robot.x, robot.y)) - pilot::defaultFootprint().front_mm < odd_near_mm) {
          --odd_views;
          const Vec2 c = b.pose.transform(odd_shift);
          b.pose = Pose(c.x(), c.y(), b.pose.theta);
        }
        if (view_sway_rad != 0.0) {
          const Vec2 rel = box.pose.inverseTransform(Vec2(robot.x, robot.y));
          const double off = std::atan2(rel.y(), -rel.x());
          const double sway = std::fabs(off) > 0.01 ? std::copysign(view_sway_rad, off) : 0.0;
          b.pose = Pose(b.pose.x, b.pose.y, b.pose.theta + sway);
        }
        b.pose = odom_from_world * b.pose;
        m.x_mm = static_cast<float>(b.pose.x);
        m.y_mm = static_cast<float>(b.pose.y);
        const bool flipped = flip_after_s >= 0.0 && now > flip_after_s * 1e6;
        const bool far = far_from_mm > 0.0 && std::hypot(b.pose.x - robot.x, b.pose.y - robot.y) > far_from_mm;
        m.orientation_rad = static_cast<float>(
            normalizeAngle(b.pose.theta + (flipped ? 3.14159265 : 0.0) + (far ? far_heading_rad : 0.0)));
        m.length_mm = static_cast<float>(b.size_y_mm);   // TargetModel: length along the box's y
        m.width_mm = static_cast<float>(b.size_x_mm);
        if (far_cut_from_mm > 0.0 && std::hypot(b.pose.x - robot.x, b.pose.y - robot.y) > far_cut_from_mm)
          m.length_mm = static_cast<float>(0.6 * b.size_y_mm);
        if (close_shrink_mm > 0.0 && std::hypot(b.pose.x - robot.x, b.pose.y - robot.y) < close_shrink_mm) {
          // Up close one line is lost: a model half as deep, its centre off.
          m.width_mm = static_cast<float>(0.5 * b.size_x_mm);
          m.x_mm += 60.0f;
        }
        if (cut_near_mm > 0.0) {
          const double d = std::hypot(box.pose.x - robot.x, box.pose.y - robot.y);
          const bool behind = box.pose.inverseTransform(Vec2(robot.x, robot.y)).x() < 0.0;
          if (d < cut_near_mm && behind) cut_seen_near = true;
          if (cut_seen_near && d >= cut_clear_mm) cut_cleared = true;
        }
        m.height_mm = 100.0f;
        m.missing = missing;
        if (cutNow()) {
          const Vec2 c = b.pose.transform(cut_shift);
          m.x_mm = static_cast<float>(c.x());
          m.y_mm = static_cast<float>(c.y());
          m.missing = 0x0f;
        }
        m.view_status = view_status;
        // Once resolved the merged model stays so.
        if (unresolved_within_mm > 0.0 && std::hypot(box.pose.x - robot.x, box.pose.y - robot.y) >= unresolved_within_mm)
          unresolved_within_mm = -1.0;
        if (unresolved_within_mm > 0.0) m.resolved = 0;
        p.onTarget(m);
      }
      p.tick(now);
      if (!shifted && p.verifications() >= 1 && shift_at_first_claim.norm() > 0.0) {
        shifted = true;
        box.pose = Pose(box.pose.x + shift_at_first_claim.x(), box.pose.y + shift_at_first_claim.y(), box.pose.theta);
      }
      msg::WaypointQueue q;
      while (p.popWaypoints(&q)) walk(q);
      if (p.boxMoving() && queue_state != msg::WaypointStatus::kRunning) ++moving_while_idle;
      BoxMotion bm;
      while (p.popBoxMotion(&bm)) box_motions.push_back(bm);
      const bool lent = p.busy() && !p.ownsHead();
      if (lent) lent_s += 0.032;
      msg::HeadCommand h;
      while (p.popHead(&h)) {
        if (h.mode == msg::HeadCommand::kScan) ++scans;
        if (lent) ++head_while_lent;
      }
      msg::PilotEvent e;
      while (p.popEvent(&e)) events.push_back(e);
      if (events.size() > before && !p.busy()) break;
    }
    return static_cast<int>(events.size() - before);
  }
};

ExactWorld frontOfBox() {
  ExactWorld w;
  w.box.pose = Pose(600.0, 100.0, 0.5);
  w.box.size_x_mm = 200.0;
  w.box.size_y_mm = 400.0;
  // In front of the box, facing it.
  const Vec2 p = w.box.pose.transform(Vec2(700.0, 100.0));
  w.robot = Pose(p.x(), p.y(), w.box.pose.theta + 3.14159);
  return w;
}

// Runs a PushTarget request of push_mm (request id id) in w; expects one
// successful event and returns how far the box truly moved.
double pushedDistance(ExactWorld& w, Pilot& p, msg::PilotRequest r, double push_mm) {
  r.push_distance_mm = static_cast<float>(push_mm);
  const Box start = w.box;
  EXPECT_EQ(w.run(p, 600.0, &r), 1);
  EXPECT_TRUE(!w.events.empty() && w.events[0].result == msg::PilotEvent::kSuccess)
      << (w.events.empty() ? "no event" : w.events[0].text);
  return std::hypot(w.box.pose.x - start.pose.x, w.box.pose.y - start.pose.y);
}

TEST(PilotMachine, GotoBackOfBoxEndsWithOneSuccessAtTheGoal) {
  ExactWorld w = frontOfBox();
  Pilot p;
  const msg::PilotRequest r = makePilotRequest(msg::PilotRequest::kGotoTarget, 7);
  EXPECT_EQ(r.safe_distance_mm, 300.0f);
  EXPECT_FLOAT_EQ(r.subtend_angle_rad, 0.2f);
  EXPECT_FLOAT_EQ(r.approach_angle_rad, 0.1f);
  EXPECT_EQ(r.max_walk_mm, 200.0f);
  ASSERT_EQ(w.run(p, 300.0, &r), 1);
  EXPECT_EQ(w.events[0].request_id, 7u);
  EXPECT_EQ(w.events[0].result, msg::PilotEvent::kSuccess);
  EXPECT_GT(p.cycles(), 5);   // it had to circle
  const Vec2 g = w.box.pose.transform(Vec2(backGoalX(200.0f, 60.0f), 0.0));
  EXPECT_LT(std::hypot(w.robot.x - g.x(), w.robot.y - g.y()), 15.0);
  EXPECT_LT(std::fabs(angleDiff(w.box.pose.theta, w.robot.theta)), 0.05);   // facing the box
  EXPECT_EQ(w.run(p, 5.0), 0);   // nothing more
  EXPECT_GE(p.verifications(), 1);   // re-modelled standing at the goal before claiming it
}

// MuJoCo goto trial 43 (seed 1): standing at the goal, 50 mm from the box
// side, a batch of views placed the box 55-60 mm farther along and the
// Pilot walked that into it.  A step that takes the chest nearer than
// near_chest_mm waits for a model agreeing with the previous decision's.
TEST(PilotMachine, GotoStepTowardTheBoxWaitsForAModelThatAgrees) {
  for (int guard = 0; guard < 2; ++guard) {
    ExactWorld w = frontOfBox();
    w.odd_near_mm = 150.0;
    w.odd_views = 8;
    w.odd_shift = Vec2(80.0, 0.0);   // away from the robot coming to the back face
    PilotTuning t;
    if (guard == 0) t.near_waits = 0;
    Pilot p(t);
    const msg::PilotRequest r = makePilotRequest(msg::PilotRequest::kGotoTarget, 9);
    ASSERT_EQ(w.run(p, 300.0, &r), 1);
    EXPECT_EQ(w.odd_views, 0);   // the odd views were seen
    if (guard == 0) {
      EXPECT_GT(w.touches, 0);   // without the wait: walked into the box
    } else {
      EXPECT_EQ(w.events[0].result, msg::PilotEvent::kSuccess) << w.events[0].text;
      const Vec2 g = w.box.pose.transform(Vec2(backGoalX(200.0f, 60.0f), 0.0));
      EXPECT_LT(std::hypot(w.robot.x - g.x(), w.robot.y - g.y()), 15.0);
    }
  }
}

// The success claim needs a second, fresh model from where the robot
// stands: a box that turns out elsewhere then (here: moved 60 mm at the
// moment of the first "arrived") is walked to again, not claimed.
TEST(PilotMachine, GotoArrivalIsConfirmedByAReModelBeforeTheClaim) {
  ExactWorld w = frontOfBox();
  w.shift_at_first_claim = Vec2(45.0, -40.0);
  Pilot p;
  const msg::PilotRequest r = makePilotRequest(msg::PilotRequest::kGotoTarget, 40);
  ASSERT_EQ(w.run(p, 300.0, &r), 1);
  ASSERT_TRUE(w.shifted);
  EXPECT_EQ(w.events[0].result, msg::PilotEvent::kSuccess) << w.events[0].text;
  EXPECT_GE(p.verifications(), 2);
  const Vec2 g = w.box.pose.transform(Vec2(backGoalX(200.0f, 60.0f), 0.0));
  EXPECT_LT(std::hypot(w.robot.x - g.x(), w.robot.y - g.y()), 15.0);
  EXPECT_LT(w.events[0].error_mm, 15.0f);
}

// A model still missing points at the goal: before the claim the Pilot
// lends the head to cognition's view planning (which looks for them) for at
// most look_around_us, sending no head command of its own meanwhile; a
// planner that says it is stuck ends that after a second.
TEST(PilotMachine, MissingPointsAtTheGoalLendTheHeadToViewPlanningFirst) {
  ExactWorld w = frontOfBox();
  w.missing = 0x03;
  w.view_status = 1;   // looking
  Pilot p;
  const msg::PilotRequest r = makePilotRequest(msg::PilotRequest::kGotoTarget, 42);
  ASSERT_EQ(w.run(p, 300.0, &r), 1);
  EXPECT_EQ(w.events[0].result, msg::PilotEvent::kSuccess) << w.events[0].text;
  EXPECT_GE(p.lookArounds(), 1);
  EXPECT_LE(p.lookArounds(), PilotTuning().max_look_arounds);
  EXPECT_GT(w.lent_s, 3.5);
  EXPECT_LT(w.lent_s, 4.0 * PilotTuning().max_look_arounds + 0.2);
  EXPECT_EQ(w.head_while_lent, 0);
  EXPECT_FALSE(p.ownsHead());   // idle: cognition plans looks again

  ExactWorld s = frontOfBox();
  s.missing = 0x03;
  s.view_status = 3;   // stuck: nothing more to see from here
  Pilot q;
  ASSERT_EQ(s.run(q, 300.0, &r), 1);
  EXPECT_EQ(s.events[0].result, msg::PilotEvent::kSuccess) << s.events[0].text;
  EXPECT_GE(q.lookArounds(), 1);
  EXPECT_LT(s.lent_s, 1.2 * q.lookArounds());

  ExactWorld c = frontOfBox();   // a complete model: no look-around
  Pilot k;
  ASSERT_EQ(c.run(k, 300.0, &r), 1);
  EXPECT_EQ(k.lookArounds(), 0);
  EXPECT_EQ(c.lent_s, 0.0);
}

// The robot starts at the push start, so close that the box's orientation
// stays unresolved: it steps back until it is resolved (not scan and turn
// away from it and give up), then pushes.
TEST(PilotMachine, BoxSeenUnresolvedUpCloseStepsBackToResolveIt) {
  ExactWorld w = frontOfBox();
  // On the box's back face line, 60 mm from it, facing along +x of the box.
  const Vec2 p = w.box.pose.transform(Vec2(backGoalX(200.0f, 60.0f), 0.0));
  w.robot = Pose(p.x(), p.y(), w.box.pose.theta);
  w.unresolved_within_mm = 330.0;   // the robot starts 290 mm from the centre
  Pilot q;
  msg::PilotRequest r = makePilotRequest(msg::PilotRequest::kPushTarget, 43);
  r.push_distance_mm = 200.0f;
  const Box start = w.box;
  ASSERT_EQ(w.run(q, 600.0, &r), 1);
  EXPECT_EQ(w.events[0].result, msg::PilotEvent::kSuccess) << w.events[0].text;
  EXPECT_GE(w.back_walks, 1) << w.events[0].text;
  EXPECT_EQ(w.scans, 0) << w.events[0].text;   // no scan: it stepped back first
  const double moved = std::hypot(w.box.pose.x - start.pose.x, w.box.pose.y - start.pose.y);
  EXPECT_NEAR(moved, 200.0, 25.0);
}

// A push's end is confirmed the same way: the box found 50 mm short at the
// confirming re-model is pushed on to the requested distance.
TEST(PilotMachine, PushEndIsConfirmedByAReModelBeforeTheClaim) {
  ExactWorld w = frontOfBox();
  const Box start = w.box;
  // Back along the push (the box's -x), as if the first model after the
  // last stroke had been 50 mm too far.
  w.shift_at_first_claim = Vec2(-50.0 * std::cos(start.pose.theta), -50.0 * std::sin(start.pose.theta));
  Pilot p;
  msg::PilotRequest r = makePilotRequest(msg::PilotRequest::kPushTarget, 41);
  r.push_distance_mm = 300.0f;
  ASSERT_EQ(w.run(p, 600.0, &r), 1);
  ASSERT_TRUE(w.shifted);
  EXPECT_EQ(w.events[0].result, msg::PilotEvent::kSuccess) << w.events[0].text;
  EXPECT_GE(p.verifications(), 2);
  // The box ends the requested distance from where it stood (the shift
  // made up for by pushing on), not 50 mm short of it.
  const Vec2 d = start.pose.inverseTransform(Vec2(w.box.pose.x, w.box.pose.y));
  EXPECT_NEAR(d.x(), 300.0, 20.0);
  EXPECT_LT(std::fabs(d.y()), 10.0);
}

TEST(PilotMachine, PushTargetPushesTheRequestedDistanceAndStops) {
  ExactWorld w = frontOfBox();
  Pilot p;
  msg::PilotRequest r = makePilotRequest(msg::PilotRequest::kPushTarget, 8);
  r.push_angle_rad = 0.0f;   // push forward, from the back
  r.push_distance_mm = 400.0f;
  const Box start = w.box;
  ASSERT_EQ(w.run(p, 400.0, &r), 1);
  EXPECT_EQ(w.events[0].result, msg::PilotEvent::kSuccess) << w.events[0].text;
  const double moved = std::hypot(w.box.pose.x - start.pose.x, w.box.pose.y - start.pose.y);
  EXPECT_NEAR(moved, 400.0, 20.0);
  // Along the box's own +x.
  const Vec2 d = start.pose.inverseTransform(Vec2(w.box.pose.x, w.box.pose.y));
  EXPECT_GT(d.x(), 380.0);
  EXPECT_LT(std::fabs(d.y()), 10.0);
}

// The odometry's heading drifts while the robot pushes: 3 deg per 100 mm.
// From the box alone the Pilot cannot tell (the box moves with the chest):
// its belief of the box's heading rides on the odometry from stroke to
// stroke, and it turns the box "back" with off-centre pushes.  A floor
// landmark fix gives the heading whatever the box did.
double pushWithDriftingOdometry(bool give_fix, double* moved_mm) {
  ExactWorld w = frontOfBox();
  w.odo_turn_per_push_mm = 3.0 * 3.14159265 / 180.0 / 100.0;
  w.push_model_turns = true;   // pushes off the centre line turn the box
  w.give_fix = give_fix;
  Pilot p;
  msg::PilotRequest r = makePilotRequest(msg::PilotRequest::kPushTarget, 8);
  r.push_angle_rad = 0.0f;
  r.push_distance_mm = 400.0f;
  r.max_walk_mm = 150.0f;   // three strokes at least
  const Box start = w.box;
  EXPECT_EQ(w.run(p, 400.0, &r), 1);
  EXPECT_GE(w.push_queues, 3);
  *moved_mm = std::hypot(w.box.pose.x - start.pose.x, w.box.pose.y - start.pose.y);
  return angleDiff(w.box.pose.theta, start.pose.theta);
}

TEST(PilotMachine, AFloorLandmarkFixKeepsAPushedBoxsHeadingWhenTheOdometryTurns) {
  double moved = 0.0;
  const double with_fix = pushWithDriftingOdometry(true, &moved);
  EXPECT_LT(std::fabs(with_fix), 1.5 * 3.14159265 / 180.0) << with_fix * 57.3 << " deg";
  EXPECT_NEAR(moved, 400.0, 25.0);
  // Without the fix the odometry's turn ends up in the box.
  const double without = pushWithDriftingOdometry(false, &moved);
  EXPECT_GT(std::fabs(without), 3.0 * 3.14159265 / 180.0) << without * 57.3 << " deg";
}

TEST(PilotMachine, EachStrokeTellsTheTrackerWhereThePushingModelExpectsTheBox) {
  // The model's tracker merges no views while a stroke walks and, when it
  // ends, moves the model by what the Pilot expected the stroke to do
  // (vision::TargetTracker::expectMoved): once per stroke, close to what
  // the stroke did, and within the sigma it gives.
  ExactWorld w = frontOfBox();
  Pilot p;
  msg::PilotRequest r = makePilotRequest(msg::PilotRequest::kPushTarget, 13);
  r.push_distance_mm = 400.0f;
  ASSERT_EQ(w.run(p, 400.0, &r), 1);
  EXPECT_EQ(w.events[0].result, msg::PilotEvent::kSuccess) << w.events[0].text;
  ASSERT_GE(w.push_queues, 2);
  ASSERT_EQ(w.box_motions.size(), w.push_moves.size());
  EXPECT_EQ(w.moving_while_idle, 0);
  EXPECT_FALSE(p.boxMoving());
  for (std::size_t i = 0; i < w.push_moves.size(); ++i) {
    const Pose& did = w.push_moves[i];
    const Pose& expected = w.box_motions[i].moved;
    const double moved = std::hypot(did.x, did.y);
    EXPECT_GT(moved, 5.0) << i;
    EXPECT_LT(std::hypot(expected.x - did.x, expected.y - did.y), w.box_motions[i].sigma_mm) << i;
    EXPECT_LT(std::fabs(angleDiff(expected.theta, did.theta)), w.box_motions[i].sigma_rad) << i;
    EXPECT_GT(w.box_motions[i].sigma_mm, 0.0);
  }
}

TEST(PilotMachine, PushStrokesRunOutAndBackFromTheModellingRange) {
  // MuJoCo push trial 19 (seed 1): the first stroke began from a model taken
  // at the push start, the chest 60 mm from a long face, which missed the
  // far end (the belief's start 38 mm / 3.4 deg off), and after the stroke
  // the head, moving to look, kicked the box it touched.  Every stroke now
  // begins at the modelling range and walks back there, along its own line,
  // before the head moves.
  ExactWorld w = frontOfBox();
  Pilot p;
  const PilotTuning tune;
  msg::PilotRequest r = makePilotRequest(msg::PilotRequest::kPushTarget, 12);
  r.push_distance_mm = 400.0f;
  ASSERT_EQ(w.run(p, 400.0, &r), 1);
  EXPECT_EQ(w.events[0].result, msg::PilotEvent::kSuccess) << w.events[0].text;
  ASSERT_GE(w.push_queues, 2);
  EXPECT_GE(w.first_push_from_mm, tune.model_range_mm - 45.0);
  // Back off the face after every stroke: the chest never stays at it.
  EXPECT_GE(w.min_gap_after_push, tune.standoff_mm);
  EXPECT_GE(std::hypot(w.box.pose.x - w.robot.x, w.box.pose.y - w.robot.y), tune.model_range_mm - 45.0);
}

// MuJoCo push trial 194 (seed 1, --walk-noise 0): seen from beyond the end
// of a short face, the box's heading turned with the viewpoint (a step of 55 mm
// to one side turned it 8 deg the other way), so each approach to the push
// start placed the start on the other side of the robot, and the robot
// walked to and fro until the time ran out.  Once in the start's corridor
// and not there after a few steps, the placing walks take over and the
// stroke goes.
TEST(PilotMachine, AStartThatMovesWithTheViewpointDoesNotHoldThePushBack) {
  // The views' heading is 0.1 rad off to either side, so the push's
  // belief turns as the robot moves; what counts here is that it pushes.
  const auto run = [](int corridor_steps, int* queues, double* moved_mm) {
    ExactWorld w;
    w.box.pose = Pose(600.0, 100.0, 0.5);
    w.box.size_x_mm = 100.0;
    w.box.size_y_mm = 160.0;
    w.view_sway_rad = 0.1;
    // Behind the box, 60 mm off its centre line, facing along it.
    const Vec2 s = w.box.pose.transform(Vec2(-350.0, 60.0));
    w.robot = Pose(s.x(), s.y(), w.box.pose.theta);
    const Box start = w.box;
    PilotTuning t;
    t.corridor_steps = corridor_steps;
    Pilot p(t);
    msg::PilotRequest r = makePilotRequest(msg::PilotRequest::kPushTarget, 31);
    r.push_angle_rad = 0.0f;
    r.push_distance_mm = 200.0f;
    r.time_limit_s = 120.0f;
    w.run(p, 150.0, &r);
    *queues = w.push_queues;
    *moved_mm = std::hypot(w.box.pose.x - start.pose.x, w.box.pose.y - start.pose.y);
    return w.events.empty() ? msg::PilotEvent{} : w.events[0];
  };
  int queues = 0;
  double moved = 0.0;
  const msg::PilotEvent e = run(PilotTuning{}.corridor_steps, &queues, &moved);
  EXPECT_NE(e.reason, msg::PilotEvent::kTimeout) << e.text;
  EXPECT_GE(queues, 1);
  EXPECT_NEAR(moved, 200.0, 30.0);
  // Without the limit the approach never ends.
  const msg::PilotEvent held = run(1000, &queues, &moved);
  EXPECT_EQ(held.reason, msg::PilotEvent::kTimeout) << held.text;
  EXPECT_EQ(queues, 0);
  EXPECT_LT(moved, 1.0);
}

TEST(PilotMachine, AStrokeAlongALongBoxStartsWithTheChestClearOfTheFace) {
  // The modelling range less the chest's reach to a long box's face leaves
  // no gap at all (290 - 320 mm); the stroke starts at the floor instead
  // (MuJoCo push trial 22, seed 1: the walk to a 60 mm start touched the box).
  ExactWorld w = frontOfBox();
  Pilot p;
  const PilotTuning tune;
  msg::PilotRequest r = makePilotRequest(msg::PilotRequest::kPushTarget, 14);
  r.push_angle_rad = 1.5707963f;   // along the box's 400 mm length, from its -y face
  r.push_distance_mm = 200.0f;
  ASSERT_EQ(w.run(p, 400.0, &r), 1);
  EXPECT_EQ(w.events[0].result, msg::PilotEvent::kSuccess) << w.events[0].text;
  ASSERT_GE(w.push_queues, 1);
  const double at_face = 0.5 * w.box.size_y_mm + pilot::defaultFootprint().front_mm;
  ASSERT_LT(tune.model_range_mm - at_face, tune.stroke_gap_min_mm);
  // The chest 100 mm from the face, not 60.
  EXPECT_GE(w.first_push_from_mm - at_face, 85.0);
}

TEST(PilotMachine, StrokeEndSeenFromAfarIsMeasuredAgainFromNearer) {
  // MuJoCo push trial 1 (seed 1): each stroke walks back to where it began,
  // so its end is modelled with the box about 500 mm away, where the box
  // top is seen at a grazing angle and the model's heading was 2.5-3.3 deg
  // off, the same way each time; the belief took it all (7 deg off after
  // three strokes) and the Pilot claimed a failure the box had not made.
  // The next placing walk's model, from the modelling range, measures the
  // stroke's end again.  Here views from beyond 460 mm are 3 deg off and
  // the box never turns: the belief must stay near the truth.
  ExactWorld w = frontOfBox();
  w.far_from_mm = 460.0;
  w.far_heading_rad = 0.052;
  Pilot p;
  msg::PilotRequest r = makePilotRequest(msg::PilotRequest::kPushTarget, 14);
  r.push_distance_mm = 500.0f;
  const Box start = w.box;
  ASSERT_EQ(w.run(p, 600.0, &r), 1);
  ASSERT_GE(w.push_queues, 3);
  EXPECT_EQ(w.events[0].result, msg::PilotEvent::kSuccess) << w.events[0].text;
  // The Pilot's own world may be turned from the truth (its first model
  // was a far one); the turn it believes since the push began may not.
  const Pose believed = p.worldFromOdom() * p.box().pose;
  EXPECT_LT(std::fabs(angleDiff(believed.theta, p.startBox().pose.theta)), 0.035) << w.events[0].text;
  EXPECT_LT(std::fabs(angleDiff(w.box.pose.theta, start.pose.theta)), 1e-9);
}

TEST(PilotMachine, TurnedBoxIsTurnedBackByPushingPastTheEndOfANarrowFace) {
  // MuJoCo push trial 54 (seed 1): a 157 mm face pushed with a 160 mm
  // chest turned the box 7 deg in the first stroke, and no line on the
  // face could turn it back (the chest covers the centre from any of
  // them); after four strokes on the centre it stood 10 deg off.  Here
  // every mm pushed turns the box 0.3 mrad (0.12 rad over the push); the
  // Pilot pushes with the chest's edge near the face's end to turn it back.
  ExactWorld w = frontOfBox();
  w.box.size_x_mm = 300.0;
  w.box.size_y_mm = 150.0;   // the back face (pushed along +x) is 150 mm long
  w.push_turn_rad_per_mm = 0.0003;
  w.push_model_turns = true;
  Pilot p;
  msg::PilotRequest r = makePilotRequest(msg::PilotRequest::kPushTarget, 15);
  r.push_distance_mm = 400.0f;
  const Box start = w.box;
  ASSERT_EQ(w.run(p, 600.0, &r), 1);
  EXPECT_EQ(w.events[0].result, msg::PilotEvent::kSuccess) << w.events[0].text;
  EXPECT_LT(std::fabs(angleDiff(w.box.pose.theta, start.pose.theta)), 0.07) << w.events[0].text;
  EXPECT_GT(w.max_push_offset_mm, 0.5 * start.size_y_mm) << "never pushed past the face's end";
  const Vec2 d = start.pose.inverseTransform(Vec2(w.box.pose.x, w.box.pose.y));
  EXPECT_NEAR(std::hypot(d.x(), d.y()), 400.0, 40.0) << w.events[0].text;
}

TEST(PilotMachine, PushStrokesStartFromACompleteModel) {
  // MuJoCo push trial 14 (seed 1): from 370 mm a 299 mm face stayed cut at
  // both ends, and the stroke taken from that model put the belief 50 mm
  // off.  The Pilot looks again, then from farther back, before a stroke.
  ExactWorld w = frontOfBox();
  w.cut_near_mm = 380.0;
  w.cut_clear_mm = 440.0;
  w.cut_shift = Vec2(-40.0, 0.0);
  Pilot p;
  msg::PilotRequest r = makePilotRequest(msg::PilotRequest::kPushTarget, 13);
  r.push_distance_mm = 300.0f;
  const Box start = w.box;
  ASSERT_EQ(w.run(p, 400.0, &r), 1);
  EXPECT_EQ(w.events[0].result, msg::PilotEvent::kSuccess) << w.events[0].text;
  EXPECT_TRUE(w.cut_cleared);
  EXPECT_FALSE(w.cut_at_first_push);
  const Vec2 d = start.pose.inverseTransform(Vec2(w.box.pose.x, w.box.pose.y));
  EXPECT_NEAR(d.x(), 300.0, 15.0) << w.events[0].text;
}

TEST(PilotMachine, PushFromEverySide) {
  for (int face = 0; face < 4; ++face) {
    ExactWorld w = frontOfBox();
    Pilot p;
    msg::PilotRequest r = makePilotRequest(msg::PilotRequest::kPushTarget, 20 + face);
    r.push_angle_rad = static_cast<float>(pilot::faceAngle(face));
    r.push_distance_mm = 250.0f;
    const Box start = w.box;
    ASSERT_EQ(w.run(p, 400.0, &r), 1) << face;
    EXPECT_EQ(w.events.back().result, msg::PilotEvent::kSuccess) << face << " " << w.events.back().text;
    const Vec2 d = start.pose.inverseTransform(Vec2(w.box.pose.x, w.box.pose.y));
    EXPECT_NEAR(d.x(), 250.0 * std::cos(pilot::faceAngle(face)), 20.0) << face;
    EXPECT_NEAR(d.y(), 250.0 * std::sin(pilot::faceAngle(face)), 20.0) << face;
  }
}

TEST(PilotMachine, StaleModelAfterAStrokeIsNotTakenForAFreshView) {
  // Cognition keeps publishing its model, stamped with each frame, when no
  // view merges any more (the box pushed out of the model's gate): the
  // Pilot must not read the old box position as "the box did not move" and
  // push on, nor claim success; it ends with the target lost.
  ExactWorld w = frontOfBox();
  w.count_views = true;
  w.blind_after_contact = true;
  Pilot p;
  msg::PilotRequest r = makePilotRequest(msg::PilotRequest::kPushTarget, 30);
  r.push_distance_mm = 400.0f;
  const Box start = w.box;
  ASSERT_EQ(w.run(p, 600.0, &r), 1);
  EXPECT_EQ(w.events[0].result, msg::PilotEvent::kFailure) << w.events[0].text;
  EXPECT_EQ(w.events[0].reason, msg::PilotEvent::kTargetLost) << w.events[0].text;
  // One stroke only: no second push on a box believed not to have moved.
  const double moved = std::hypot(w.box.pose.x - start.pose.x, w.box.pose.y - start.pose.y);
  EXPECT_LT(moved, 250.0);
}

TEST(PilotMachine, PoorCloseRangeModelAfterAStrokeStepsBackToReModel) {
  // Views with the chest at the box give a model half as deep and 60 mm
  // off: the Pilot steps back to the modelling range after each stroke and
  // measures the push from there, ending near the requested distance.
  ExactWorld w = frontOfBox();
  w.count_views = true;
  w.close_shrink_mm = 250.0;   // the chest at the face: 220 mm; the push start: 280 mm
  Pilot p;
  EXPECT_NEAR(pushedDistance(w, p, makePilotRequest(msg::PilotRequest::kPushTarget, 31), 400.0), 400.0, 25.0);
  EXPECT_GE(w.back_walks, 2);
}

TEST(PilotMachine, AStrokeEndModelledShortFromAfarIsModelledAgainFromNearer) {
  // MuJoCo push trial 111 (seed 1): a long stroke left a 189 mm box 715 mm
  // away, modelled 150 mm long; the Pilot stepped back twice to model it
  // again and measured the stroke's end from 1075 mm, 8 deg off.  Here
  // views from beyond 500 mm lose 40 % of the length: the Pilot walks
  // nearer to model the stroke's end, and never farther than it stood.
  ExactWorld w = frontOfBox();
  w.count_views = true;
  w.far_cut_from_mm = 500.0;
  Pilot p;
  EXPECT_NEAR(pushedDistance(w, p, makePilotRequest(msg::PilotRequest::kPushTarget, 32), 400.0), 400.0, 25.0);
  EXPECT_LT(w.max_range_after_push, 620.0);
}

TEST(PilotMachine, ABoxPushedOutOfSightIsWalkedNearerToModelTheStrokesEnd) {
  // MuJoCo push trial 188 (seed 1): a long stroke left the box 586 mm away,
  // where it gave four views in 10 s and a model 12-17 deg off.  Here no
  // view comes from beyond 500 mm: the Pilot walks nearer to model it.
  ExactWorld w = frontOfBox();
  w.blind_from_mm = 500.0;
  const Vec2 near = w.box.pose.transform(Vec2(420.0, 0.0));   // seen from the start
  w.robot = Pose(near.x(), near.y(), w.box.pose.theta + 3.14159);
  Pilot p;
  msg::PilotRequest r = makePilotRequest(msg::PilotRequest::kPushTarget, 33);
  r.push_angle_rad = 3.14159265f;   // away from the robot: no walk around the box first
  EXPECT_NEAR(pushedDistance(w, p, r, 400.0), 400.0, 25.0);
  EXPECT_EQ(w.scans, 0) << "scanned for a box it knew was ahead";
}

TEST(PilotMachine, StuckBoxFailsWithReason) {
  ExactWorld w = frontOfBox();
  w.stuck = true;
  Pilot p;
  msg::PilotRequest r = makePilotRequest(msg::PilotRequest::kPushTarget, 9);
  r.push_distance_mm = 300.0f;
  ASSERT_EQ(w.run(p, 400.0, &r), 1);
  EXPECT_EQ(w.events[0].result, msg::PilotEvent::kFailure);
  EXPECT_EQ(w.events[0].reason, msg::PilotEvent::kBoxStuck);
}

TEST(PilotMachine, LostTargetScansTurnsThenFails) {
  ExactWorld w = frontOfBox();
  w.visible = false;
  Pilot p;
  const msg::PilotRequest r = makePilotRequest(msg::PilotRequest::kGotoTarget, 10);
  ASSERT_EQ(w.run(p, 120.0, &r), 1);
  EXPECT_EQ(w.events[0].result, msg::PilotEvent::kFailure);
  EXPECT_EQ(w.events[0].reason, msg::PilotEvent::kTargetLost);
  EXPECT_EQ(w.scans, kDefaultMaxRetries);
  EXPECT_GE(w.queues, kDefaultMaxRetries);   // body turns between scans
}

TEST(PilotMachine, FlippedModelMidApproachIsConfirmedThenFollowed) {
  ExactWorld w = frontOfBox();
  w.flip_after_s = 8.0;   // cognition "corrects" the orientation while we walk round
  Pilot p;
  const msg::PilotRequest r = makePilotRequest(msg::PilotRequest::kGotoTarget, 30);
  ASSERT_EQ(w.run(p, 300.0, &r), 1);
  EXPECT_EQ(w.events[0].result, msg::PilotEvent::kSuccess) << w.events[0].text;
  // The back of the box as now modelled: the old front.
  const Vec2 g = w.box.pose.transform(Vec2(-backGoalX(200.0f, 60.0f), 0.0));
  EXPECT_LT(std::hypot(w.robot.x - g.x(), w.robot.y - g.y()), 15.0);
}

// A box moved by someone while the robot walks round it is the box's
// change, not odometry drift: the world goal of PushToPose stays put.
TEST(PilotMachine, NudgedBoxIsNotMistakenForOdometryDrift) {
  ExactWorld w = frontOfBox();
  w.nudge_after_s = 6.0;
  w.nudge_mm = Vec2(-250.0, 200.0);
  Pilot p;
  msg::PilotRequest r = makePilotRequest(msg::PilotRequest::kPushToPose, 31);
  r.world_x_mm = static_cast<float>(w.box.pose.x + 200.0);
  r.world_y_mm = static_cast<float>(w.box.pose.y);
  r.world_theta_rad = static_cast<float>(w.box.pose.theta);
  ASSERT_EQ(w.run(p, 900.0, &r), 1);
  EXPECT_EQ(w.events[0].result, msg::PilotEvent::kSuccess) << w.events[0].text;
  EXPECT_LT(std::hypot(w.box.pose.x - r.world_x_mm, w.box.pose.y - r.world_y_mm), 40.0);
}

TEST(PilotMachine, BadRequestEndsAtOnce) {
  ExactWorld w = frontOfBox();
  Pilot p;
  msg::PilotRequest r = makePilotRequest(msg::PilotRequest::kPushTarget, 11);   // no distance, no rotation
  EXPECT_FALSE(p.request(r, 0));
  msg::PilotEvent e;
  ASSERT_TRUE(p.popEvent(&e));
  EXPECT_EQ(e.reason, msg::PilotEvent::kBadRequest);
  EXPECT_FALSE(p.popEvent(&e));
  EXPECT_FALSE(p.busy());
  r = makePilotRequest(msg::PilotRequest::kGotoTarget, 12);
  r.subtend_angle_rad = -1.0f;
  EXPECT_FALSE(p.request(r, 0));
  ASSERT_TRUE(p.popEvent(&e));
  EXPECT_EQ(e.request_id, 12u);
  EXPECT_EQ(e.reason, msg::PilotEvent::kBadRequest);
}

TEST(PilotMachine, StopAbortsAtOnceAndNewRequestSupersedes) {
  ExactWorld w = frontOfBox();
  Pilot p;
  const msg::PilotRequest r = makePilotRequest(msg::PilotRequest::kGotoTarget, 13);
  EXPECT_EQ(w.run(p, 3.0, &r), 0);   // under way
  ASSERT_TRUE(p.busy());
  // A new request aborts the running one first.
  const msg::PilotRequest r2 = makePilotRequest(msg::PilotRequest::kGotoTarget, 14);
  p.request(r2, w.now);
  msg::PilotEvent e;
  ASSERT_TRUE(p.popEvent(&e));
  EXPECT_EQ(e.request_id, 13u);
  EXPECT_EQ(e.result, msg::PilotEvent::kAborted);
  EXPECT_TRUE(p.busy());
  w.run(p, 2.0);
  const int aborts = w.aborts;
  msg::PilotRequest stop{};
  stop.kind = msg::PilotRequest::kStop;
  stop.request_id = 15;
  p.request(stop, w.now);
  EXPECT_FALSE(p.busy());
  msg::WaypointQueue q;
  ASSERT_TRUE(p.popWaypoints(&q));
  EXPECT_EQ(q.mode, msg::WaypointQueue::kAbort);
  w.walk(q);
  EXPECT_EQ(w.aborts, aborts + 1);
  ASSERT_TRUE(p.popEvent(&e));
  EXPECT_EQ(e.request_id, 14u);
  EXPECT_EQ(e.result, msg::PilotEvent::kAborted);
  EXPECT_EQ(e.reason, msg::PilotEvent::kStopped);
  ASSERT_TRUE(p.popEvent(&e));
  EXPECT_EQ(e.request_id, 15u);
  EXPECT_EQ(e.result, msg::PilotEvent::kSuccess);
  EXPECT_FALSE(p.popEvent(&e));
}

TEST(PilotMachine, TimeLimitEndsTheRequest) {
  ExactWorld w = frontOfBox();
  Pilot p;
  msg::PilotRequest r = makePilotRequest(msg::PilotRequest::kGotoTarget, 16);
  r.time_limit_s = 4.0f;
  ASSERT_EQ(w.run(p, 30.0, &r), 1);
  EXPECT_EQ(w.events[0].reason, msg::PilotEvent::kTimeout);
}

// The request may carry a later clock sample than the ticks that follow it
// (hosts feed odometry and exposure times): no instant time-out.
TEST(PilotMachine, TimeLimitCountsFromTheRequestWhateverTheClockOrder) {
  Pilot p;
  msg::PilotRequest r = makePilotRequest(msg::PilotRequest::kGotoTarget, 18);
  r.time_limit_s = 10.0f;
  p.tick(1000000);
  ASSERT_TRUE(p.request(r, 5000000));
  p.tick(4900000);   // an older sample than the request's
  p.tick(9000000);
  msg::PilotEvent e;
  EXPECT_FALSE(p.popEvent(&e));
  p.tick(15100000);
  ASSERT_TRUE(p.popEvent(&e));
  EXPECT_EQ(e.reason, msg::PilotEvent::kTimeout);
}

// The box seen after a stroke is placed by the robot's corrected walk: a
// turn under-reported by odometry rotates the box about the robot, a short
// scale moves it along the walk.
TEST(PilotPush, BoxSeenAfterAWalkIsPlacedByTheCorrectedWalk) {
  const Pose origin(0.0, 0.0, 0.0);
  // Exact odometry: unchanged.
  Pose b = correctedForOdometry(origin, Pose(200.0, 0.0, 0.3), 200.0, Pose(400.0, 50.0, 0.1), 1.0, 1.0, 0.0);
  EXPECT_NEAR(b.x, 400.0, 1e-9);
  EXPECT_NEAR(b.y, 50.0, 1e-9);
  EXPECT_NEAR(b.theta, 0.1, 1e-9);
  // A quarter turn that was truly 10 % more: the box 300 mm ahead is turned with the robot.
  b = correctedForOdometry(origin, Pose(0.0, 0.0, 1.5707963), 0.0, Pose(0.0, 300.0, 0.0), 1.0, 1.1, 0.0);
  EXPECT_NEAR(b.x, 300.0 * std::cos(1.1 * 1.5707963), 0.01);
  EXPECT_NEAR(b.y, 300.0 * std::sin(1.1 * 1.5707963), 0.01);
  EXPECT_NEAR(b.theta, 0.15707963, 1e-6);
  // 200 mm walked that were truly 220: the box 100 mm ahead is 20 mm farther.
  b = correctedForOdometry(origin, Pose(200.0, 0.0, 0.0), 200.0, Pose(300.0, 0.0, 0.0), 1.1, 1.0, 0.0);
  EXPECT_NEAR(b.x, 320.0, 1e-6);
  EXPECT_NEAR(b.y, 0.0, 1e-6);
  // Heading drift along a straight walk: the robot ends turned and off to that side.
  b = correctedForOdometry(origin, Pose(200.0, 0.0, 0.0), 200.0, Pose(300.0, 0.0, 0.0), 1.0, 1.0, 0.0005);
  EXPECT_NEAR(b.theta, 0.1, 1e-9);
  EXPECT_GT(b.y, 15.0);   // left: 200 mm at 0.05 rad plus 100 mm at 0.1 rad
  EXPECT_LT(b.y, 21.0);
}

TEST(PilotPush, TerminationBandAndStrokeAim) {
  // 10 % of the request (at least 12 mm): inside the request's 15 %.
  PushTermination t = pushTermination(400.0, 0.0, 390.0, 0.0, 0.06);
  EXPECT_DOUBLE_EQ(t.band_mm, 40.0);
  EXPECT_TRUE(t.done_t);
  EXPECT_FALSE(t.over);
  EXPECT_TRUE(t.done_r);
  t = pushTermination(400.0, 0.0, 380.0, 0.0, 0.06);   // 20 mm short: push on (more than 40 % of the band)
  EXPECT_FALSE(t.done_t);
  t = pushTermination(400.0, 0.0, 441.0, 0.1, 0.06);   // beyond the band, within the request: not over; turned
  EXPECT_TRUE(t.done_t);
  EXPECT_FALSE(t.over);
  EXPECT_FALSE(t.done_r);
  t = pushTermination(400.0, 0.0, 461.0, 0.0, 0.06);   // beyond the request's 15 %
  EXPECT_TRUE(t.over);
  t = pushTermination(60.0, 0.0, 73.0, 0.0, 0.06);     // short requests: the 12 mm band is the wider
  EXPECT_TRUE(t.over);
  t = pushTermination(100.0, 0.0, 96.0, 0.0, 0.06);
  EXPECT_DOUBLE_EQ(t.band_mm, 12.0);
  EXPECT_TRUE(t.done_t);
  // Rotation requests: reached from below, either sign.
  EXPECT_TRUE(pushTermination(0.0, 0.4, 0.0, 0.38, 0.06).done_r);
  EXPECT_FALSE(pushTermination(0.0, 0.4, 0.0, 0.3, 0.06).done_r);
  EXPECT_TRUE(pushTermination(0.0, -0.4, 0.0, -0.38, 0.06).done_r);
  EXPECT_FALSE(pushTermination(0.0, -0.4, 0.0, 0.38, 0.06).done_r);
  // The heading the request asked for: within 10 deg of R, either side.
  EXPECT_TRUE(pushTermination(400.0, 0.0, 400.0, 0.16, 0.06).heading_met);
  EXPECT_TRUE(pushTermination(400.0, 0.0, 400.0, -0.17, 0.06).heading_met);
  EXPECT_FALSE(pushTermination(400.0, 0.0, 400.0, 0.18, 0.06).heading_met);
  EXPECT_TRUE(pushTermination(0.0, 0.4, 0.0, 0.25, 0.06).heading_met);
  EXPECT_FALSE(pushTermination(0.0, 0.4, 0.0, 0.2, 0.06).heading_met);
  // Strokes: short of a far goal by 20 % (at least stop_short), 80 % of a near one.
  EXPECT_DOUBLE_EQ(pushStrokeAim(400.0, 35.0), 320.0);
  EXPECT_DOUBLE_EQ(pushStrokeAim(150.0, 35.0), 115.0);
  EXPECT_DOUBLE_EQ(pushStrokeAim(90.0, 35.0), 72.0);
  EXPECT_DOUBLE_EQ(pushStrokeAim(30.0, 35.0), 24.0);
  EXPECT_DOUBLE_EQ(pushStrokeAim(-5.0, 35.0), 0.0);
}

TEST(PilotMachine, PushToPoseReachesAGoalPose) {
  ExactWorld w = frontOfBox();
  Pilot p;
  msg::PilotRequest r = makePilotRequest(msg::PilotRequest::kPushToPose, 17);
  r.world_x_mm = static_cast<float>(w.box.pose.x + 250.0);
  r.world_y_mm = static_cast<float>(w.box.pose.y - 150.0);
  r.world_theta_rad = static_cast<float>(w.box.pose.theta);
  ASSERT_EQ(w.run(p, 900.0, &r), 1);
  EXPECT_EQ(w.events[0].result, msg::PilotEvent::kSuccess) << w.events[0].text;
  EXPECT_LT(std::hypot(w.box.pose.x - r.world_x_mm, w.box.pose.y - r.world_y_mm), 40.0);
}

}  // namespace
}  // namespace hakobu::control
