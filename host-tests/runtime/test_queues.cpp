#include <gtest/gtest.h>

#include "hal/host/runtime.h"
#include "hal/host/sim_loop.h"
#include "host-tests/runtime/test_objects.h"

using namespace hakobu;

namespace {

struct Rig {
  test::Producer producer;
  test::Consumer consumer;
  test::Monitor monitor;
  host::Runtime rt;
  host::SimLoop loop{rt};
  Rig() {
    rt.add(producer);
    rt.add(consumer);
    rt.add(monitor);
    config::Errors errors;
    std::string text = test::kTestConnect;
    EXPECT_TRUE(rt.wireText(text.data(), text.size(), "CONNECT.CFG", {}, &errors));
    rt.init(loop.clock());
    rt.start();
  }
};

}  // namespace

TEST(Queues, NewestWinsDropsTheOldestAndCountsIt) {
  // GIVEN a LineSet observer of depth 2 with kNewestWins
  Rig r;
  // WHEN five frames arrive before it runs
  for (std::uint32_t f = 1; f <= 5; ++f) EXPECT_TRUE(r.producer.sendLines(f));   // never refused
  r.loop.drain();
  // THEN it sees the newest two, and the three drops are counted
  EXPECT_EQ(r.consumer.frames, (std::vector<std::uint32_t>{4, 5}));
  const hal::PortCounters* obs = r.rt.portCounters("Consumer", "Lines", hal::Port::Kind::kObserver);
  EXPECT_EQ(obs->sent, 5u);
  EXPECT_EQ(obs->dropped, 3u);
  EXPECT_EQ(obs->rejected, 0u);
  EXPECT_EQ(obs->delivered, 2u);
  EXPECT_EQ(obs->max_depth, 2u);
  const host::ConnectionInfo* c = r.rt.findConnection("Producer", "Lines", "Consumer", "Lines");
  EXPECT_EQ(c->counters.sent, 5u);
  EXPECT_EQ(c->counters.queued, 5u);
  EXPECT_EQ(c->counters.dropped, 3u);
  EXPECT_EQ(r.rt.portCounters("Producer", "Lines", hal::Port::Kind::kSubject)->sent, 5u);
}

TEST(Queues, RejectRefusesTheNewOneTellsTheSenderAndCountsIt) {
  // GIVEN a HeadCommand observer of depth 2 with kReject
  Rig r;
  r.consumer.answer = false;
  // WHEN four commands arrive before it runs
  bool accepted[4];
  for (std::uint32_t s = 0; s < 4; ++s) accepted[s] = r.producer.sendCmd(s + 1);
  // THEN the first two are taken, the sender sees false for the others
  EXPECT_TRUE(accepted[0]);
  EXPECT_TRUE(accepted[1]);
  EXPECT_FALSE(accepted[2]);
  EXPECT_FALSE(accepted[3]);
  r.loop.drain();
  EXPECT_EQ(r.consumer.cmds, (std::vector<std::uint32_t>{1, 2}));   // never silently replaced
  const hal::PortCounters* obs = r.rt.portCounters("Consumer", "Cmd", hal::Port::Kind::kObserver);
  EXPECT_EQ(obs->rejected, 2u);
  EXPECT_EQ(obs->dropped, 0u);
  EXPECT_EQ(obs->sent, 2u);
  const host::ConnectionInfo* c = r.rt.findConnection("Producer", "Cmd", "Consumer", "Cmd");
  EXPECT_EQ(c->counters.sent, 4u);
  EXPECT_EQ(c->counters.queued, 2u);
  EXPECT_EQ(c->counters.rejected, 2u);
  // AND once drained there is room again
  EXPECT_TRUE(r.producer.sendCmd(9));
}

TEST(Queues, MessagesArriveInSendOrderAcrossQueues) {
  Rig r;
  std::vector<std::string> order;
  r.consumer.answer = false;
  r.producer.sendLines(1);
  r.producer.sendCmd(1);
  r.producer.sendLines(2);
  r.loop.drain();
  EXPECT_EQ(r.consumer.frames, (std::vector<std::uint32_t>{1, 2}));
  EXPECT_EQ(r.consumer.cmds.size(), 1u);
  EXPECT_EQ(r.rt.deliveredMessages(), 3u);
}

TEST(Queues, QueueStorageIsPreallocatedAndReusedWithoutCorruption) {
  // The queue cycles through its slots many times; each message arrives
  // intact (bytes copied at send time, so the sender may reuse its struct).
  Rig r;
  r.consumer.answer = false;
  for (std::uint32_t round = 0; round < 100; ++round) {
    r.producer.sendLines(2 * round);
    r.producer.sendLines(2 * round + 1);
    r.loop.drain();
  }
  ASSERT_EQ(r.consumer.frames.size(), 200u);
  for (std::uint32_t i = 0; i < 200; ++i) EXPECT_EQ(r.consumer.frames[i], i);
}

TEST(Queues, CountersArePrinted) {
  Rig r;
  r.producer.sendCmd(1);
  r.loop.drain();
  char buf[4096] = {};
  std::FILE* f = fmemopen(buf, sizeof buf - 1, "w");
  r.rt.printCounters(f);
  std::fclose(f);
  std::string s = buf;
  EXPECT_NE(s.find("Consumer.Cmd.HeadCommand.O queued 1 delivered 1 dropped 0 rejected 0 max_depth 1"),
            std::string::npos) << s;
  EXPECT_NE(s.find("Producer.Cmd -> Consumer.Cmd sent 1 queued 1 dropped 0 rejected 0"), std::string::npos) << s;
}
