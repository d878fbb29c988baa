#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "firmware/locomotion/LocomotionObject.h"
#include "hal/config/connect_cfg.h"
#include "hal/config/stub_cfg.h"

using namespace hakobu;
using locomotion::LocomotionConfig;
using locomotion::LocomotionObject;

namespace {

// Records what the object's subjects send; can refuse effector messages.
class Capture : public hal::Transport {
 public:
  std::vector<msg::EffectorCommand> effector;
  std::vector<msg::Odometry> odometry;
  std::vector<msg::WaypointStatus> status;
  bool refuse_effector = false;
  bool publish(hal::Port& from, const void* data, std::size_t size) override {
    const std::string name = from.name();
    if (name == "Effector") {
      if (refuse_effector) return false;
      EXPECT_EQ(size, sizeof(msg::EffectorCommand));
      effector.push_back(*static_cast<const msg::EffectorCommand*>(data));
    } else if (name == "Odometry") {
      odometry.push_back(*static_cast<const msg::Odometry*>(data));
    } else if (name == "Status") {
      status.push_back(*static_cast<const msg::WaypointStatus*>(data));
    }
    return true;
  }
  void assertReady(hal::Port&) override {}
};

class FixedClock : public hal::Clock {
 public:
  std::uint64_t t = 1000000;
  std::uint64_t nowUs() const override { return t; }
};

struct Rig {
  LocomotionObject obj;
  Capture cap;
  FixedClock clock;

  explicit Rig(const LocomotionConfig& c = LocomotionConfig{}) : obj(c) {
    for (const char* p : {"Effector", "Odometry", "Status"})
      static_cast<hal::SubjectBase*>(obj.findPort(p, hal::Port::Kind::kSubject))->bind(&cap);
    hal::Context ctx;
    ctx.clock = &clock;
    obj.doInit(ctx);
    obj.doStart();
  }
  template <class T>
  void deliver(const char* port, const T& m) {
    hal::Port* p = obj.findPort(port, hal::Port::Kind::kObserver);
    ASSERT_NE(p, nullptr) << port;
    static_cast<hal::ObserverBase*>(p)->deliver(&m);
  }
  void standing() {
    msg::SensorFrame s{};
    s.num_frames = 4;
    control::WalkEngine stance;
    for (std::uint32_t f = 0; f < 4; ++f)
      for (int l = 0; l < 4; ++l) {
        const ers7::Leg leg = static_cast<ers7::Leg>(l);
        const control::LegAngles& a = stance.stanceAngles(leg);
        s.joint_urad[f][ers7::legJoint(leg, 0)] = static_cast<std::int32_t>(std::lround(a.rotator * 1e6));
        s.joint_urad[f][ers7::legJoint(leg, 1)] = static_cast<std::int32_t>(std::lround(a.elevator * 1e6));
        s.joint_urad[f][ers7::legJoint(leg, 2)] = static_cast<std::int32_t>(std::lround(a.knee * 1e6));
      }
    deliver("Sensor", s);
  }
  // The robot comm asks for the next message n times.
  void ready(int n) {
    auto* e = static_cast<hal::SubjectBase*>(obj.findPort("Effector", hal::Port::Kind::kSubject));
    for (int i = 0; i < n; ++i) e->ready();
  }
};

msg::WaypointQueue plan(std::uint8_t mode, std::uint32_t id, std::uint8_t kind = msg::Waypoint::kEgocentric,
                        float x = 0, float y = 0, float th = 0) {
  msg::WaypointQueue q{};
  q.mode = mode;
  q.queue_id = id;
  if (mode <= msg::WaypointQueue::kReplace) {
    q.num_waypoints = 1;
    q.waypoints[0].kind = kind;
    q.waypoints[0].x_mm = x;
    q.waypoints[0].y_mm = y;
    q.waypoints[0].theta_rad = th;
  }
  return q;
}

}  // namespace

TEST(LocomotionObject, PortsMatchStubCfgAndConnectCfg) {
  LocomotionObject obj;
  EXPECT_STREQ(obj.name(), "Locomotion");
  config::StubCfg stub;
  config::Errors errors;
  ASSERT_TRUE(config::loadStubCfg(HAKOBU_SOURCE_DIR "/firmware/locomotion/stub.cfg", &stub, &errors));
  EXPECT_STREQ(stub.object_name, "Locomotion");
  ASSERT_EQ(stub.count, obj.numPorts());
  for (std::size_t i = 0; i < stub.count; ++i) {
    const config::Service& s = stub.services[i];
    const hal::Port& p = obj.port(i);   // same order as stub.cfg
    EXPECT_STREQ(s.port.port, p.name());
    EXPECT_STREQ(s.port.data, p.type());
    EXPECT_EQ(s.port.direction == config::PortRef::kSubject, p.kind() == hal::Port::Kind::kSubject) << p.name();
  }
  config::ConnectCfg connect;
  ASSERT_TRUE(config::loadConnectCfg(HAKOBU_SOURCE_DIR "/MS/OPEN-R/MW/CONF/CONNECT.CFG", &connect, &errors));
  int lines = 0;
  for (std::size_t i = 0; i < connect.count; ++i)
    for (const config::PortRef* r : {&connect.connections[i].subject, &connect.connections[i].observer}) {
      if (std::strcmp(r->object, "Locomotion") != 0) continue;
      ++lines;
      const hal::Port* p = obj.findPort(
          r->port, r->direction == config::PortRef::kSubject ? hal::Port::Kind::kSubject : hal::Port::Kind::kObserver);
      ASSERT_NE(p, nullptr) << r->port;
      EXPECT_STREQ(p->type(), r->data);
    }
  EXPECT_EQ(lines, 6);
}

