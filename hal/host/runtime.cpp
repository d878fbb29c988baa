#include "hal/host/runtime.h"

#include <cstring>

namespace hakobu::host {

namespace {
bool same(const char* a, const char* b) { return std::strcmp(a, b) == 0; }
}  // namespace

Runtime::~Runtime() { unbindAll(); }

void Runtime::unbindAll() {
  if (unbound_) return;
  unbound_ = true;
  for (ConnectionInfo& c : connections_) {
    c.subject->bind(nullptr);
    c.observer->bind(nullptr);
  }
}

bool Runtime::add(hal::Object& object, const char* binary) {
  if (state_ != State::kCreated || find(object.name())) return false;
  objects_.push_back(&object);
  binaries_.push_back(binary ? binary : "");
  return true;
}

bool Runtime::checkObjectCfg(const config::ObjectCfg& cfg, const WireOptions& options, config::Errors* errors,
                             WireResult* result) const {
  const std::size_t before = errors->total();
  std::vector<bool> listed(objects_.size(), false);
  for (std::size_t i = 0; i < cfg.count; ++i) {
    const config::ObjectEntry& e = cfg.objects[i];
    bool found = false;
    for (std::size_t k = 0; k < objects_.size(); ++k)
      if (binaries_[k] == e.base) {
        listed[k] = true;
        found = true;
      }
    if (found) continue;
    if (options.skip_absent_objects) {
      if (result)
        result->skipped.push_back(std::string(cfg.file) + ":" + std::to_string(e.line) + ": skipped: no object from " +
                                  e.base + ".BIN in this runtime");
    } else {
      errors->add(cfg.file, e.line, "no object in this runtime comes from %s", e.path);
    }
  }
  for (std::size_t k = 0; k < objects_.size(); ++k)
    if (!binaries_[k].empty() && !listed[k])
      errors->add(cfg.file, 0, "%s (%s.BIN) is not listed", objects_[k]->name(), binaries_[k].c_str());
  return errors->total() == before;
}

hal::Object* Runtime::find(const char* name) const {
  for (hal::Object* o : objects_)
    if (same(o->name(), name)) return o;
  return nullptr;
}

// ---- Wiring -------------------------------------------------------------------

std::size_t Runtime::queueFor(hal::ObserverBase& observer) {
  auto it = queue_of_.find(&observer);
  if (it != queue_of_.end()) return it->second;
  queues_.push_back(std::make_unique<ObserverQueue>(observer));
  queue_of_[&observer] = queues_.size() - 1;
  observer.bind(this);
  return queues_.size() - 1;
}

bool Runtime::connect(hal::SubjectBase& subject, hal::ObserverBase& observer, std::string* error,
                      std::uint32_t line) {
  auto fail = [&](const std::string& why) {
    if (error) *error = why;
    return false;
  };
  if (state_ != State::kCreated && state_ != State::kInitialized)
    return fail("connections are made before start()");
  const std::string s = std::string(subject.owner().name()) + "." + subject.name();
  const std::string o = std::string(observer.owner().name()) + "." + observer.name();
  if (!same(subject.type(), observer.type()))
    return fail("type mismatch: subject " + s + " sends " + subject.type() + ", observer " + o +
                " expects " + observer.type());
  if (subject.size() != observer.size())
    return fail("size mismatch: " + s + " sends " + std::to_string(subject.size()) + " bytes, " + o +
                " expects " + std::to_string(observer.size()));
  for (const ConnectionInfo& c : connections_)
    if (c.subject == &subject && c.observer == &observer) return fail(s + " is already connected to " + o);
  std::size_t q = queueFor(observer);
  connections_.push_back(ConnectionInfo{&subject, &observer, line, {}});
  routes_[&subject].push_back(Route{connections_.size() - 1, q});
  feeders_[&observer].push_back(connections_.size() - 1);
  subject.bind(this);
  return true;
}

bool Runtime::checkLine(const config::Connection& c, const char* file, config::Errors* errors,
                        hal::SubjectBase** subject, hal::ObserverBase** observer) const {
  const config::PortRef* refs[2] = {&c.subject, &c.observer};
  hal::Port* ports[2] = {nullptr, nullptr};
  for (int i = 0; i < 2; ++i) {
    const config::PortRef& r = *refs[i];
    const char* kind = i == 0 ? "subject" : "observer";
    hal::Object* o = find(r.object);
    if (!o) {
      std::string names;
      for (hal::Object* each : objects_) names += std::string(names.empty() ? "" : ", ") + each->name();
      errors->add(file, c.line, "no object '%s' in this runtime (objects: %s)", r.object, names.c_str());
      return false;
    }
    hal::Port* p = o->findPort(r.port, i == 0 ? hal::Port::Kind::kSubject : hal::Port::Kind::kObserver);
    if (!p) {
      errors->add(file, c.line, "object %s has no %s port '%s'", r.object, kind, r.port);
      return false;
    }
    if (!same(p->type(), r.data)) {
      errors->add(file, c.line, "%s %s.%s carries %s in the code, not %s", kind, r.object, r.port, p->type(),
                  r.data);
      return false;
    }
    ports[i] = p;
  }
  *subject = static_cast<hal::SubjectBase*>(ports[0]);
  *observer = static_cast<hal::ObserverBase*>(ports[1]);
  if ((*subject)->size() != (*observer)->size()) {
    errors->add(file, c.line, "size mismatch: %s.%s sends %u bytes, %s.%s expects %u", c.subject.object,
                c.subject.port, static_cast<unsigned>((*subject)->size()), c.observer.object, c.observer.port,
                static_cast<unsigned>((*observer)->size()));
    return false;
  }
  return true;
}

bool Runtime::wire(const config::ConnectCfg& cfg, const WireOptions& options, config::Errors* errors,
                   WireResult* result) {
  const std::size_t errors_before = errors->total();
  if (state_ != State::kCreated && state_ != State::kInitialized) {
    errors->add(cfg.file, 0, "connections are made before start()");
    return false;
  }
  struct Pending {
    hal::SubjectBase* subject;
    hal::ObserverBase* observer;
    std::uint32_t line;
  };
  std::vector<Pending> pending;
  std::vector<std::string> skipped;
  for (std::size_t i = 0; i < cfg.count; ++i) {
    const config::Connection& c = cfg.connections[i];
    if (options.skip_absent_objects) {
      const char* absent = !find(c.subject.object) ? c.subject.object
                           : !find(c.observer.object) ? c.observer.object : nullptr;
      if (absent) {
        skipped.push_back(std::string(cfg.file) + ":" + std::to_string(c.line) + ": skipped: no object '" +
                          absent + "' in this runtime");
        continue;
      }
    }
    Pending p{nullptr, nullptr, c.line};
    if (checkLine(c, cfg.file, errors, &p.subject, &p.observer)) pending.push_back(p);
  }
  if (errors->total() != errors_before) return false;
  std::size_t connected = 0;
  for (const Pending& p : pending) {
    std::string why;
    if (connect(*p.subject, *p.observer, &why, p.line))
      ++connected;
    else
      errors->add(cfg.file, p.line, "%s", why.c_str());   // only a duplicate of a code connection
  }
  if (result) {
    result->connected = connected;
    result->skipped = skipped;
  }
  return errors->total() == errors_before;
}

bool Runtime::wireText(const char* text, std::size_t size, const char* file_name, const WireOptions& options,
                       config::Errors* errors, WireResult* result) {
  auto cfg = std::make_unique<config::ConnectCfg>();
  if (!config::parseConnectCfg(text, size, file_name, cfg.get(), errors)) return false;
  return wire(*cfg, options, errors, result);
}

bool Runtime::wireFile(const char* path, const WireOptions& options, config::Errors* errors,
                       WireResult* result) {
  auto cfg = std::make_unique<config::ConnectCfg>();
  if (!config::loadConnectCfg(path, cfg.get(), errors)) return false;
  return wire(*cfg, options, errors, result);
}

// ---- Life cycle -----------------------------------------------------------------

bool Runtime::init(const hal::Clock& clock) {
  if (state_ != State::kCreated) return false;
  hal::Context ctx;
  ctx.clock = &clock;
  for (hal::Object* o : objects_) o->doInit(ctx);
  state_ = State::kInitialized;
  return true;
}

bool Runtime::start() {
  if (state_ != State::kInitialized) return false;
  for (hal::Object* o : objects_) o->doStart();
  state_ = State::kStarted;
  return true;
}

bool Runtime::stop() {
  if (state_ != State::kStarted) return false;
  for (hal::Object* o : objects_) o->doStop();
  state_ = State::kStopped;
  return true;
}

bool Runtime::destroy() {
  if (state_ != State::kStopped && state_ != State::kInitialized) return false;
  for (hal::Object* o : objects_) o->doDestroy();
  state_ = State::kDestroyed;
  // Destroyed objects may go away before the runtime does: let go of their ports now.
  unbindAll();
  return true;
}

// ---- Messages --------------------------------------------------------------------

bool Runtime::publish(hal::Port& from, const void* data, std::size_t size) {
  auto it = routes_.find(&from);
  if (it == routes_.end() || size != from.size()) return false;
  bool all_taken = true;
  const std::uint64_t sequence = next_sequence_++;
  for (const Route& r : it->second) {
    ConnectionCounters& c = connections_[r.connection].counters;
    ++c.sent;
    std::size_t dropped = 0;
    switch (queues_[r.queue]->push(data, sequence, r.connection, &dropped)) {
      case ObserverQueue::Push::kQueued:
        ++c.queued;
        break;
      case ObserverQueue::Push::kQueuedDroppedOldest:
        ++c.queued;
        ++connections_[dropped].counters.dropped;
        break;
      case ObserverQueue::Push::kRejected:
        ++c.rejected;
        all_taken = false;
        break;
    }
  }
  return all_taken;
}

void Runtime::assertReady(hal::Port& observer) {
  auto it = feeders_.find(&observer);
  if (it == feeders_.end()) return;
  for (std::size_t c : it->second) connections_[c].subject->ready();
}

bool Runtime::deliverOne() {
  if (state_ != State::kStarted) return false;
  ObserverQueue* oldest = nullptr;
  for (const auto& q : queues_)
    if (!q->empty() && (!oldest || q->headSequence() < oldest->headSequence())) oldest = q.get();
  if (!oldest) return false;
  ++delivered_;
  oldest->deliverOne();
  return true;
}

std::size_t Runtime::queuedMessages() const {
  std::size_t n = 0;
  for (const auto& q : queues_) n += q->size();
  return n;
}

// ---- Counters --------------------------------------------------------------------

const ConnectionInfo* Runtime::findConnection(const char* subject_object, const char* subject_port,
                                              const char* observer_object, const char* observer_port) const {
  for (const ConnectionInfo& c : connections_)
    if (same(c.subject->owner().name(), subject_object) && same(c.subject->name(), subject_port) &&
        same(c.observer->owner().name(), observer_object) && same(c.observer->name(), observer_port))
      return &c;
  return nullptr;
}

const hal::PortCounters* Runtime::portCounters(const char* object, const char* port, hal::Port::Kind kind) const {
  hal::Object* o = find(object);
  hal::Port* p = o ? o->findPort(port, kind) : nullptr;
  return p ? &p->counters() : nullptr;
}

void Runtime::printCounters(std::FILE* out) const {
  for (const hal::Object* o : objects_) {
    for (std::size_t i = 0; i < o->numPorts(); ++i) {
      const hal::Port& p = o->port(i);
      const hal::PortCounters& c = p.counters();
      if (p.kind() == hal::Port::Kind::kSubject) {
        std::fprintf(out, "%s.%s.%s.S sent %u\n", o->name(), p.name(), p.type(), c.sent);
      } else {
        std::fprintf(out, "%s.%s.%s.O queued %u delivered %u dropped %u rejected %u max_depth %u\n", o->name(),
                     p.name(), p.type(), c.sent, c.delivered, c.dropped, c.rejected, c.max_depth);
      }
    }
  }
  for (const ConnectionInfo& c : connections_)
    std::fprintf(out, "%s.%s -> %s.%s sent %u queued %u dropped %u rejected %u\n", c.subject->owner().name(),
                 c.subject->name(), c.observer->owner().name(), c.observer->name(), c.counters.sent,
                 c.counters.queued, c.counters.dropped, c.counters.rejected);
}

}  // namespace hakobu::host
