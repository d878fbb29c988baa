// Small objects for the runtime tests: a Producer feeding a Consumer that
// answers each command with an Odometry to a Monitor.
//
//   Producer.Cmd.HeadCommand.S   -> Consumer.Cmd.HeadCommand.O   (kReject, depth 2)
//   Producer.Lines.LineSet.S     -> Consumer.Lines.LineSet.O     (kNewestWins, depth 2)
//   Consumer.Odometry.Odometry.S -> Monitor.Odometry.Odometry.O  (kReject, depth 4)
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "firmware/log/writer.h"
#include "firmware/msg/all.h"
#include "hal/object.h"

namespace hakobu::test {

class Producer : public hal::Object {
 public:
  Producer() : hal::Object("Producer") {}
  hal::Subject<msg::HeadCommand> cmd{this, "Cmd", &Producer::onCmdReady};
  hal::Subject<msg::LineSet> lines{this, "Lines"};
  std::vector<std::string>* trace = nullptr;
  int ready = 0;
  void onCmdReady() { ++ready; }
  void doInit(const hal::Context& ctx) override { hal::Object::doInit(ctx); log("Producer.init"); }
  void doStart() override { log("Producer.start"); }
  void doStop() override { log("Producer.stop"); }
  void doDestroy() override { log("Producer.destroy"); }
  bool sendCmd(std::uint32_t seq) {
    msg::HeadCommand c{};
    c.sequence = seq;
    return cmd.send(c);
  }
  bool sendLines(std::uint32_t frame) {
    msg::LineSet l{};
    l.frame_number = frame;
    return lines.send(l);
  }
  std::uint64_t now() const { return nowUs(); }

 private:
  void log(const char* s) { if (trace) trace->push_back(s); }
};

class Consumer : public hal::Object {
 public:
  Consumer() : hal::Object("Consumer") {}
  hal::Observer<msg::HeadCommand> cmd{this, "Cmd", &Consumer::onCmd, hal::Overflow::kReject, 2};
  hal::Observer<msg::LineSet> lines{this, "Lines", &Consumer::onLines, hal::Overflow::kNewestWins, 2};
  hal::Subject<msg::Odometry> odometry{this, "Odometry"};
  std::vector<std::uint32_t> cmds, frames;
  std::vector<std::string>* trace = nullptr;
  bool answer = true;
  void doInit(const hal::Context& ctx) override { hal::Object::doInit(ctx); if (trace) trace->push_back("Consumer.init"); }
  void doStart() override { if (trace) trace->push_back("Consumer.start"); }
  void doStop() override { if (trace) trace->push_back("Consumer.stop"); }
  void doDestroy() override { if (trace) trace->push_back("Consumer.destroy"); }
  void onCmd(const msg::HeadCommand& c) {
    cmds.push_back(c.sequence);
    if (answer) {
      msg::Odometry o{};
      o.timestamp_us = nowUs();
      o.distance_mm = static_cast<float>(c.sequence);
      odometry.send(o);
    }
    cmd.assertReady();
  }
  void onLines(const msg::LineSet& l) { frames.push_back(l.frame_number); }
};

class Monitor : public hal::Object {
 public:
  Monitor() : hal::Object("Monitor") {}
  hal::Observer<msg::Odometry> odometry{this, "Odometry", &Monitor::onOdometry, hal::Overflow::kReject, 4};
  std::vector<std::string> seen;   // "t=..us d=.."
  log::LogWriter* recorder = nullptr;   // when set, every message is logged too
  void onOdometry(const msg::Odometry& o) {
    if (recorder) recorder->write(nowUs(), o);
    seen.push_back("t=" + std::to_string(o.timestamp_us) + " d=" + std::to_string(o.distance_mm));
  }
};

constexpr const char* kTestConnect =
    "# the test objects\n"
    "Producer.Cmd.HeadCommand.S   Consumer.Cmd.HeadCommand.O\n"
    "Producer.Lines.LineSet.S     Consumer.Lines.LineSet.O\n"
    "Consumer.Odometry.Odometry.S Monitor.Odometry.Odometry.O\n";

}  // namespace hakobu::test
