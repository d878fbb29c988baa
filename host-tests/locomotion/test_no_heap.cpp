// The locomotion object's per-frame path allocates nothing: every global
// operator new in this test binary is counted.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "firmware/locomotion/LocomotionObject.h"

namespace {
std::atomic<unsigned long> g_allocations{0};
}

void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  ++g_allocations;
  return std::malloc(n ? n : 1);
}
void* operator new[](std::size_t n, const std::nothrow_t& t) noexcept { return operator new(n, t); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

using namespace hakobu;

namespace {

class NullTransport : public hal::Transport {
 public:
  unsigned long sent = 0;
  bool publish(hal::Port&, const void*, std::size_t) override {
    ++sent;
    return true;
  }
  void assertReady(hal::Port&) override {}
};

class Clock0 : public hal::Clock {
 public:
  std::uint64_t nowUs() const override { return 0; }
};

}  // namespace

TEST(LocomotionNoHeap, WalkingPlansAndHeadCommandsAllocateNothingPerFrame) {
  static locomotion::LocomotionObject obj;   // constructed before counting
  static NullTransport t;
  static Clock0 clock;
  for (const char* p : {"Effector", "Odometry", "Status"})
    static_cast<hal::SubjectBase*>(obj.findPort(p, hal::Port::Kind::kSubject))->bind(&t);
  hal::Context ctx;
  ctx.clock = &clock;
  obj.doInit(ctx);
  obj.doStart();
  auto* sensor = static_cast<hal::ObserverBase*>(obj.findPort("Sensor", hal::Port::Kind::kObserver));
  auto* waypoints = static_cast<hal::ObserverBase*>(obj.findPort("Waypoints", hal::Port::Kind::kObserver));
  auto* head = static_cast<hal::ObserverBase*>(obj.findPort("Head", hal::Port::Kind::kObserver));
  auto* effector = static_cast<hal::SubjectBase*>(obj.findPort("Effector", hal::Port::Kind::kSubject));
  static msg::SensorFrame s{};
  s.num_frames = 4;
  static msg::WaypointQueue q{};
  q.mode = msg::WaypointQueue::kReplace;
  q.num_waypoints = 3;
  q.waypoints[0].kind = msg::Waypoint::kEgocentric;
  q.waypoints[0].x_mm = 200;
  q.waypoints[1].kind = msg::Waypoint::kArc;
  q.waypoints[1].arc_radius_mm = 300;
  q.waypoints[1].theta_rad = 1;
  q.waypoints[2].kind = msg::Waypoint::kSidestep;
  q.waypoints[2].y_mm = -100;
  static msg::HeadCommand h{};
  h.mode = msg::HeadCommand::kLookAtPoint;
  h.point_mm[0] = 400;
  h.point_mm[2] = -100;
  sensor->deliver(&s);
  const unsigned long before = g_allocations.load();
  EXPECT_GT(before, 0u);   // the counter is live (gtest allocated before this test)
  for (int i = 0; i < 600; ++i) {
    if (i % 100 == 0) {
      q.queue_id = static_cast<std::uint32_t>(i);
      waypoints->deliver(&q);
      head->deliver(&h);
    }
    if (i % 8 == 0) sensor->deliver(&s);
    effector->ready();
  }
  const unsigned long after = g_allocations.load();
  EXPECT_EQ(after, before);
  EXPECT_GT(t.sent, 600u);
  EXPECT_GT(obj.odometry().distance(), 100.0);
}
