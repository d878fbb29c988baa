#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "firmware/msg/all.h"
#include "hal/object.h"

using namespace hakobu;

namespace {

class Echo : public hal::Object {
 public:
  Echo() : hal::Object("Echo") {}
  std::vector<std::uint32_t> got;
  int ready_calls = 0;
  hal::Observer<msg::HeadCommand> in_{this, "In", &Echo::onHead};
  hal::Subject<msg::HeadCommand> out_{this, "Out", &Echo::onReady};
  void onHead(const msg::HeadCommand& c) { got.push_back(c.sequence); out_.send(c); }
  void onReady() { ++ready_calls; }
};

// Delivers straight to one observer: the smallest transport.
class Loopback : public hal::Transport {
 public:
  hal::ObserverBase* to = nullptr;
  hal::SubjectBase* from = nullptr;
  int published = 0;
  bool publish(hal::Port&, const void* data, std::size_t) override {
    ++published;
    if (to) to->deliver(data);
    return true;
  }
  void assertReady(hal::Port&) override { if (from) from->ready(); }
};

}  // namespace

TEST(Object, PortsAreListedInDeclarationOrder) {
  Echo e;
  ASSERT_EQ(e.numPorts(), 2u);
  EXPECT_STREQ(e.port(0).name(), "In");
  EXPECT_STREQ(e.port(0).type(), "HeadCommand");
  EXPECT_EQ(e.port(0).kind(), hal::Port::Kind::kObserver);
  EXPECT_STREQ(e.port(1).name(), "Out");
  EXPECT_EQ(e.port(1).kind(), hal::Port::Kind::kSubject);
  EXPECT_EQ(e.findPort("Out", hal::Port::Kind::kSubject), &e.port(1));
  EXPECT_EQ(e.findPort("Out", hal::Port::Kind::kObserver), nullptr);
}

TEST(Object, UnconnectedSubjectRefusesToSend) {
  Echo e;
  msg::HeadCommand c{};
  EXPECT_FALSE(e.out_.send(c));
}

TEST(Object, DeliveryCallsTheMemberAndReadyReachesTheSubject) {
  Echo a, b;
  Loopback t;
  t.to = &b.in_;
  t.from = &a.out_;
  a.out_.bind(&t);
  b.in_.bind(&t);
  msg::HeadCommand c{};
  c.sequence = 7;
  EXPECT_TRUE(a.out_.send(c));
  ASSERT_EQ(b.got.size(), 1u);
  EXPECT_EQ(b.got[0], 7u);
  EXPECT_EQ(b.in_.counters().delivered, 1u);
  b.in_.assertReady();
  EXPECT_EQ(a.ready_calls, 1);
}
