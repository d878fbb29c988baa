// The debug console over TCP on the host (the simulator's and replay's
// `--console 127.0.0.1:10001`).  One thread: the caller's loop calls poll(),
// which accepts, reads, runs commands and sends replies, so console commands
// run between object steps, never beside them.
//
//   console::ConsoleObject console;            // wired by the host runtime
//   host::TcpConsole tcp(console.sessions());
//   std::string err;
//   if (!tcp.listen("127.0.0.1:10001", &err)) { fprintf(stderr, "%s\n", err.c_str()); ... }
//   while (running) { runtime.step(); tcp.poll(0); }
//
// Listens on loopback unless the address says otherwise.  Clients beyond
// the console's sessions get one error line and are closed.  A client that
// vanishes (even mid-line) only closes its own session.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "firmware/console/transport.h"

namespace hakobu::host {

constexpr std::uint16_t kDefaultConsolePort = 10001;

// "HOST:PORT", ":PORT" or "PORT" (numeric IPv4 HOST, default 127.0.0.1;
// PORT 0 picks a free one).  False with a reason naming the spec otherwise.
bool parseConsoleEndpoint(const std::string& spec, std::uint32_t* ipv4_host_order,
                          std::uint16_t* port, std::string* error);

class TcpConsole : private console::Output {
 public:
  static constexpr std::size_t kMaxConnections = 16;        // sockets kept open
  static constexpr std::size_t kMaxPendingBytes = 1 << 16;  // unsent reply bytes per client

  explicit TcpConsole(console::Sessions& sessions);
  ~TcpConsole() override;
  TcpConsole(const TcpConsole&) = delete;
  TcpConsole& operator=(const TcpConsole&) = delete;

  bool listen(const std::string& spec, std::string* error);
  std::uint16_t port() const { return port_; }        // bound port (after listen)
  bool listening() const { return listen_fd_ >= 0; }
  // Waits up to timeout_ms (0: do not wait) for activity, then handles it.
  void poll(int timeout_ms);
  // Closes every connection (their sessions too) and the listening socket.
  void shutdown();
  std::size_t connections() const;
  std::uint64_t bytesDropped() const { return bytes_dropped_; }

 private:
  struct Client {
    int fd = -1;
    int session = -1;
    bool closing = false;      // hang up once pending is sent
    std::string pending;
  };
  bool write(int session, const char* text, std::size_t size) override;
  void hangUp(int session) override;
  Client* bySession(int session);
  void accept();
  void readFrom(Client& c);
  void flush(Client& c);
  void drop(Client& c);

  console::Sessions& sessions_;
  int listen_fd_ = -1;
  std::uint16_t port_ = 0;
  std::vector<Client> clients_;
  Client* accepting_ = nullptr;   // the connection whose session is being opened
  std::uint64_t bytes_dropped_ = 0;
};

}  // namespace hakobu::host
