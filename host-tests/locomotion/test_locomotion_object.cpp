#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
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

TEST(LocomotionObject, SendsNothingUntilItKnowsThePostureThenOneFrameAtATime) {
  Rig r;   // defaults: one-frame messages, one in flight
  r.ready(3);
  EXPECT_TRUE(r.cap.effector.empty());
  r.standing();
  ASSERT_EQ(r.cap.effector.size(), 1u);
  r.ready(7);
  ASSERT_EQ(r.cap.effector.size(), 8u);
  for (std::size_t i = 0; i < r.cap.effector.size(); ++i) {
    EXPECT_EQ(r.cap.effector[i].num_frames, 1u);
    EXPECT_EQ(r.cap.effector[i].first_frame, i);
    EXPECT_EQ(r.cap.effector[i].timestamp_us, r.clock.t + 8000u * i);
  }
  EXPECT_EQ(r.cap.odometry.size(), 2u);   // every 4 frames
}

TEST(LocomotionObject, SendsNothingUntilItKnowsThePostureThenDoubleBuffers) {
  LocomotionConfig c;
  c.frames_per_message = 4;
  c.messages_in_flight = 2;
  Rig r(c);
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
  for (int i = 0; i < 1600 && r.obj.executor().state() == msg::WaypointStatus::kRunning; ++i) r.ready(1);
  EXPECT_EQ(r.obj.executor().state(), msg::WaypointStatus::kDone);
  r.ready(4);   // the odometry of the last frames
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
  r.ready(160);
  const msg::EffectorCommand last = r.cap.effector.back();
  r.deliver("Waypoints", plan(msg::WaypointQueue::kEmergencyStop, 2));
  EXPECT_EQ(r.obj.executor().state(), msg::WaypointStatus::kStopped);
  const std::size_t n = r.cap.effector.size();
  r.ready(8);
  ASSERT_EQ(r.cap.effector.size(), n + 8);
  for (std::size_t i = n; i < r.cap.effector.size(); ++i)
    for (std::uint32_t f = 0; f < r.cap.effector[i].num_frames; ++f)
      for (int j = 0; j < ers7::kNumJoints; ++j)
        EXPECT_EQ(r.cap.effector[i].joint_urad[f][j], last.joint_urad[last.num_frames - 1][j]) << i << " " << j;
  EXPECT_EQ(r.cap.odometry.back().vx_mm_s, 0.0f);
  // A new plan releases the stop.
  r.deliver("Waypoints", plan(msg::WaypointQueue::kReplace, 3, msg::Waypoint::kTurn, 0, 0, 0.3f));
  EXPECT_FALSE(r.obj.walk().stopped());
  for (int i = 0; i < 1200 && r.obj.executor().state() == msg::WaypointStatus::kRunning; ++i) r.ready(1);
  EXPECT_EQ(r.obj.executor().state(), msg::WaypointStatus::kDone);
}

TEST(LocomotionObject, EmergencyStopRewritesAMessageTheRobotCommRefused) {
  Rig r;
  r.standing();
  r.deliver("Waypoints", plan(msg::WaypointQueue::kReplace, 1, msg::Waypoint::kEgocentric, 1000, 0, 0));
  r.ready(120);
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
  r.ready(100);   // 0.8 s
  EXPECT_EQ(r.obj.executor().state(), msg::WaypointStatus::kRunning);
  r.ready(40);   // past 1 s
  EXPECT_EQ(r.obj.counters().plan_watchdog_aborts, 1u);
  EXPECT_EQ(r.obj.executor().state(), msg::WaypointStatus::kAborted);
  r.ready(400);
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
  r.ready(200);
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
  r.ready(32);
  // The legs are commanded faster than the executor asks: 1 / 0.8.
  EXPECT_NEAR(r.obj.walk().target().vx_mm_s, r.obj.executor().velocity().vx_mm_s / 0.8, 1.0);
  for (int i = 0; i < 1200 && r.obj.executor().state() == msg::WaypointStatus::kRunning; ++i) r.ready(1);
  r.ready(4);
  EXPECT_NEAR(r.cap.odometry.back().x_mm, 100, 10);
}

namespace {

// A robot comm as OVirtualRobotComm behaves (and tools/sim's): one frame
// played per 8 ms motion frame from the messages in the order received;
// ready asserted each time a whole message has played.
struct Player {
  Rig& r;
  std::size_t message = 0;     // index into r.cap.effector of the one playing
  std::uint32_t frame = 0;     // next frame in it
  std::int32_t played[ers7::kNumJoints] = {};
  std::uint32_t starved = 0;
  explicit Player(Rig& rig) : r(rig) {}
  // Plays one motion frame; true when some joint moved from the frame before.
  bool play() {
    if (message >= r.cap.effector.size()) {
      ++starved;
      return false;
    }
    const msg::EffectorCommand& e = r.cap.effector[message];
    bool moved = false;
    for (int j = 0; j < ers7::kNumJoints; ++j) {
      moved = moved || e.joint_urad[frame][j] != played[j];
      played[j] = e.joint_urad[frame][j];
    }
    if (++frame >= e.num_frames) {
      frame = 0;
      ++message;
      r.ready(1);   // may send the next message at once
    }
    return moved;
  }
};

// Motion frames that still move after an emergency stop arrives while
// walking, worst over the stop's phase against the message boundaries.
int worstStopLatency(const LocomotionConfig& c, std::uint32_t* starved) {
  Rig r(c);
  Player pl(r);
  r.standing();
  int worst = 0;
  for (int phase = 0; phase < 16; ++phase) {
    r.deliver("Waypoints", plan(msg::WaypointQueue::kReplace, 10u + phase, msg::Waypoint::kEgocentric, 2000, 0, 0.5f));
    int moving = 0;
    for (int i = 0; i < 150 + phase; ++i) moving += pl.play();
    EXPECT_GT(moving, 100) << "walking before the stop, phase " << phase;
    r.deliver("Waypoints", plan(msg::WaypointQueue::kEmergencyStop, 100u + phase));
    int last_moving = 0;
    for (int i = 1; i <= 40; ++i)
      if (pl.play()) last_moving = i;
    if (last_moving > worst) worst = last_moving;
  }
  *starved = pl.starved;
  return worst;
}

}  // namespace

// Issue 7, safety: all motion halts within one motion frame of an
// emergency stop.  Measured in motion frames played by the robot comm.
TEST(LocomotionObject, EmergencyStopLatencyIsOneMotionFrameAtMost) {
  std::uint32_t starved = 0;
  const int frames = worstStopLatency(LocomotionConfig{}, &starved);
  std::printf("e-stop latency (1-frame messages, 1 in flight): %d motion frame(s) at worst\n", frames);
  EXPECT_LE(frames, 1) << "motion frames played after the stop";
  EXPECT_EQ(starved, 0u) << "the robot comm ran out of commands";
}

// The same measure with several-frame, double-buffered messages: the
// frames already handed over play on (what the default avoids).
TEST(LocomotionObject, EmergencyStopLatencyGrowsWithFramesInFlight) {
  LocomotionConfig c;
  c.frames_per_message = 4;
  c.messages_in_flight = 2;
  std::uint32_t starved = 0;
  const int frames = worstStopLatency(c, &starved);
  std::printf("e-stop latency (4-frame messages, 2 in flight): %d motion frames at worst\n", frames);
  EXPECT_GT(frames, 4);
  EXPECT_LE(frames, 8);
  EXPECT_EQ(starved, 0u);
}
