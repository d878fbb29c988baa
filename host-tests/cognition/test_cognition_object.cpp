// The Cognition object: its ports match the object plan and its stub.cfg;
// LineSets become TargetModels (every frame) and view planning drives the
// head until the model is complete; odometry places views in the world;
// without a Pilot, requests fail cleanly.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "firmware/cognition/CognitionObject.h"
#include "hal/config/stub_cfg.h"
#include "host-tests/cognition/fake_head.h"
#include "host-tests/cognition/synthetic_box.h"

using namespace hakobu;
using cognition::CognitionObject;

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

// Projects by rendering the synthetic box as the head angles in the LineSet see it.
struct SceneProjector : vision::LineProjector {
  test::Box box;
  test::PanTiltHead head;
  int project(const msg::LineSet& l, const vision::RoleTable&, float, vision::PlaneView* out) const override {
    vision::AimAngles a;
    a.tilt_rad = l.head_urad[0] * 1e-6f;
    a.pan_rad = l.head_urad[1] * 1e-6f;
    a.nod_rad = l.head_urad[2] * 1e-6f;
    *out = test::look(test::defaultSpec(), box, head, a);
    int n = 0;
    for (int r = 0; r < 3; ++r) n += out->count[r];
    return n;
  }
};

vision::RoleTable roles() {
  const char* names[] = {"unclassified", "unsaturated", "green", "yellow", "orange", "pink", "blue"};
  vision::RoleTable t;
  vision::SpecError err;
  EXPECT_TRUE(vision::bindRoles(test::defaultSpec(), names, 7, "default.col", &t, &err)) << err.text;
  return t;
}

hal::SubjectBase& subject(CognitionObject& o, const char* name) {
  return static_cast<hal::SubjectBase&>(*o.findPort(name, hal::Port::Kind::kSubject));
}
hal::ObserverBase& observer(CognitionObject& o, const char* name) {
  return static_cast<hal::ObserverBase&>(*o.findPort(name, hal::Port::Kind::kObserver));
}

}  // namespace

TEST(CognitionObject, PortsMatchTheObjectPlanAndTheStub) {
  CognitionObject o;
  EXPECT_STREQ(o.name(), "Cognition");
  struct Want { const char* name; const char* type; hal::Port::Kind kind; };
  const Want want[] = {{"Target", "TargetModel", hal::Port::Kind::kSubject},
                       {"Head", "HeadCommand", hal::Port::Kind::kSubject},
                       {"Waypoints", "WaypointQueue", hal::Port::Kind::kSubject},
                       {"Event", "PilotEvent", hal::Port::Kind::kSubject},
                       {"Lines", "LineSet", hal::Port::Kind::kObserver},
                       {"Odometry", "Odometry", hal::Port::Kind::kObserver},
                       {"Status", "WaypointStatus", hal::Port::Kind::kObserver},
                       {"Request", "PilotRequest", hal::Port::Kind::kObserver}};
  ASSERT_EQ(o.numPorts(), 8u);
  config::StubCfg stub;
  config::Errors errors;
  ASSERT_TRUE(config::loadStubCfg(HAKOBU_SOURCE_DIR "/firmware/cognition/stub.cfg", &stub, &errors));
  EXPECT_STREQ(stub.object_name, "Cognition");
  ASSERT_EQ(stub.count, 8u);
  for (std::size_t i = 0; i < 8; ++i) {
    EXPECT_STREQ(o.port(i).name(), want[i].name);
    EXPECT_STREQ(o.port(i).type(), want[i].type);
    EXPECT_EQ(o.port(i).kind(), want[i].kind);
    EXPECT_STREQ(stub.services[i].port.port, want[i].name);
    EXPECT_STREQ(stub.services[i].port.data, want[i].type);
  }
  EXPECT_EQ(observer(o, "Lines").overflow(), hal::Overflow::kNewestWins);
  EXPECT_EQ(observer(o, "Odometry").overflow(), hal::Overflow::kNewestWins);
  EXPECT_EQ(observer(o, "Status").overflow(), hal::Overflow::kReject);
  EXPECT_EQ(observer(o, "Request").overflow(), hal::Overflow::kReject);
}

