#pragma once
#include <OPENR/OObject.h>
#define ANTENVMSG void*
typedef int antError;
enum { ANT_SUCCESS = 0 };
class antModuleRef {};
class antStackRef : public antModuleRef {
 public:
  antStackRef() {}
  explicit antStackRef(const char* name);
};
struct antEnvMsg {
  void* continuation;
  antEnvMsg() : continuation(0) {}
  antEnvMsg(antModuleRef& module, int operation);
  antError Call(antModuleRef& to, size_t size);
  antError Send(antModuleRef& to, const OID& reply_to, Selector reply_selector, size_t size);
  antError Reply();
  static void* Receive(ANTENVMSG msg);
};
