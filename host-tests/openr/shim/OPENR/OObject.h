#pragma once
#include <stddef.h>
typedef unsigned char byte;
typedef unsigned short word;
typedef unsigned long longword;
typedef long slongword;
enum OStatus { oSUCCESS = 0, oFAIL = 1 };
struct OID { longword address; longword index; };
typedef longword Selector;
class OSystemEvent {};
class OObject {
 public:
  OObject() {}
  virtual ~OObject() {}
  virtual OStatus DoInit(const OSystemEvent& event) = 0;
  virtual OStatus DoStart(const OSystemEvent& event) = 0;
  virtual OStatus DoStop(const OSystemEvent& event) = 0;
  virtual OStatus DoDestroy(const OSystemEvent& event) = 0;
 protected:
  OID myOID_;
};
