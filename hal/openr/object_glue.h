// What each OPEN-R object class (Vision.cc, Cognition.cc, Locomotion.cc,
// Console.cc) wraps: the hakobu object, its port bridge and a clock.  The
// OPEN-R class keeps only what stubgen2 requires (its name = ObjectName,
// subject[]/observer[] arrays, the entry functions named in stub.cfg).
#pragma once

#include <OPENR/OPENRAPI.h>
#include <OPENR/OObject.h>
#include <OPENR/OSyslog.h>

#include "hal/object.h"
#include "hal/openr/port_bridge.h"
#include "firmware/setup/stick_setup.h"

namespace hakobu::openr {

// Aperios' clock, in microseconds since boot.
class OpenrClock : public hal::Clock {
 public:
  std::uint64_t nowUs() const override {
    SystemTime t;
    OPENR::GetTime(&t);
    return static_cast<std::uint64_t>(t.seconds) * 1000000u + static_cast<std::uint64_t>(t.useconds);
  }
};

// What an object read from the stick at start-up, on the robot's console
// (the wireless console of the WCONSOLE system image, or the serial one).
inline void printSetupLog(const setup::SetupLog& log) {
  for (std::size_t i = 0; i < log.size(); ++i) OSYSPRINT(("%s\n", log.line(i)));
  if (log.errors() > 0)
    OSYSLOG1((osyslogERROR, "hakobu: %u configuration file(s) failed (above); fix them on the stick (make ms)",
              static_cast<unsigned>(log.errors())));
}

template <class HakobuObject>
class ObjectGlue {
 public:
  HakobuObject object;
  PortBridge bridge{object};

  OStatus init(OSubject** subjects, int num_subjects, OObserver** observers, int num_observers) {
    if (!bridge.bind(subjects, num_subjects, observers, num_observers)) return oFAIL;
    hal::Context ctx;
    ctx.clock = &clock_;
    object.doInit(ctx);
    return oSUCCESS;
  }
  void start() { object.doStart(); }
  void stop() { object.doStop(); }
  void destroy() { object.doDestroy(); }

 private:
  OpenrClock clock_;
};

}  // namespace hakobu::openr
