// The Pilot inside the cognition object (through cognition::PilotAdapter):
// plane-level views of a box become the object's TargetModel, the Pilot
// turns it into waypoint queues on the Waypoints port, an exact walker
// executes them and reports on the Status port, and the request ends in
// one PilotEvent on the Event port.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "firmware/cognition/CognitionObject.h"
#include "firmware/cognition/PilotAdapter.h"
#include "host-tests/cognition/synthetic_box.h"

using namespace hakobu;

namespace {

template <class T>
struct Capture : hal::Transport {
  std::vector<T> got;
  bool publish(hal::Port&, const void* d, std::size_t n) override {
    if (n != sizeof(T)) return false;
    T m;
    std::memcpy(&m, d, sizeof m);
    got.push_back(m);
    return true;
  }
  void assertReady(hal::Port&) override {}
};

hal::SubjectBase& subject(cognition::CognitionObject& o, const char* name) {
  return static_cast<hal::SubjectBase&>(*o.findPort(name, hal::Port::Kind::kSubject));
}
hal::ObserverBase& observer(cognition::CognitionObject& o, const char* name) {
  return static_cast<hal::ObserverBase&>(*o.findPort(name, hal::Port::Kind::kObserver));
}

vision::RoleTable roles() {
  const char* names[] = {"unclassified", "unsaturated", "green", "yellow", "orange", "pink", "blue"};
  vision::RoleTable t;
  vision::SpecError err;
  EXPECT_TRUE(vision::bindRoles(test::defaultSpec(), names, 7, "default.col", &t, &err)) << err.text;
  return t;
}

TEST(PilotInCognition, GotoTheBackThroughTheObjectsPorts) {
  cognition::CognitionObject o;
  o.setTarget(test::defaultSpec(), roles());
  cognition::PilotAdapter pilot;
  o.setPilot(&pilot);
  Capture<msg::WaypointQueue> queues;
  Capture<msg::PilotEvent> events;
  Capture<msg::HeadCommand> heads;
  Capture<msg::TargetModel> targets;
  subject(o, "Waypoints").bind(&queues);
  subject(o, "Event").bind(&events);
  subject(o, "Head").bind(&heads);
  subject(o, "Target").bind(&targets);

  // The box in the world: 300 mm long (its own y), 150 deep, front toward the robot.
  const control::Pose2D box_world(700.0, 100.0, 3.0);
  const float length = 300.0f, width = 150.0f;
  control::Pose2D robot(0.0, 0.0, 0.0);
  double distance = 0.0;
  std::uint64_t t = 0;
  std::size_t done_queues = 0;
  std::uint32_t frame = 0;
  std::uint64_t walk_until = 0;
  bool requested = false;
  msg::WaypointStatus status{};
  for (int step = 0; step < 20000 && events.got.empty(); ++step) {
    t += 33367;
    msg::Odometry odo{};
    odo.timestamp_us = t;
    odo.x_mm = static_cast<float>(robot.x);
    odo.y_mm = static_cast<float>(robot.y);
    odo.theta_rad = static_cast<float>(robot.theta);
    odo.distance_mm = static_cast<float>(distance);
    observer(o, "Odometry").deliver(&odo);
    // What the camera sees: the box in the egocentric frame, all lines in view.
    const control::Pose2D ego = robot.inverse() * box_world;
    test::Box b;
    b.cx = static_cast<float>(ego.x);
    b.cy = static_cast<float>(ego.y);
    b.heading = static_cast<float>(ego.theta);
    b.length = length;
    b.width = width;
    o.processView(test::render(test::defaultSpec(), b, test::Sight::all(test::Window{})), ++frame, t);
    if (!requested && step == 5) {
      msg::PilotRequest r = control::makePilotRequest(msg::PilotRequest::kGotoTarget, 77);
      observer(o, "Request").deliver(&r);
      requested = true;
    }
    // Walk each new queue exactly; report done a little later.
    while (done_queues < queues.got.size()) {
      const msg::WaypointQueue& q = queues.got[done_queues++];
      status.queue_id = q.queue_id;
      if (q.mode == msg::WaypointQueue::kAbort) {
        status.state = msg::WaypointStatus::kAborted;
        continue;
      }
      for (std::uint32_t i = 0; i < q.num_waypoints; ++i) {
        const msg::Waypoint& w = q.waypoints[i];
        control::Pose2D d(w.x_mm, w.y_mm, w.theta_rad);
        if (w.kind == msg::Waypoint::kTurn) d = control::Pose2D(0.0, 0.0, w.theta_rad);
        if (w.kind == msg::Waypoint::kSidestep) d = control::Pose2D(0.0, w.y_mm, 0.0);
        ASSERT_NE(w.kind, msg::Waypoint::kAbsolute);
        distance += std::hypot(d.x, d.y);
        robot = robot * d;
      }
      status.state = msg::WaypointStatus::kRunning;
      walk_until = t + 300000;
    }
    if (status.state == msg::WaypointStatus::kRunning && t >= walk_until) status.state = msg::WaypointStatus::kDone;
    status.timestamp_us = t;
    observer(o, "Status").deliver(&status);
  }
  ASSERT_EQ(events.got.size(), 1u);
  RecordProperty("queues", static_cast<int>(queues.got.size()));
  RecordProperty("frames", static_cast<int>(frame));
  EXPECT_EQ(events.got[0].request_id, 77u);
  EXPECT_EQ(events.got[0].result, msg::PilotEvent::kSuccess) << events.got[0].text;
  EXPECT_GT(queues.got.size(), 5u);   // it walked round the box in short steps
  // At the back of the box, facing it.
  const Eigen::Vector2d goal = box_world.transform(Eigen::Vector2d(control::backGoalX(width, 60.0f), 0.0));
  EXPECT_LT(std::hypot(robot.x - goal.x(), robot.y - goal.y()), 25.0);
  EXPECT_LT(std::fabs(control::angleDiff(box_world.theta, robot.theta)), 0.06);
  // The Pilot looked at the box after its walks.
  bool looked = false;
  for (const msg::HeadCommand& h : heads.got) looked = looked || h.mode == msg::HeadCommand::kLookAtPoint;
  EXPECT_TRUE(looked);
}

// A Pilot that pushes: while its stroke runs the object merges no views of
// the box (they are of a box moving with the chest), and when the stroke
// ends the model goes where the stroke's expected motion puts it, for the
// next views to correct.
struct PushingSeam : cognition::PilotSeam {
  bool moving = false;
  bool motion_ready = false;
  control::Pose2D moved;
  bool request(const msg::PilotRequest&, std::uint64_t) override { return true; }
  void stop(std::uint64_t) override {}
  void onOdometry(const msg::Odometry&) override {}
  void onTarget(const msg::TargetModel&) override {}
  void onWaypointStatus(const msg::WaypointStatus&) override {}
  void tick(std::uint64_t) override {}
  bool popWaypoints(msg::WaypointQueue*) override { return false; }
  bool popHead(msg::HeadCommand*) override { return false; }
  bool popEvent(msg::PilotEvent*) override { return false; }
  bool busy() const override { return false; }
  bool boxMoving() const override { return moving; }
  bool popBoxMotion(control::Pose2D* m, float* sigma_mm, float* sigma_rad) override {
    if (!motion_ready) return false;
    motion_ready = false;
    *m = moved;
    *sigma_mm = 50.0f;
    *sigma_rad = 0.1f;
    return true;
  }
};

TEST(PilotInCognition, ViewsWhileThePilotPushesAreNotMergedAndTheStrokesMotionMovesTheModel) {
  cognition::CognitionObject o;
  o.setTarget(test::defaultSpec(), roles());
  PushingSeam pilot;
  o.setPilot(&pilot);
  std::uint64_t t = 0;
  std::uint32_t frame = 0;
  test::Box b;   // 450 mm ahead of the robot at the origin, pushed along its length (its own y)
  b.cx = 450.0f;
  b.cy = 0.0f;
  b.heading = 1.5707963f;
  b.length = 300.0f;
  b.width = 150.0f;
  auto look = [&](int n) {
    for (int i = 0; i < n; ++i) {
      t += 33367;
      msg::Odometry odo{};
      odo.timestamp_us = t;
      observer(o, "Odometry").deliver(&odo);
      o.processView(test::render(test::defaultSpec(), b, test::Sight::all(test::Window{})), ++frame, t);
    }
  };
  look(10);
  ASSERT_TRUE(o.tracker().present());
  const std::uint32_t views = o.tracker().views();
  EXPECT_NEAR(o.tracker().model().centre.x, 450.0f, 2.0f);
  // The stroke: the box goes 150 mm on while the views see it go.
  pilot.moving = true;
  for (int i = 0; i < 10; ++i) {
    b.cx += 15.0f;
    look(1);
  }
  EXPECT_EQ(o.tracker().views(), views);
  EXPECT_EQ(o.counters().pushing, 10u);
  EXPECT_NEAR(o.tracker().model().centre.x, 450.0f, 2.0f);
  // It ends: the Pilot expected 120 mm; the views after it say 150.
  pilot.moving = false;
  pilot.moved = control::Pose2D(120.0, 0.0, 0.0);
  pilot.motion_ready = true;
  look(1);
  EXPECT_EQ(o.counters().box_motions, 1u);
  look(8);
  EXPECT_GT(o.tracker().views(), views);
  EXPECT_NEAR(o.tracker().model().centre.x, 600.0f, 4.0f);
  EXPECT_NEAR(o.tracker().model().centre.y, 0.0f, 4.0f);
  EXPECT_NEAR(o.tracker().model().length_mm, 300.0f, 4.0f);
  EXPECT_EQ(o.tracker().rebases() + o.tracker().rebuilds(), 0u);
}

}  // namespace
