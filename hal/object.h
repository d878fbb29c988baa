// The OPEN-R object model, as hakobu's objects see it on every backend.
//
// An object derives from hal::Object and declares its ports as members, in
// the order its stub.cfg lists them.  Subjects send; observers receive into a
// bounded queue with an explicit overflow policy and call a member function
// per message.  The runtime (hal/host, or hal/openr on the robot) connects
// the ports as CONNECT.CFG says and calls the life-cycle functions.
//
//   class VisionObject : public hal::Object {
//     hal::Observer<msg::CameraFrame> image_{this, "Image", &VisionObject::onImage,
//                                            hal::Overflow::kNewestWins, 2};
//     hal::Subject<msg::LineSet> lines_{this, "Lines"};
//     ...
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>

#include "firmware/msg/message.h"

namespace hakobu::hal {

class Object;

// A member-function pointer of any object class, stored as bytes so ports
// need no virtual dispatch, heap or RTTI to call back into their owner.
struct MemberFn {
  alignas(void*) unsigned char bytes[2 * sizeof(void*)] = {};
  template <class F>
  static MemberFn of(F f) {
    static_assert(sizeof(F) <= sizeof(bytes), "member pointer too large");
    MemberFn m;
    std::memcpy(m.bytes, &f, sizeof f);
    return m;
  }
  template <class F>
  F as() const {
    F f;
    std::memcpy(&f, bytes, sizeof f);
    return f;
  }
};

// What an observer's queue does when a message arrives and it is full.
enum class Overflow : std::uint8_t {
  kNewestWins,  // drop the oldest queued message, count the drop (camera frames)
  kReject,      // refuse the new one: the sender's send() returns false, counted
};

struct PortCounters {
  std::uint32_t sent;       // subject: messages sent; observer: messages queued
  std::uint32_t delivered;  // observer: messages handed to the object
  std::uint32_t dropped;    // observer, kNewestWins: oldest messages discarded
  std::uint32_t rejected;   // observer, kReject: messages refused (sender told)
  std::uint32_t max_depth;  // observer: deepest the queue has been
};

class Port {
 public:
  enum class Kind : std::uint8_t { kSubject, kObserver };
  Port(const Port&) = delete;
  Port& operator=(const Port&) = delete;

  const char* name() const { return name_; }          // port name in stub.cfg
  const char* type() const { return type_; }          // data name, e.g. "LineSet"
  std::uint32_t size() const { return size_; }        // bytes per message
  Kind kind() const { return kind_; }
  Object& owner() const { return *owner_; }
  PortCounters& counters() { return counters_; }
  const PortCounters& counters() const { return counters_; }

 protected:
  Port(Object* owner, const char* name, const char* type, std::uint32_t size, Kind kind);

 private:
  Object* owner_;
  const char* name_;
  const char* type_;
  std::uint32_t size_;
  Kind kind_;
  PortCounters counters_{};
};

// The runtime's half of a subject: where sent messages go.
class Transport {
 public:
  virtual ~Transport() = default;
  // Copies the message to every connected observer; false if any refused it.
  virtual bool publish(Port& from, const void* data, std::size_t size) = 0;
  // The observer side has processed its data and can take more.
  virtual void assertReady(Port& observer) = 0;
};

class SubjectBase : public Port {
 public:
  void bind(Transport* t) { transport_ = t; }
  bool connected() const { return transport_ != nullptr; }
  // Called by the runtime when a connected observer asserts it is ready.
  void ready() {
    if (ready_thunk_) ready_thunk_(owner(), ready_fn_);
  }

