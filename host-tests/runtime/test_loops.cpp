#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "hal/host/realtime_loop.h"
#include "hal/host/runtime.h"
#include "hal/host/sim_loop.h"
#include "host-tests/runtime/test_objects.h"

using namespace hakobu;

namespace {

// A fixed scenario on the simulated clock; returns everything the monitor saw
// and the final counters, as text.
struct Bytes : log::Sink {
  std::vector<std::uint8_t> data;
  bool write(const void* p, std::size_t n) override {
    data.insert(data.end(), static_cast<const std::uint8_t*>(p), static_cast<const std::uint8_t*>(p) + n);
    return true;
  }
};

// *recorded receives the monitor's messages as a hakobu log.
std::string runScenario(std::vector<std::uint8_t>* recorded) {
  Bytes bytes;
  log::LogWriter recorder(bytes);
  recorder.begin();
  test::Producer producer;
  test::Consumer consumer;
  test::Monitor monitor;
  host::Runtime rt;
  rt.add(producer);
  rt.add(consumer);
  rt.add(monitor);
  config::Errors errors;
  std::string text = test::kTestConnect;
  EXPECT_TRUE(rt.wireText(text.data(), text.size(), "CONNECT.CFG", {}, &errors));
  host::SimLoop loop(rt);
  monitor.recorder = &recorder;
  rt.init(loop.clock());
  rt.start();
  std::uint32_t seq = 0, frame = 0;
  loop.every(8000, [&](std::uint64_t) { producer.sendCmd(++seq); });
  loop.every(33367, [&](std::uint64_t) {
    producer.sendLines(++frame);
    producer.sendLines(++frame);   // bursts overflow the depth-2 queue now and then
    producer.sendLines(++frame);
  }, 1000);
  loop.at(500000, [&](std::uint64_t) {
    for (int i = 0; i < 5; ++i) producer.sendCmd(1000 + i);   // a burst some of which is rejected
  });
  loop.runUntil(1000000);
  std::string out;
  for (const std::string& s : monitor.seen) out += s + "\n";
  for (std::uint32_t f : consumer.frames) out += "frame " + std::to_string(f) + "\n";
  char buf[8192] = {};
  std::FILE* f = fmemopen(buf, sizeof buf - 1, "w");
  rt.printCounters(f);
  std::fclose(f);
  out += buf;
  out += "events " + std::to_string(loop.events()) + " now " + std::to_string(loop.nowUs()) + "\n";
  *recorded = bytes.data;
  return out;
}

}  // namespace

TEST(SimLoop, SameInputGivesTheSameOutputBitForBit) {
  std::vector<std::uint8_t> log_a, log_b;
  std::string a = runScenario(&log_a);
  std::string b = runScenario(&log_b);
  EXPECT_EQ(a, b);
  EXPECT_EQ(log_a, log_b);   // the recorded log, byte for byte
  EXPECT_GT(log_a.size(), 126u * 80u);
  EXPECT_NE(a.find("rejected 3"), std::string::npos) << a;   // the burst of 5 into depth 2
  EXPECT_NE(a.find("t=1000000 d=126.000000\n"), std::string::npos) << a;   // commands at 0, 8 ms, ..., 1 s
  EXPECT_NE(a.find("events "), std::string::npos);
}

TEST(SimLoop, TimersFireInTimeThenCreationOrderAndTheClockFollows) {
  host::Runtime rt;
  host::SimLoop loop(rt);
  std::vector<std::string> fired;
  loop.at(300, [&](std::uint64_t t) { fired.push_back("c@" + std::to_string(t)); });
  loop.at(100, [&](std::uint64_t t) { fired.push_back("a@" + std::to_string(t) + "/" + std::to_string(loop.nowUs())); });
  loop.at(300, [&](std::uint64_t t) { fired.push_back("d@" + std::to_string(t)); });
  host::TimerId p = loop.every(150, [&](std::uint64_t t) { fired.push_back("p@" + std::to_string(t)); }, 150);
  EXPECT_TRUE(loop.step());   // a
  EXPECT_EQ(loop.nowUs(), 100u);
  loop.runUntil(299);
  EXPECT_EQ(loop.nowUs(), 299u);
  loop.cancel(p);
  loop.runUntil(1000);
  EXPECT_EQ(fired, (std::vector<std::string>{"a@100/100", "p@150", "c@300", "d@300"}));
  EXPECT_FALSE(loop.step());   // nothing left
  EXPECT_EQ(loop.nowUs(), 1000u);
}

TEST(SimLoop, ObjectsReadTheSimulatedClock) {
  test::Producer producer;
  host::Runtime rt;
  rt.add(producer);
  host::SimLoop loop(rt);
  rt.init(loop.clock());
  rt.start();
  std::uint64_t seen = 0;
  loop.at(4242, [&](std::uint64_t) { seen = producer.now(); });
  loop.runUntil(5000);
  EXPECT_EQ(seen, 4242u);
}

TEST(RealTimeLoop, DeliversPostedWorkAndTimersOnTheLoopThread) {
  test::Producer producer;
  test::Consumer consumer;
  test::Monitor monitor;
  host::Runtime rt;
  rt.add(producer);
  rt.add(consumer);
  rt.add(monitor);
  config::Errors errors;
  std::string text = test::kTestConnect;
  ASSERT_TRUE(rt.wireText(text.data(), text.size(), "CONNECT.CFG", {}, &errors));
  host::RealTimeLoop loop(rt);
  rt.init(loop.clock());
  rt.start();
  std::atomic<int> ticks{0};
  std::thread::id loop_thread;
  loop.every(2000, [&](std::uint64_t) {
    loop_thread = std::this_thread::get_id();
    ++ticks;
  });
  loop.start();
  // Messages injected from this thread (as a TCP console would), one at a
  // time: each waits for the previous one to have been sent.
  auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  std::atomic<int> sent{0};
  for (std::uint32_t i = 1; i <= 3; ++i) {
    loop.post([&producer, &sent, i] {
      producer.sendCmd(i);
      ++sent;
    });
    while (sent < static_cast<int>(i) && std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  std::atomic<bool> done{false};
  loop.post([&] { done = true; });
  while ((!done || ticks < 3) && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  loop.requestStop();
  loop.join();
  rt.stop();
  EXPECT_TRUE(done);
  EXPECT_GE(ticks.load(), 3);
  EXPECT_NE(loop_thread, std::this_thread::get_id());
  EXPECT_EQ(consumer.cmds, (std::vector<std::uint32_t>{1, 2, 3}));
  EXPECT_EQ(monitor.seen.size(), 3u);
}
