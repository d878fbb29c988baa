#include "hal/openr/ant_console.h"

#include <OPENR/OSyslog.h>

#include <cstring>

namespace hakobu::openr {

namespace {
int indexOf(void* continuation) { return static_cast<int>(reinterpret_cast<long>(continuation)); }
void* continuationOf(int index) { return reinterpret_cast<void*>(static_cast<long>(index)); }
}  // namespace

bool AntConsole::start(const OID& self, const Entries& entries) {
  self_ = self;
  entries_ = entries;
  ipstack_ = antStackRef("IPStack");
  sessions_.setOutput(this);
  for (int i = 0; i < static_cast<int>(console::kMaxSessions); ++i) {
    Connection& c = connections_[i];
    antEnvCreateSharedBufferMsg send_msg(kBufferBytes);
    send_msg.Call(ipstack_, sizeof(send_msg));
    antEnvCreateSharedBufferMsg recv_msg(kBufferBytes);
    recv_msg.Call(ipstack_, sizeof(recv_msg));
    if (send_msg.error != ANT_SUCCESS || recv_msg.error != ANT_SUCCESS) {
      OSYSLOG1((osyslogERROR, "Console: cannot allocate TCP buffers for connection %d", i));
      return false;
    }
    c.send_buffer = send_msg.buffer;
    c.send_buffer.Map();
    c.send_data = static_cast<byte*>(c.send_buffer.GetAddress());
    c.recv_buffer = recv_msg.buffer;
    c.recv_buffer.Map();
    c.recv_data = static_cast<byte*>(c.recv_buffer.GetAddress());
    if (!listen(i)) return false;
  }
  OSYSPRINT(("Console: telnet to port %d\n", static_cast<int>(kPort)));
  return true;
}

void AntConsole::stop() {
  for (int i = 0; i < static_cast<int>(console::kMaxSessions); ++i) close(i);
  sessions_.setOutput(nullptr);
}

bool AntConsole::listen(int i) {
  Connection& c = connections_[i];
  antEnvCreateEndpointMsg create(EndpointType_TCP, kBufferBytes * 2);
  create.Call(ipstack_, sizeof(create));
  if (create.error != ANT_SUCCESS) {
    OSYSLOG1((osyslogERROR, "Console: cannot create TCP endpoint %d (antError %d)", i, create.error));
    return false;
  }
  c.endpoint = create.moduleRef;
  TCPEndpointListenMsg listen_msg(c.endpoint, IP_ADDR_ANY, kPort);
  listen_msg.continuation = continuationOf(i);
  listen_msg.Send(ipstack_, self_, entries_.listen, sizeof(listen_msg));
  c.state = kListening;
  c.session = -1;
  c.pending_size = 0;
  c.sending = false;
  c.hang_up = false;
  return true;
}

void AntConsole::listenCont(ANTENVMSG msg) {
  TCPEndpointListenMsg* m = static_cast<TCPEndpointListenMsg*>(antEnvMsg::Receive(msg));
  const int i = indexOf(m->continuation);
  if (i < 0 || i >= static_cast<int>(console::kMaxSessions)) return;
  Connection& c = connections_[i];
  if (m->error != TCP_SUCCESS) {
    close(i);
    return;
  }
  c.state = kConnected;
  c.session = sessions_.open();   // the greeting comes back through write()
  if (c.session < 0) {
    static const char kBusy[] = "error: console busy: every session is in use; try later\r\n";
    std::memcpy(c.pending, kBusy, sizeof kBusy - 1);
    c.pending_size = sizeof kBusy - 1;
    c.hang_up = true;
  }
  flush(i);
  receive(i);
}

void AntConsole::receive(int i) {
  Connection& c = connections_[i];
  if (c.state != kConnected) return;
  TCPEndpointReceiveMsg m(c.endpoint, c.recv_data, 1, kBufferBytes);
  m.continuation = continuationOf(i);
  m.Send(ipstack_, self_, entries_.receive, sizeof(m));
}

void AntConsole::receiveCont(ANTENVMSG msg) {
  TCPEndpointReceiveMsg* m = static_cast<TCPEndpointReceiveMsg*>(antEnvMsg::Receive(msg));
  const int i = indexOf(m->continuation);
  if (i < 0 || i >= static_cast<int>(console::kMaxSessions)) return;
  Connection& c = connections_[i];
  if (m->error != TCP_SUCCESS) {   // the peer went away, possibly mid-line
    close(i);
    return;
  }
  if (c.session >= 0 && !c.hang_up) sessions_.receive(c.session, c.recv_data, static_cast<std::size_t>(m->sizeMin));
  receive(i);
}

AntConsole::Connection* AntConsole::bySession(int session) {
  for (Connection& c : connections_)
    if (c.state == kConnected && c.session == session) return &c;
  // The greeting is written while open() runs, before the session is known.
  for (Connection& c : connections_)
    if (c.state == kConnected && c.session < 0 && !c.hang_up) return &c;
  return nullptr;
}

bool AntConsole::write(int session, const char* text, std::size_t size) {
  Connection* c = bySession(session);
  if (!c || c->pending_size + static_cast<int>(size) > kBufferBytes) return false;   // a slow reader loses replies
  std::memcpy(c->pending + c->pending_size, text, size);
  c->pending_size += static_cast<int>(size);
  flush(static_cast<int>(c - connections_));
  return true;
}

void AntConsole::hangUp(int session) {
  if (Connection* c = bySession(session)) {
    c->hang_up = true;
    c->session = -1;   // the console closes the session itself
    flush(static_cast<int>(c - connections_));
  }
}

void AntConsole::flush(int i) {
  Connection& c = connections_[i];
  if (c.state != kConnected || c.sending) return;
  if (c.pending_size == 0) {
    if (c.hang_up) close(i);
    return;
  }
  std::memcpy(c.send_data, c.pending, static_cast<std::size_t>(c.pending_size));
  TCPEndpointSendMsg m(c.endpoint, c.send_data, c.pending_size);
  m.continuation = continuationOf(i);
  m.Send(ipstack_, self_, entries_.send, sizeof(m));
  c.pending_size = 0;
  c.sending = true;
}

void AntConsole::sendCont(ANTENVMSG msg) {
  TCPEndpointSendMsg* m = static_cast<TCPEndpointSendMsg*>(antEnvMsg::Receive(msg));
  const int i = indexOf(m->continuation);
  if (i < 0 || i >= static_cast<int>(console::kMaxSessions)) return;
  connections_[i].sending = false;
  if (m->error != TCP_SUCCESS) {
    close(i);
    return;
  }
  flush(i);
}

void AntConsole::close(int i) {
  Connection& c = connections_[i];
  if (c.session >= 0) sessions_.close(c.session);
  c.session = -1;
  if (c.state == kClosed || c.state == kClosing) return;
  TCPEndpointCloseMsg m(c.endpoint);
  m.continuation = continuationOf(i);
  m.Send(ipstack_, self_, entries_.close, sizeof(m));
  c.state = kClosing;
}

void AntConsole::closeCont(ANTENVMSG msg) {
  TCPEndpointCloseMsg* m = static_cast<TCPEndpointCloseMsg*>(antEnvMsg::Receive(msg));
  const int i = indexOf(m->continuation);
  if (i < 0 || i >= static_cast<int>(console::kMaxSessions)) return;
  connections_[i].state = kClosed;
  listen(i);   // wait for the next client on this slot
}

}  // namespace hakobu::openr