 protected:
  using AnyFn = MemberFn;
  SubjectBase(Object* owner, const char* name, const char* type, std::uint32_t size)
      : Port(owner, name, type, size, Kind::kSubject) {}
  bool sendBytes(const void* data, std::size_t size);
  Transport* transport_ = nullptr;
  AnyFn ready_fn_;
  void (*ready_thunk_)(Object&, AnyFn) = nullptr;
};

template <class T>
class Subject : public SubjectBase {
 public:
  Subject(Object* owner, const char* name)
      : SubjectBase(owner, name, msg::MessageTraits<T>::kName, sizeof(T)) {}
  // With a function the runtime calls when an observer is ready for more.
  template <class O>
  Subject(O* owner, const char* name, void (O::*on_ready)())
      : Subject(owner, name) {
    ready_fn_ = MemberFn::of(on_ready);
    ready_thunk_ = [](Object& o, AnyFn f) { (static_cast<O&>(o).*f.as<void (O::*)()>())(); };
  }
  // False when not connected or an observer refused it (Overflow::kReject).
  bool send(const T& m) { return sendBytes(&m, sizeof(T)); }
};

class ObserverBase : public Port {
 public:
  Overflow overflow() const { return overflow_; }
  std::size_t depth() const { return depth_; }        // queue capacity (messages)
  void bind(Transport* t) { transport_ = t; }
  // Runtime: hand one message to the object.
  void deliver(const void* data) {
    ++counters().delivered;
    thunk_(owner(), fn_, data);
  }
  // Object: tell the connected subjects more data can come (OPEN-R AssertReady).
  void assertReady() {
    if (transport_) transport_->assertReady(*this);
  }

 protected:
  using AnyFn = MemberFn;
  ObserverBase(Object* owner, const char* name, const char* type, std::uint32_t size,
               Overflow overflow, std::size_t depth)
      : Port(owner, name, type, size, Kind::kObserver), overflow_(overflow), depth_(depth) {}
  AnyFn fn_;
  void (*thunk_)(Object&, AnyFn, const void*) = nullptr;

 private:
  Overflow overflow_;
  std::size_t depth_;
  Transport* transport_ = nullptr;
};

template <class T>
class Observer : public ObserverBase {
 public:
  template <class O>
  Observer(O* owner, const char* name, void (O::*on_message)(const T&),
           Overflow overflow = Overflow::kReject, std::size_t depth = 4)
      : ObserverBase(owner, name, msg::MessageTraits<T>::kName, sizeof(T), overflow, depth) {
    fn_ = MemberFn::of(on_message);
    thunk_ = [](Object& o, AnyFn f, const void* d) {
      (static_cast<O&>(o).*f.as<void (O::*)(const T&)>())(*static_cast<const T*>(d));
    };
  }
};

// Time as the runtime gives it: simulated in tests and replay, real otherwise.
class Clock {
 public:
  virtual ~Clock() = default;
  virtual std::uint64_t nowUs() const = 0;   // (us) since the runtime started
};

// What the runtime offers an object besides its ports.
struct Context {
  const Clock* clock = nullptr;
};

class Object {
 public:
  static constexpr std::size_t kMaxPorts = 16;
  explicit Object(const char* name) : name_(name) {}
  virtual ~Object() = default;
  Object(const Object&) = delete;
  Object& operator=(const Object&) = delete;

  const char* name() const { return name_; }   // object name in OBJECT.CFG/CONNECT.CFG

  // OPEN-R life cycle: DoInit, DoStart, DoStop, DoDestroy.
  virtual void doInit(const Context& ctx) { ctx_ = ctx; }
  virtual void doStart() {}
  virtual void doStop() {}
  virtual void doDestroy() {}

  std::size_t numPorts() const { return num_ports_; }
  Port& port(std::size_t i) const { return *ports_[i]; }
  Port* findPort(const char* name, Port::Kind kind) const;

 protected:
  std::uint64_t nowUs() const { return ctx_.clock ? ctx_.clock->nowUs() : 0; }
  Context ctx_;

 private:
  friend class Port;
  void addPort(Port* p);
  const char* name_;
  Port* ports_[kMaxPorts] = {};
  std::size_t num_ports_ = 0;
};

}  // namespace hakobu::hal
