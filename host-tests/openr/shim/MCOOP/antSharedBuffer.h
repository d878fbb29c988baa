#pragma once
#include <OPENR/OObject.h>
class antSharedBuffer {
 public:
  void Map();
  void UnMap();
  void* GetAddress() const;
};
