#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "hal/host/runtime.h"
#include "hal/host/sim_loop.h"
#include "host-tests/runtime/test_objects.h"

using namespace hakobu;
using test::Consumer;
using test::Monitor;
using test::Producer;

namespace {

struct Rig {
  Producer producer;
  Consumer consumer;
  Monitor monitor;
  host::Runtime rt;
  config::Errors errors;
  Rig() {
    rt.add(producer);
    rt.add(consumer);
    rt.add(monitor);
  }
  bool wire(const std::string& text, host::WireOptions options = {}, host::WireResult* result = nullptr) {
    return rt.wireText(text.data(), text.size(), "CONNECT.CFG", options, &errors, result);
  }
  std::string error(std::size_t i) const {
    char buf[512];
    return errors.format(i, buf, sizeof buf);
  }
};

}  // namespace

TEST(Wiring, ObjectsWiredFromConnectCfgExchangeMessages) {
  Rig r;
  ASSERT_TRUE(r.wire(test::kTestConnect)) << r.error(0);
  EXPECT_EQ(r.rt.numConnections(), 3u);
  host::SimLoop loop(r.rt);
  ASSERT_TRUE(r.rt.init(loop.clock()));
  ASSERT_TRUE(r.rt.start());
  loop.at(1000, [&](std::uint64_t) { r.producer.sendCmd(7); });
  loop.runUntil(2000);
  ASSERT_EQ(r.consumer.cmds.size(), 1u);
  EXPECT_EQ(r.consumer.cmds[0], 7u);
  ASSERT_EQ(r.monitor.seen.size(), 1u);
  EXPECT_EQ(r.monitor.seen[0], "t=1000 d=7.000000");
  EXPECT_EQ(r.producer.ready, 1);   // the consumer's assertReady reached the subject
  const host::ConnectionInfo* c = r.rt.findConnection("Producer", "Cmd", "Consumer", "Cmd");
  ASSERT_NE(c, nullptr);
  EXPECT_EQ(c->line, 2u);
  EXPECT_EQ(c->counters.sent, 1u);
  EXPECT_EQ(c->counters.queued, 1u);
  EXPECT_EQ(r.rt.portCounters("Consumer", "Cmd", hal::Port::Kind::kObserver)->delivered, 1u);
}

TEST(Wiring, TheStickConnectCfgWiresWhatIsPresentAndReportsTheRest) {
  // Only the objects of this test exist, so every line of the real file is
  // skipped and reported (none silently): the option tests use for subsets.
  Rig r;
  host::WireResult result;
  host::WireOptions options;
  options.skip_absent_objects = true;
  ASSERT_TRUE(r.rt.wireFile(HAKOBU_SOURCE_DIR "/MS/OPEN-R/MW/CONF/CONNECT.CFG", options, &r.errors, &result))
      << r.error(0);
  EXPECT_EQ(result.connected, 0u);
  ASSERT_EQ(result.skipped.size(), 13u);
  EXPECT_NE(result.skipped[0].find("CONNECT.CFG:3: skipped: no object 'OVirtualRobotComm'"), std::string::npos)
      << result.skipped[0];
}

TEST(Wiring, SkippingAbsentObjectsStillWiresThePresentOnes) {
  Rig r;
  host::WireResult result;
  host::WireOptions options;
  options.skip_absent_objects = true;
  ASSERT_TRUE(r.wire(std::string(test::kTestConnect) + "Ghost.Out.LineSet.S Consumer.Lines.LineSet.O\n", options,
                     &result));
  EXPECT_EQ(result.connected, 3u);
  ASSERT_EQ(result.skipped.size(), 1u);
  EXPECT_EQ(result.skipped[0], "CONNECT.CFG:5: skipped: no object 'Ghost' in this runtime");
}

struct Refusal {
  const char* bad_line;   // appended as line 5
  const char* expected;   // the one error
};
// Readable test parameters (gtest prints unknown structs as raw bytes).
static void PrintTo(const Refusal& c, std::ostream* os) { *os << "bad line " << ::testing::PrintToString(c.bad_line); }
class WiringRefusal : public ::testing::TestWithParam<Refusal> {};

