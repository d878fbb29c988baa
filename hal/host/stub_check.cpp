#include "hal/host/stub_check.h"

#include <cstring>

namespace hakobu::host {

namespace {

hal::Port::Kind kindOf(config::PortRef::Direction d) {
  return d == config::PortRef::kSubject ? hal::Port::Kind::kSubject : hal::Port::Kind::kObserver;
}

const char* word(hal::Port::Kind k) { return k == hal::Port::Kind::kSubject ? "subject" : "observer"; }

// Index of port p among the object's ports of its kind.
std::size_t rankOf(const hal::Object& o, const hal::Port* p) {
  std::size_t r = 0;
  for (std::size_t i = 0; i < o.numPorts(); ++i) {
    if (&o.port(i) == p) return r;
    if (o.port(i).kind() == p->kind()) ++r;
  }
  return r;
}

}  // namespace

bool checkStub(const hal::Object& object, const config::StubCfg& stub, config::Errors* errors) {
  const std::size_t before = errors->total();
  if (std::strcmp(stub.object_name, object.name()) != 0)
    errors->add(stub.file, 0, "ObjectName is '%s' but the object is called '%s'", stub.object_name, object.name());
  std::size_t rank[2] = {0, 0};   // services seen so far per kind
  for (std::size_t i = 0; i < stub.count; ++i) {
    const config::Service& s = stub.services[i];
    const hal::Port::Kind kind = kindOf(s.port.direction);
    const std::size_t expected_rank = rank[kind == hal::Port::Kind::kSubject ? 0 : 1]++;
    const hal::Port* p = object.findPort(s.port.port, kind);
    if (!p) {
      errors->add(stub.file, s.line, "%s has no %s port '%s'", object.name(), word(kind), s.port.port);
      continue;
    }
    if (std::strcmp(p->type(), s.port.data) != 0) {
      errors->add(stub.file, s.line, "%s.%s carries %s in the code, not %s", object.name(), s.port.port, p->type(),
                  s.port.data);
      continue;
    }
    if (rankOf(object, p) != expected_rank)
      errors->add(stub.file, s.line, "%s %s.%s is %s number %u in the code but %u here", word(kind), object.name(),
                  s.port.port, word(kind), static_cast<unsigned>(rankOf(object, p) + 1),
                  static_cast<unsigned>(expected_rank + 1));
  }
  for (std::size_t i = 0; i < object.numPorts(); ++i) {
    const hal::Port& p = object.port(i);
    const config::PortRef::Direction d =
        p.kind() == hal::Port::Kind::kSubject ? config::PortRef::kSubject : config::PortRef::kObserver;
    if (!stub.find(p.name(), d))
      errors->add(stub.file, 0, "%s port %s.%s.%s is not in the stub", word(p.kind()), object.name(), p.name(),
                  p.type());
  }
  return errors->total() == before;
}

}  // namespace hakobu::host