TEST(CognitionObject, LinesBecomeAModelAndViewPlanningCompletesIt) {
  CognitionObject o;
  o.setTarget(test::defaultSpec(), roles());
  SceneProjector proj;
  proj.box.cx = 240;
  proj.box.cy = 40;
  proj.box.heading = 3.0f;
  proj.box.length = 350;
  proj.box.width = 150;
  o.setProjector(&proj);
  o.setAimer(&proj.head);
  Capture<msg::TargetModel> targets;
  Capture<msg::HeadCommand> heads;
  subject(o, "Target").bind(&targets);
  subject(o, "Head").bind(&heads);
  msg::LineSet l{};
  vision::AimAngles a;
  ASSERT_EQ(proj.head.aim(240, -200, 90, &a), vision::AimStatus::kOk);
  for (int frame = 0; frame < 60; ++frame) {
    if (!heads.got.empty()) {   // the head gets where it was told
      a.tilt_rad = heads.got.back().tilt_rad;
      a.pan_rad = heads.got.back().pan_rad;
      a.nod_rad = heads.got.back().nod_rad;
    }
    l.frame_number = frame;
    l.timestamp_us = 33367ull * frame;
    l.head_urad[0] = static_cast<std::int32_t>(std::lround(a.tilt_rad * 1e6));
    l.head_urad[1] = static_cast<std::int32_t>(std::lround(a.pan_rad * 1e6));
    l.head_urad[2] = static_cast<std::int32_t>(std::lround(a.nod_rad * 1e6));
    observer(o, "Lines").deliver(&l);
  }
  ASSERT_EQ(targets.got.size(), 60u);   // one model per LineSet
  const msg::TargetModel& m = targets.got.back();
  EXPECT_EQ(m.present, 1);
  EXPECT_EQ(m.resolved, 1);
  EXPECT_EQ(m.missing, 0);
  EXPECT_EQ(m.view_status, static_cast<std::uint8_t>(vision::ViewPlan::Status::kComplete));
  EXPECT_NEAR(m.length_mm, 350, 1);
  EXPECT_NEAR(m.width_mm, 150, 1);
  EXPECT_NEAR(m.x_mm, 240, 1);
  EXPECT_NEAR(m.y_mm, 40, 1);
  EXPECT_NEAR(std::fabs(vision::normalizeAngle(m.orientation_rad - 3.0f)), 0, 0.01);
  EXPECT_EQ(m.measured, msg::TargetModel::kLengthMeasured | msg::TargetModel::kWidthMeasured |
                            msg::TargetModel::kCentreLocated);
  EXPECT_GE(heads.got.size(), 1u);
  EXPECT_EQ(targets.got.front().missing != 0, true);   // it started from a partial view
  EXPECT_EQ(o.counters().lines, 60u);
}

TEST(CognitionObject, ViewsArePlacedWithTheOdometryAtExposure) {
  CognitionObject o;
  o.setTarget(test::defaultSpec(), roles());
  msg::Odometry a{}, b{};
  a.timestamp_us = 0;
  b.timestamp_us = 100000;
  b.x_mm = 100;
  b.theta_rad = 0.2f;
  observer(o, "Odometry").deliver(&a);
  observer(o, "Odometry").deliver(&b);
  test::Box box;   // 500 mm ahead, egocentric
  o.processView(test::render(test::defaultSpec(), box, test::Sight::all(test::Window{})), 1, 50000);
  const vision::TargetEstimate& m = o.tracker().model();
  // Halfway: the robot at (50, 0) heading 0.1.
  EXPECT_NEAR(m.centre.x, 50 + 500 * std::cos(0.1f), 0.5f);
  EXPECT_NEAR(m.centre.y, 500 * std::sin(0.1f), 0.5f);
  EXPECT_NEAR(vision::normalizeAngle(m.heading_rad - (box.heading + 0.1f)), 0, 1e-3);
}

TEST(CognitionObject, WithoutAPilotRequestsFailWithAReason) {
  CognitionObject o;
  Capture<msg::PilotEvent> events;
  subject(o, "Event").bind(&events);
  msg::PilotRequest r{};
  r.request_id = 42;
  observer(o, "Request").deliver(&r);
  ASSERT_EQ(events.got.size(), 1u);
  EXPECT_EQ(events.got[0].request_id, 42u);
  EXPECT_EQ(events.got[0].result, msg::PilotEvent::kFailure);
  EXPECT_STREQ(events.got[0].text, "no pilot in this cognition object");
}

TEST(CognitionObject, UnprojectedLinesStillGiveAnEmptyModel) {
  CognitionObject o;
  Capture<msg::TargetModel> targets;
  subject(o, "Target").bind(&targets);
  msg::LineSet l{};
  observer(o, "Lines").deliver(&l);
  ASSERT_EQ(targets.got.size(), 1u);
  EXPECT_EQ(targets.got[0].present, 0);
  EXPECT_EQ(o.counters().unprojected, 1u);
}