TEST_P(WiringRefusal, RefusesTheWholeFileWithFileAndLine) {
  Rig r;
  EXPECT_FALSE(r.wire(std::string(test::kTestConnect) + GetParam().bad_line + "\n"));
  ASSERT_EQ(r.errors.total(), 1u);
  EXPECT_EQ(r.error(0), GetParam().expected);
  EXPECT_EQ(r.rt.numConnections(), 0u);   // nothing half-wired
  EXPECT_FALSE(r.producer.cmd.connected());
}

INSTANTIATE_TEST_SUITE_P(
    Table, WiringRefusal,
    ::testing::Values(
        Refusal{"Producer.Lines.LineSet.S Monitr.Lines.LineSet.O",
                "CONNECT.CFG:5: no object 'Monitr' in this runtime (objects: Producer, Consumer, Monitor)"},
        Refusal{"Producer.Lnes.LineSet.S Consumer.Lines.LineSet.O",
                "CONNECT.CFG:5: object Producer has no subject port 'Lnes'"},
        Refusal{"Producer.Lines.LineSet.S Consumer.Cmd.LineSet.O",
                "CONNECT.CFG:5: observer Consumer.Cmd carries HeadCommand in the code, not LineSet"},
        Refusal{"Producer.Cmd.HeadCommand.S Consumer.Lines.LineSet.O",
                "CONNECT.CFG:5: type mismatch: subject sends HeadCommand, observer expects LineSet"},
        Refusal{"Producer.Cmd.HeadCommand.O Consumer.Cmd.HeadCommand.O",
                "CONNECT.CFG:5: first entry 'Producer.Cmd.HeadCommand.O' must be a subject (.S)"},
        Refusal{"Producer.Cmd.HeadCommand.S Consumer.Cmd.HeadCommand.O",
                "CONNECT.CFG:5: duplicate of the connection on line 2"}));

TEST(Wiring, ConnectInCodeChecksTypes) {
  Rig r;
  std::string why;
  // A LineSet subject to a HeadCommand observer cannot be expressed with the
  // typed ports, but the runtime checks the names anyway.
  EXPECT_FALSE(r.rt.connect(r.producer.lines, r.consumer.cmd, &why));
  EXPECT_EQ(why, "type mismatch: subject Producer.Lines sends LineSet, observer Consumer.Cmd expects HeadCommand");
  EXPECT_TRUE(r.rt.connect(r.producer.cmd, r.consumer.cmd, &why)) << why;
  EXPECT_FALSE(r.rt.connect(r.producer.cmd, r.consumer.cmd, &why));
  EXPECT_EQ(why, "Producer.Cmd is already connected to Consumer.Cmd");
}

TEST(Wiring, DuplicateObjectNamesAreRefused) {
  Rig r;
  Producer another;
  EXPECT_FALSE(r.rt.add(another));
  EXPECT_EQ(r.rt.numObjects(), 3u);
}

TEST(LifeCycle, RunsInOpenROrderAndRefusesOutOfOrderCalls) {
  Rig r;
  std::vector<std::string> trace;
  r.producer.trace = &trace;
  r.consumer.trace = &trace;
  host::SimLoop loop(r.rt);
  EXPECT_FALSE(r.rt.start());   // not initialised
  ASSERT_TRUE(r.rt.init(loop.clock()));
  EXPECT_FALSE(r.rt.init(loop.clock()));
  ASSERT_TRUE(r.wire(test::kTestConnect)) << r.error(0);   // wiring after DoInit is allowed
  ASSERT_TRUE(r.rt.start());
  EXPECT_FALSE(r.wire(test::kTestConnect));                // not after DoStart
  EXPECT_FALSE(r.rt.destroy());                            // stop first
  ASSERT_TRUE(r.rt.stop());
  ASSERT_TRUE(r.rt.destroy());
  EXPECT_EQ(r.rt.state(), host::Runtime::State::kDestroyed);
  std::vector<std::string> expected = {"Producer.init",  "Consumer.init", "Producer.start",   "Consumer.start",
                                       "Producer.stop",  "Consumer.stop", "Producer.destroy", "Consumer.destroy"};
  EXPECT_EQ(trace, expected);
}

