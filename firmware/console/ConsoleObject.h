// The Console object: the telnet debug console as an OPEN-R object.
//
//   observes  Lines   LineSet      (Vision)     newest wins, depth 1
//   observes  Target  TargetModel  (Cognition)  newest wins, depth 1
//   observes  Event   PilotEvent   (Cognition)  reject, depth 8
//   subject   Request PilotRequest (Cognition)  refused requests are reported
//
// The transport (hal/host/tcp_console on the host, hal/openr's ANT server on
// the robot) talks to sessions(); commands become PilotRequests on Request,
// and status/model/seg read what the observers last received.  `log
// start` records what the observers get and the requests sent (Recorder).
#pragma once

#include "firmware/console/console.h"
#include "firmware/console/recorder.h"
#include "hal/object.h"

namespace hakobu::console {

class ConsoleObject : public hal::Object, private RequestSink {
 public:
  static constexpr const char* kName = "Console";
  ConsoleObject();

  Sessions& sessions() { return console_; }
  Console& console() { return console_; }
  Recorder& recorder() { return recorder_; }   // `log start|stop`

 private:
  // Inline on purpose: no key function, so RTTI-enabled code (tests under
  // UBSan) gets this robot-side class's type_info where it uses it.
  bool send(const msg::PilotRequest& r) override {
    const bool ok = request_.send(r);
    if (ok) recorder_.record(nowUs(), r);
    return ok;
  }
  void onLines(const msg::LineSet& m);
  void onTarget(const msg::TargetModel& m);
  void onEvent(const msg::PilotEvent& m);

  // Ports, in stub.cfg order.
  hal::Subject<msg::PilotRequest> request_{this, "Request"};
  hal::Observer<msg::LineSet> lines_{this, "Lines", &ConsoleObject::onLines,
                                     hal::Overflow::kNewestWins, 1};
  hal::Observer<msg::TargetModel> target_{this, "Target", &ConsoleObject::onTarget,
                                          hal::Overflow::kNewestWins, 1};
  hal::Observer<msg::PilotEvent> event_{this, "Event", &ConsoleObject::onEvent,
                                        hal::Overflow::kReject, 8};

  Console console_;
  Recorder recorder_;
};

}  // namespace hakobu::console
