#pragma once
#include <OPENR/OObject.h>
#include <OPENR/RCRegion.h>
class OReadyEvent {
 public:
  int SbjIndex() const;
  bool IsAssert() const;
};
class OSubject {
 public:
  OStatus SetData(const void* buf, size_t size);
  OStatus SetData(RCRegion* region);
  OStatus NotifyObservers();
};