TEST(LocomotionObject, SendsNothingUntilItKnowsThePostureThenDoubleBuffers) {
  Rig r;
  r.ready(3);
  EXPECT_TRUE(r.cap.effector.empty());
  r.standing();
  ASSERT_EQ(r.cap.effector.size(), 2u);   // two messages in flight
  r.ready(1);
  ASSERT_EQ(r.cap.effector.size(), 3u);
  for (std::size_t i = 0; i < r.cap.effector.size(); ++i) {
    const msg::EffectorCommand& e = r.cap.effector[i];
    EXPECT_EQ(e.num_frames, 4u);
    EXPECT_EQ(e.first_frame, 4u * i);
    EXPECT_EQ(e.timestamp_us, r.clock.t + 32000u * i);
    EXPECT_EQ(e.joint_mask, 0x7fffu);
    EXPECT_EQ(e.clipped, 0u);
  }
  EXPECT_EQ(r.cap.odometry.size(), 3u);
}

TEST(LocomotionObject, WalksAPlanAndReportsOdometryAndStatus) {
  Rig r;
  r.standing();
  r.deliver("Waypoints", plan(msg::WaypointQueue::kReplace, 42, msg::Waypoint::kEgocentric, 300, 0, 0.5f));
  ASSERT_FALSE(r.cap.status.empty());
  EXPECT_EQ(r.cap.status.back().state, msg::WaypointStatus::kRunning);
  EXPECT_EQ(r.cap.status.back().queue_id, 42u);
  for (int i = 0; i < 400 && r.obj.executor().state() == msg::WaypointStatus::kRunning; ++i) r.ready(1);
  EXPECT_EQ(r.obj.executor().state(), msg::WaypointStatus::kDone);
  const msg::Odometry& o = r.cap.odometry.back();
  const control::Pose2D goal = control::Pose2D() * control::Pose2D(300, 0, 0.5);
  EXPECT_NEAR(o.x_mm, goal.x, 10);
  EXPECT_NEAR(o.y_mm, goal.y, 10);
  EXPECT_NEAR(o.theta_rad, 0.5, 0.05);
  EXPECT_GT(o.sigma_xy_mm, 0);
  EXPECT_NEAR(o.body_height_mm, 112, 8);
  EXPECT_EQ(r.cap.status.back().state, msg::WaypointStatus::kDone);
  EXPECT_EQ(r.cap.status.back().completed, 1u);
  EXPECT_EQ(r.cap.status.back().clipped, 0u);
  // Every joint of every frame sent is within its limits.
  for (const msg::EffectorCommand& e : r.cap.effector)
    for (std::uint32_t f = 0; f < e.num_frames; ++f)
      for (int j = 0; j < ers7::kNumJoints; ++j) {
        EXPECT_GE(e.joint_urad[f][j] * 1e-6, ers7::kJoints[j].min_rad - 1e-6);
        EXPECT_LE(e.joint_urad[f][j] * 1e-6, ers7::kJoints[j].max_rad + 1e-6);
      }
}

TEST(LocomotionObject, EmergencyStopFreezesTheNextFrames) {
  Rig r;
  r.standing();
  r.deliver("Waypoints", plan(msg::WaypointQueue::kReplace, 1, msg::Waypoint::kEgocentric, 1000, 0, 0));
  r.ready(40);
  const msg::EffectorCommand last = r.cap.effector.back();
  r.deliver("Waypoints", plan(msg::WaypointQueue::kEmergencyStop, 2));
  EXPECT_EQ(r.obj.executor().state(), msg::WaypointStatus::kStopped);
  const std::size_t n = r.cap.effector.size();
  r.ready(5);
  ASSERT_EQ(r.cap.effector.size(), n + 5);
  for (std::size_t i = n; i < r.cap.effector.size(); ++i)
    for (std::uint32_t f = 0; f < r.cap.effector[i].num_frames; ++f)
      for (int j = 0; j < ers7::kNumJoints; ++j)
        EXPECT_EQ(r.cap.effector[i].joint_urad[f][j], last.joint_urad[last.num_frames - 1][j]) << i << " " << j;
  EXPECT_EQ(r.cap.odometry.back().vx_mm_s, 0.0f);
  // A new plan releases the stop.
  r.deliver("Waypoints", plan(msg::WaypointQueue::kReplace, 3, msg::Waypoint::kTurn, 0, 0, 0.3f));
  EXPECT_FALSE(r.obj.walk().stopped());
  for (int i = 0; i < 300 && r.obj.executor().state() == msg::WaypointStatus::kRunning; ++i) r.ready(1);
  EXPECT_EQ(r.obj.executor().state(), msg::WaypointStatus::kDone);
}

