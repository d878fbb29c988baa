#include "hal/object.h"

namespace hakobu::hal {

Port::Port(Object* owner, const char* name, const char* type, std::uint32_t size, Kind kind)
    : owner_(owner), name_(name), type_(type), size_(size), kind_(kind) {
  owner->addPort(this);
}

bool SubjectBase::sendBytes(const void* data, std::size_t size) {
  if (!transport_) return false;
  ++counters().sent;
  return transport_->publish(*this, data, size);
}

void Object::addPort(Port* p) {
  // A 17th port is a programming error caught by the tests of each object.
  if (num_ports_ < kMaxPorts) ports_[num_ports_++] = p;
}

static bool sameName(const char* a, const char* b) {
  while (*a && *a == *b) { ++a; ++b; }
  return *a == *b;
}

Port* Object::findPort(const char* name, Port::Kind kind) const {
  for (std::size_t i = 0; i < num_ports_; ++i)
    if (ports_[i]->kind() == kind && sameName(ports_[i]->name(), name)) return ports_[i];
  return nullptr;
}

}  // namespace hakobu::hal
