#include "hal/host/tcp_console.h"

#include <arpa/inet.h>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

namespace hakobu::host {

bool parseConsoleEndpoint(const std::string& spec, std::uint32_t* host, std::uint16_t* port,
                          std::string* error) {
  std::string h = "127.0.0.1", p = spec;
  const std::size_t colon = spec.rfind(':');
  if (colon != std::string::npos) {
    h = colon ? spec.substr(0, colon) : h;
    p = spec.substr(colon + 1);
  }
  in_addr a{};
  if (inet_pton(AF_INET, h.c_str(), &a) != 1) {
    if (error) *error = "console endpoint '" + spec + "': '" + h + "' is not an IPv4 address";
    return false;
  }
  char* end = nullptr;
  errno = 0;
  const long v = p.empty() ? -1 : std::strtol(p.c_str(), &end, 10);
  if (p.empty() || *end != '\0' || errno != 0 || v < 0 || v > 65535) {
    if (error) *error = "console endpoint '" + spec + "': port '" + p + "' is not 0..65535";
    return false;
  }
  *host = ntohl(a.s_addr);
  *port = static_cast<std::uint16_t>(v);
  return true;
}

TcpConsole::TcpConsole(console::Sessions& sessions) : sessions_(sessions) {
  sessions_.setOutput(this);
}

TcpConsole::~TcpConsole() {
  shutdown();
  sessions_.setOutput(nullptr);
}

bool TcpConsole::listen(const std::string& spec, std::string* error) {
  std::uint32_t host = 0;
  std::uint16_t port = 0;
  if (!parseConsoleEndpoint(spec, &host, &port, error)) return false;
  if (listen_fd_ >= 0) {
    if (error) *error = "console: already listening on port " + std::to_string(port_);
    return false;
  }
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) {
    if (error) *error = std::string("console: socket: ") + std::strerror(errno);
    return false;
  }
  const int one = 1;
  ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(port);
  addr.sin_addr.s_addr = htonl(host);
  if (::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0 || ::listen(fd, 8) != 0) {
    if (error) *error = "console: cannot listen on " + spec + ": " + std::strerror(errno);
    ::close(fd);
    return false;
  }
  socklen_t len = sizeof addr;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len);
  listen_fd_ = fd;
  port_ = ntohs(addr.sin_port);
  return true;
}

std::size_t TcpConsole::connections() const {
  std::size_t n = 0;
  for (const Client& c : clients_) n += c.fd >= 0 ? 1 : 0;
  return n;
}

TcpConsole::Client* TcpConsole::bySession(int session) {
  for (Client& c : clients_)
    if (c.fd >= 0 && c.session == session) return &c;
  return nullptr;
}

bool TcpConsole::write(int session, const char* text, std::size_t size) {
  Client* c = bySession(session);
  if (!c && accepting_ != nullptr) c = accepting_;   // the greeting, before open() returned
  if (!c) return false;
  if (c->pending.size() + size > kMaxPendingBytes) {
    bytes_dropped_ += size;   // a client that never reads loses replies, nobody else does
    return false;
  }
  c->pending.append(text, size);
  return true;
}

void TcpConsole::hangUp(int session) {
  if (Client* c = bySession(session)) {
    c->closing = true;
    c->session = -1;   // the console closes the session itself
    flush(*c);
  }
}

void TcpConsole::drop(Client& c) {
  if (c.fd < 0) return;
  if (c.session >= 0) sessions_.close(c.session);
  ::close(c.fd);
  c = Client{};
}

void TcpConsole::accept() {
  for (;;) {
    const int fd = ::accept4(listen_fd_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (fd < 0) return;
    const int one = 1;
    ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    if (connections() >= kMaxConnections) {
      static const char kFull[] = "error: console: too many connections\r\n";
      (void)!::send(fd, kFull, sizeof kFull - 1, MSG_NOSIGNAL);
      ::close(fd);
      continue;
    }
    Client* slot = nullptr;
    for (Client& c : clients_)
      if (c.fd < 0) { slot = &c; break; }
    if (!slot) {
      clients_.emplace_back();
      slot = &clients_.back();
    }
    slot->fd = fd;
    slot->session = -1;
    slot->closing = false;
    slot->pending.clear();
    accepting_ = slot;
    const int session = sessions_.open();   // writes its greeting through write()
    accepting_ = nullptr;
    if (session < 0) {
      slot->pending = "error: console busy: every session is in use; try later\r\n";
      slot->closing = true;
    } else {
      slot->session = session;
    }
    flush(*slot);
  }
}

void TcpConsole::readFrom(Client& c) {
  std::uint8_t buf[512];
  for (;;) {
    const ssize_t n = ::recv(c.fd, buf, sizeof buf, 0);
    if (n > 0) {
      if (c.session >= 0 && !c.closing) sessions_.receive(c.session, buf, static_cast<std::size_t>(n));
      if (c.fd < 0) return;
      continue;
    }
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) return;
    if (n < 0 && errno == EINTR) continue;
    drop(c);   // end of stream or an error: the peer is gone
    return;
  }
}

void TcpConsole::flush(Client& c) {
  while (c.fd >= 0 && !c.pending.empty()) {
    const ssize_t n = ::send(c.fd, c.pending.data(), c.pending.size(), MSG_NOSIGNAL);
    if (n > 0) {
      c.pending.erase(0, static_cast<std::size_t>(n));
    } else if (n < 0 && errno == EINTR) {
      continue;
    } else if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
      return;
    } else {
      drop(c);
      return;
    }
  }
  if (c.fd >= 0 && c.closing && c.pending.empty()) drop(c);
}

void TcpConsole::poll(int timeout_ms) {
  if (listen_fd_ < 0) return;
  std::vector<pollfd> fds;
  fds.push_back(pollfd{listen_fd_, POLLIN, 0});
  for (const Client& c : clients_)
    if (c.fd >= 0)
      fds.push_back(pollfd{c.fd, static_cast<short>(POLLIN | (c.pending.empty() ? 0 : POLLOUT)), 0});
  if (::poll(fds.data(), fds.size(), timeout_ms) <= 0) return;
  if (fds[0].revents & POLLIN) accept();
  for (std::size_t i = 1; i < fds.size(); ++i) {
    if (!fds[i].revents) continue;
    for (Client& c : clients_) {
      if (c.fd != fds[i].fd) continue;
      if (fds[i].revents & (POLLIN | POLLHUP | POLLERR)) readFrom(c);
      break;
    }
  }
  for (Client& c : clients_) flush(c);
}

void TcpConsole::shutdown() {
  for (Client& c : clients_) drop(c);
  clients_.clear();
  if (listen_fd_ >= 0) ::close(listen_fd_);
  listen_fd_ = -1;
}

}  // namespace hakobu::host