namespace {

// Floor tape seen from the robot's true pose: the map's orange line y = 400
// (world) in the ego frame, for the landmark role table (orange as its one
// role); nothing for the box's roles.
struct FloorProjector : vision::LineProjector {
  control::Pose2D truth;
  int calls_on_floor = 0;
  int project(const msg::LineSet&, const vision::RoleTable& roles, float top_mm,
              vision::PlaneView* out) const override {
    *out = vision::PlaneView{};
    if (roles.of(4) != vision::LineRole::kFront || top_mm != 0.0f) return 0;
    const Eigen::Vector2d a = truth.inverseTransform({300.0, 400.0}), b = truth.inverseTransform({650.0, 400.0});
    vision::PlaneLine l;
    l.a = {static_cast<float>(a.x()), static_cast<float>(a.y())};
    l.b = {static_cast<float>(b.x()), static_cast<float>(b.y())};
    l.sigma_a_mm = l.sigma_b_mm = 4.0f;
    out->add(vision::LineRole::kFront, l);
    const_cast<FloorProjector*>(this)->calls_on_floor++;
    return 1;
  }
};

struct FixRecorder : cognition::PilotSeam {
  int fixes = 0;
  control::Pose2D last;
  bool request(const msg::PilotRequest&, std::uint64_t) override { return true; }
  void stop(std::uint64_t) override {}
  void onOdometry(const msg::Odometry&) override {}
  void onTarget(const msg::TargetModel&) override {}
  void onWaypointStatus(const msg::WaypointStatus&) override {}
  void onLocalisation(const control::Pose2D& w, float, float, std::uint64_t) override {
    ++fixes;
    last = w;
  }
  void tick(std::uint64_t) override {}
  bool popWaypoints(msg::WaypointQueue*) override { return false; }
  bool popHead(msg::HeadCommand*) override { return false; }
  bool popEvent(msg::PilotEvent*) override { return false; }
  bool busy() const override { return false; }
};

}  // namespace

TEST(CognitionObject, FloorLinesOfTheLandmarkMapCorrectTheOdometrysHeading) {
  CognitionObject o;
  o.setTarget(test::defaultSpec(), roles());
  FloorProjector proj;
  proj.truth = control::Pose2D(0.0, 0.0, 0.0);
  o.setProjector(&proj);
  FixRecorder pilot;
  o.setPilot(&pilot);
  const char* names[] = {"unclassified", "unsaturated", "green", "yellow", "orange", "pink", "blue"};
  vision::LandmarkMap map;
  vision::SpecError err;
  const std::string cfg = "line orange -1000 400 1000 400\nline orange 900 -1000 900 1000\n";
  ASSERT_TRUE(vision::parseLandmarkMap(cfg.data(), cfg.size(), "LANDMARK.CFG", names, 7, &map, &err)) << err.text;
  o.setLandmarks(map);
  // The robot stands at the map's origin; its odometry says it is turned 4 deg.
  const float drift = 4.0f * 3.14159265f / 180.0f;
  msg::Odometry odo{};
  odo.theta_rad = drift;
  msg::LineSet l{};
  for (int frame = 0; frame < 80; ++frame) {
    odo.timestamp_us = l.timestamp_us = 33367ull * frame;
    l.frame_number = frame;
    observer(o, "Odometry").deliver(&odo);
    observer(o, "Lines").deliver(&l);
  }
  EXPECT_EQ(proj.calls_on_floor, 80);
  EXPECT_EQ(o.counters().landmark_frames, 80u);
  EXPECT_NEAR(o.localiser().robot().theta, 0.0, 0.5 * 3.14159265 / 180.0);
  ASSERT_EQ(pilot.fixes, 80);
  // The Pilot's fix takes the odometry's 4 deg out again.
  EXPECT_NEAR(vision::normalizeAngle(static_cast<float>(pilot.last.theta) + drift), 0.0f, 0.5f * 3.14159265f / 180.0f);
  // Views while the legs move are not used.
  msg::LineSet walking = l;
  walking.leg_urad[0] = 100000;
  walking.timestamp_us += 33367;
  observer(o, "Lines").deliver(&walking);
  EXPECT_EQ(o.counters().landmark_frames, 80u);
}