TEST(LocomotionObject, EmergencyStopRewritesAMessageTheRobotCommRefused) {
  Rig r;
  r.standing();
  r.deliver("Waypoints", plan(msg::WaypointQueue::kReplace, 1, msg::Waypoint::kEgocentric, 1000, 0, 0));
  r.ready(30);
  const msg::EffectorCommand last = r.cap.effector.back();
  r.cap.refuse_effector = true;
  r.ready(1);   // built, refused: pending
  EXPECT_EQ(r.obj.counters().effector_refused, 1u);
  r.deliver("Waypoints", plan(msg::WaypointQueue::kEmergencyStop, 2));
  r.cap.refuse_effector = false;
  r.ready(1);
  const msg::EffectorCommand& e = r.cap.effector.back();
  for (std::uint32_t f = 0; f < e.num_frames; ++f)
    for (int j = 0; j < ers7::kNumJoints; ++j) EXPECT_EQ(e.joint_urad[f][j], last.joint_urad[last.num_frames - 1][j]);
}

TEST(LocomotionObject, PlanWatchdogAbortsAPlanNobodyRefreshes) {
  LocomotionConfig c;
  c.plan_watchdog_us = 1000000;
  Rig r(c);
  r.standing();
  r.deliver("Waypoints", plan(msg::WaypointQueue::kReplace, 5, msg::Waypoint::kEgocentric, 3000, 0, 0));
  r.ready(25);   // 0.8 s
  EXPECT_EQ(r.obj.executor().state(), msg::WaypointStatus::kRunning);
  r.ready(10);   // past 1 s
  EXPECT_EQ(r.obj.counters().plan_watchdog_aborts, 1u);
  EXPECT_EQ(r.obj.executor().state(), msg::WaypointStatus::kAborted);
  r.ready(100);
  EXPECT_FALSE(r.obj.walk().walking());
  EXPECT_EQ(r.cap.status.back().state, msg::WaypointStatus::kAborted);
}

TEST(LocomotionObject, HeadCommandsMoveTheHeadJoints) {
  Rig r;
  r.standing();
  msg::HeadCommand h{};
  h.mode = msg::HeadCommand::kAngles;
  h.tilt_rad = -0.4f;
  h.pan_rad = 0.6f;
  h.nod_rad = 0.3f;
  r.deliver("Head", h);
  r.ready(50);
  const msg::EffectorCommand& e = r.cap.effector.back();
  EXPECT_EQ(e.joint_urad[e.num_frames - 1][ers7::kHeadTilt], -400000);
  EXPECT_EQ(e.joint_urad[e.num_frames - 1][ers7::kHeadPan], 600000);
  EXPECT_EQ(e.joint_urad[e.num_frames - 1][ers7::kHeadNod], 300000);
  h.mode = 7;
  r.deliver("Head", h);
  EXPECT_EQ(r.obj.counters().head_refused, 1u);
}

TEST(LocomotionObject, CalibrationCompensatesTheCommandAndCorrectsOdometry) {
  // A walk that achieves 80 % of every command.
  control::WalkCalSample rows[24];
  for (int i = 0; i < 24; ++i) {
    const int axis = (i / 2) % 3;
    const double c = (40.0 + 10 * (i / 6)) * (i % 2 ? -1 : 1) * (axis == 2 ? 0.01 : 1.0);
    rows[i] = control::WalkCalSample{{0, 0, 0}, {0, 0, 0}, 7};
    rows[i].commanded[axis] = c;
    rows[i].measured[axis] = 0.8 * c;
  }
  control::WalkCalibration cal;
  ASSERT_TRUE(cal.fit(rows, 24, nullptr));
  Rig r;
  r.obj.setCalibration(cal, true);
  r.standing();
  r.deliver("Waypoints", plan(msg::WaypointQueue::kReplace, 1, msg::Waypoint::kEgocentric, 100, 0, 0));
  r.ready(8);
  // The legs are commanded faster than the executor asks: 1 / 0.8.
  EXPECT_NEAR(r.obj.walk().target().vx_mm_s, r.obj.executor().velocity().vx_mm_s / 0.8, 1.0);
  for (int i = 0; i < 300 && r.obj.executor().state() == msg::WaypointStatus::kRunning; ++i) r.ready(1);
  EXPECT_NEAR(r.cap.odometry.back().x_mm, 100, 10);
}
