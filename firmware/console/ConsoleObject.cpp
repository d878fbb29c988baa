#include "firmware/console/ConsoleObject.h"

namespace hakobu::console {

ConsoleObject::ConsoleObject() : hal::Object(kName) {
  console_.setRequestSink(this);
  console_.setLogControl(&recorder_);
  console_.watch(this);
}

void ConsoleObject::onLines(const msg::LineSet& m) {
  recorder_.record(m.timestamp_us, m);
  console_.onLines(m);
  lines_.assertReady();
}

void ConsoleObject::onTarget(const msg::TargetModel& m) {
  recorder_.record(m.timestamp_us, m);
  console_.onTarget(m);
  target_.assertReady();
}

void ConsoleObject::onEvent(const msg::PilotEvent& m) {
  recorder_.record(m.timestamp_us, m);
  console_.onEvent(m);
  event_.assertReady();
}

}  // namespace hakobu::console
