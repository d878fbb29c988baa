// The OPEN-R object runtime on the host: hakobu's objects run here in tests,
// the simulator and replay exactly as on the robot, wired by the same
// CONNECT.CFG.
//
//   host::Runtime rt;
//   rt.add(vision, "VISION"); rt.add(cognition, "COGNIT"); rt.add(locomotion, "LOCOMO");
//   rt.add(robot_comm);                      // system object: not in OBJECT.CFG
//   config::Errors errors;
//   if (!rt.wireFile("MS/OPEN-R/MW/CONF/CONNECT.CFG", {}, &errors)) ... // FILE:LINE: why
//   (config::loadObjectCfg + rt.checkObjectCfg check OBJECT.CFG the same way)
//   host::SimLoop loop(rt);          // or host::RealTimeLoop
//   rt.init(loop.clock()); rt.start();
//   loop.runUntil(10'000'000);
//   rt.stop(); rt.destroy();
//
// Messages: a subject's send() copies the message into the bounded queue of
// every connected observer (storage preallocated when wired) and returns
// false if any observer refused it.  A full queue follows the observer's
// Overflow policy: kNewestWins drops the oldest queued message (counted as
// dropped), kReject refuses the new one (counted as rejected; the sender
// sees false).  Messages are delivered one at a time by a loop (SimLoop,
// RealTimeLoop) in the global order they were sent, never inside send().
//
// Threads: a Runtime is used from one thread only (the loop's).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "hal/config/connect_cfg.h"
#include "hal/config/errors.h"
#include "hal/config/object_cfg.h"
#include "hal/host/queue.h"
#include "hal/object.h"

namespace hakobu::host {

struct ConnectionCounters {
  std::uint32_t sent;       // messages the subject sent on this connection
  std::uint32_t queued;     // of those, taken into the observer's queue
  std::uint32_t dropped;    // queued, then discarded for a newer one (kNewestWins)
  std::uint32_t rejected;   // refused because the queue was full (kReject)
};

struct ConnectionInfo {
  hal::SubjectBase* subject;
  hal::ObserverBase* observer;
  std::uint32_t line;   // CONNECT.CFG line, 0 when connected in code
  ConnectionCounters counters;
};

struct WireOptions {
  // Lines naming an object that is not in this runtime are skipped (and
  // listed in WireResult::skipped) instead of refused: tests run a subset.
  bool skip_absent_objects = false;
};

struct WireResult {
  std::size_t connected = 0;
  std::vector<std::string> skipped;   // "FILE:LINE: skipped: no object 'X' in this runtime"
};

class Runtime : public hal::Transport {
 public:
  enum class State { kCreated, kInitialized, kStarted, kStopped, kDestroyed };

  Runtime() = default;
  ~Runtime() override;   // unbinds every port it connected
  Runtime(const Runtime&) = delete;
  Runtime& operator=(const Runtime&) = delete;

  // Registers an object (not owned) before init(); false if its name is taken.
  // `binary` is the base name of its OBJECT.CFG entry ("VISION" for
  // /MS/OPEN-R/MW/OBJS/VISION.BIN); nullptr for system objects such as
  // OVirtualRobotComm, which OBJECT.CFG does not list.
  bool add(hal::Object& object, const char* binary = nullptr);
  hal::Object* find(const char* name) const;
  std::size_t numObjects() const { return objects_.size(); }

  // Wires every line of cfg, or nothing: each line naming an unknown object
  // or port, or a port whose data name or size differs from the code's, is
  // reported as FILE:LINE: message and the whole file is refused.  Allowed
  // before start().
  bool wire(const config::ConnectCfg& cfg, const WireOptions& options, config::Errors* errors,
            WireResult* result = nullptr);
  // Parses then wires a CONNECT.CFG file (parse errors refuse it too).
  bool wireFile(const char* path, const WireOptions& options, config::Errors* errors,
                WireResult* result = nullptr);
  bool wireText(const char* text, std::size_t size, const char* file_name, const WireOptions& options,
                config::Errors* errors, WireResult* result = nullptr);
  // Checks OBJECT.CFG against the objects added with a binary name: each
  // entry must name one of them (unless options.skip_absent_objects), and
  // each of them must be listed.  Errors are FILE:LINE: message.
  bool checkObjectCfg(const config::ObjectCfg& cfg, const WireOptions& options, config::Errors* errors,
                      WireResult* result = nullptr) const;
  // Connects two ports in code; false (reason in *error) on a type mismatch,
  // a duplicate, or after start().
  bool connect(hal::SubjectBase& subject, hal::ObserverBase& observer, std::string* error,
               std::uint32_t line = 0);

  // OPEN-R life cycle, each on every object in the order they were added:
  // init (DoInit, with the clock) -> start (DoStart) -> stop (DoStop) ->
  // destroy (DoDestroy).  False when called out of order.
  bool init(const hal::Clock& clock);
  bool start();
  bool stop();
  bool destroy();   // also unbinds every port, so objects may die before the runtime
  State state() const { return state_; }

  // Lets go of every port this runtime bound (idempotent).  Call it before
  // destroying objects that outlive neither a destroy() nor the runtime.
  void unbindAll();

  // The loops' interface: deliver the oldest queued message (in send order
  // across all queues); false when none is queued or the runtime is not started.
  bool deliverOne();
  std::size_t queuedMessages() const;
  std::uint64_t deliveredMessages() const { return delivered_; }

  // Counters.
  std::size_t numConnections() const { return connections_.size(); }
  const ConnectionInfo& connection(std::size_t i) const { return connections_[i]; }
  // The connection between "Object.Port" subject and observer, or nullptr.
  const ConnectionInfo* findConnection(const char* subject_object, const char* subject_port,
                                       const char* observer_object, const char* observer_port) const;
  // A port's counters (hal::PortCounters), or nullptr if no such port.
  const hal::PortCounters* portCounters(const char* object, const char* port, hal::Port::Kind kind) const;
  // Every port and connection with its counters, one per line.
  void printCounters(std::FILE* out) const;

  // hal::Transport
  bool publish(hal::Port& from, const void* data, std::size_t size) override;
  void assertReady(hal::Port& observer) override;

 private:
  bool unbound_ = false;
  struct Route {
    std::size_t connection;
    std::size_t queue;
  };
  bool checkLine(const config::Connection& c, const char* file, config::Errors* errors,
                 hal::SubjectBase** subject, hal::ObserverBase** observer) const;
  std::size_t queueFor(hal::ObserverBase& observer);

  State state_ = State::kCreated;
  std::vector<hal::Object*> objects_;
  std::vector<std::string> binaries_;   // per object, "" when none
  std::vector<ConnectionInfo> connections_;
  std::vector<std::unique_ptr<ObserverQueue>> queues_;
  std::unordered_map<const hal::Port*, std::vector<Route>> routes_;          // by subject
  std::unordered_map<const hal::Port*, std::vector<std::size_t>> feeders_;   // observer -> connections
  std::unordered_map<const hal::Port*, std::size_t> queue_of_;               // observer -> queue
  std::uint64_t next_sequence_ = 0;
  std::uint64_t delivered_ = 0;
};

}  // namespace hakobu::host
