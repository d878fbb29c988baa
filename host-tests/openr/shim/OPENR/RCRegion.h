#pragma once
#include <OPENR/OObject.h>
typedef longword MemoryRegionID;
class RCRegion {
 public:
  RCRegion(MemoryRegionID id, size_t offset, void* base, size_t size);
  void* Base() const;
  int NumberOfReference() const;
  void AddReference();
  void RemoveReference();
};
