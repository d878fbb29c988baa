// The debug console over TCP on the robot, through the ANT library's
// IPStack: one listening endpoint per console session on port 10001.
// Each endpoint has a shared send and receive buffer; one Send and one
// Receive are in flight per connection; replies wait in a fixed buffer.
//
// The Console OPEN-R object (Console.cc) forwards its Extra entries
// (ListenCont, SendCont, ReceiveCont, CloseCont) here.
#pragma once

#include <OPENR/OObject.h>
#include <ant.h>
#include <EndpointTypes.h>
#include <TCPEndpointMsg.h>

#include "firmware/console/console.h"
#include "firmware/console/transport.h"

namespace hakobu::openr {

class AntConsole : private console::Output {
 public:
  static constexpr Port kPort = 10001;
  static constexpr int kBufferBytes = 2048;   // per connection, each way

  explicit AntConsole(console::Sessions& sessions) : sessions_(sessions) {}
  // The entry selectors stubgen2 made for the Extra lines of the Console's stub.cfg.
  struct Entries { Selector listen, send, receive, close; };
  bool start(const OID& self, const Entries& entries);   // DoStart
  void stop();                                          // DoStop

  void listenCont(ANTENVMSG msg);
  void sendCont(ANTENVMSG msg);
  void receiveCont(ANTENVMSG msg);
  void closeCont(ANTENVMSG msg);

 private:
  enum State { kClosed, kListening, kConnected, kClosing };
  struct Connection {
    antModuleRef endpoint;
    State state = kClosed;
    antSharedBuffer send_buffer, recv_buffer;
    byte* send_data = nullptr;
    byte* recv_data = nullptr;
    bool sending = false;
    bool hang_up = false;       // close once pending output is sent
    int session = -1;
    char pending[kBufferBytes];
    int pending_size = 0;
  };
  bool write(int session, const char* text, std::size_t size) override;
  void hangUp(int session) override;
  bool listen(int index);
  void receive(int index);
  void flush(int index);
  void close(int index);
  Connection* bySession(int session);

  console::Sessions& sessions_;
  antStackRef ipstack_;
  OID self_;
  Entries entries_{};
  Connection connections_[console::kMaxSessions];
};

}  // namespace hakobu::openr
