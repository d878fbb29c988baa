#pragma once
#include <OPENR/OObject.h>
#include <OPENR/RCRegion.h>
class ONotifyEvent {
 public:
  int ObsIndex() const;
  int NumOfData() const;
  const void* Data(int i) const;
  RCRegion* RCData(int i) const;
};
class OObserver {
 public:
  OStatus AssertReady();
  OStatus DeassertReady();
};