TEST(LifeCycle, NothingIsDeliveredBeforeStartOrAfterStop) {
  Rig r;
  ASSERT_TRUE(r.wire(test::kTestConnect));
  host::SimLoop loop(r.rt);
  r.rt.init(loop.clock());
  EXPECT_TRUE(r.producer.sendCmd(1));   // queued
  loop.runUntil(10);
  EXPECT_TRUE(r.consumer.cmds.empty());
  r.rt.start();
  loop.runUntil(20);
  EXPECT_EQ(r.consumer.cmds.size(), 1u);
  r.rt.stop();
  r.producer.sendCmd(2);
  loop.runUntil(30);
  EXPECT_EQ(r.consumer.cmds.size(), 1u);
  EXPECT_EQ(r.rt.queuedMessages(), 1u);
}

TEST(Wiring, PortsAreUnboundWhenTheRuntimeGoes) {
  test::Producer producer;
  test::Consumer consumer;
  {
    host::Runtime rt;
    rt.add(producer);
    rt.add(consumer);
    std::string why;
    ASSERT_TRUE(rt.connect(producer.cmd, consumer.cmd, &why)) << why;
    EXPECT_TRUE(producer.cmd.connected());
  }
  EXPECT_FALSE(producer.cmd.connected());
  EXPECT_FALSE(producer.sendCmd(1));
}

TEST(ObjectCfgCheck, EntriesAndObjectsMustMatch) {
  test::Producer producer;
  test::Consumer consumer;
  test::Monitor monitor;
  host::Runtime rt;
  rt.add(producer, "PRODUCER");
  rt.add(consumer, "CONSUMER");
  rt.add(monitor);   // a system object: not in OBJECT.CFG
  auto cfg = std::make_unique<config::ObjectCfg>();
  config::Errors errors;
  std::string text = "/MS/OPEN-R/MW/OBJS/PRODUCER.BIN\n/MS/OPEN-R/MW/OBJS/CONSUMER.BIN\n";
  ASSERT_TRUE(config::parseObjectCfg(text.data(), text.size(), "OBJECT.CFG", cfg.get(), &errors));
  EXPECT_TRUE(rt.checkObjectCfg(*cfg, {}, &errors));

  text = "/MS/OPEN-R/MW/OBJS/PRODUCER.BIN\n/MS/OPEN-R/MW/OBJS/OTHER.BIN\n";
  ASSERT_TRUE(config::parseObjectCfg(text.data(), text.size(), "OBJECT.CFG", cfg.get(), &errors));
  EXPECT_FALSE(rt.checkObjectCfg(*cfg, {}, &errors));
  char buf[512];
  ASSERT_EQ(errors.total(), 2u);
  EXPECT_STREQ(errors.format(0, buf, sizeof buf), "OBJECT.CFG:2: no object in this runtime comes from /MS/OPEN-R/MW/OBJS/OTHER.BIN");
  EXPECT_STREQ(errors.format(1, buf, sizeof buf), "OBJECT.CFG:0: Consumer (CONSUMER.BIN) is not listed");

  // The stick's file, for a runtime holding only Vision's stand-in: the
  // other three entries are skipped and reported.
  host::Runtime subset;
  test::Producer vision_standin;
  subset.add(vision_standin, "VISION");
  errors.clear();
  ASSERT_TRUE(config::loadObjectCfg(HAKOBU_SOURCE_DIR "/MS/OPEN-R/MW/CONF/OBJECT.CFG", cfg.get(), &errors));
  host::WireOptions skip;
  skip.skip_absent_objects = true;
  host::WireResult result;
  EXPECT_TRUE(subset.checkObjectCfg(*cfg, skip, &errors, &result));
  ASSERT_EQ(result.skipped.size(), 3u);
  EXPECT_NE(result.skipped[0].find("OBJECT.CFG:2: skipped: no object from COGNIT.BIN"), std::string::npos)
      << result.skipped[0];
}
