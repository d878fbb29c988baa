// The console over real TCP on loopback: several clients at once, clients
// that vanish mid-line, too many clients, and the real telnet client driven
// by expect.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstring>
#include <functional>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "firmware/console/ConsoleObject.h"
#include "hal/host/tcp_console.h"

namespace hakobu {
namespace {

struct Capture : hal::Transport {
  std::mutex m;
  std::vector<msg::PilotRequest> got;
  bool publish(hal::Port&, const void* d, std::size_t n) override {
    if (n != sizeof(msg::PilotRequest)) return false;
    msg::PilotRequest r;
    std::memcpy(&r, d, sizeof r);
    std::lock_guard<std::mutex> lock(m);
    got.push_back(r);
    return true;
  }
  void assertReady(hal::Port&) override {}
  std::vector<msg::PilotRequest> requests() {
    std::lock_guard<std::mutex> lock(m);
    return got;
  }
};

// The console object behind a TcpConsole, polled on its own thread (the
// console itself is only ever touched from that thread).
class Server {
 public:
  explicit Server(const char* token = nullptr) : tcp_(object_.sessions()) {
    static_cast<hal::SubjectBase&>(*object_.findPort("Request", hal::Port::Kind::kSubject)).bind(&capture_);
    if (token) object_.console().setToken(token);
    std::string err;
    ok_ = tcp_.listen("127.0.0.1:0", &err);
    EXPECT_TRUE(ok_) << err;
    thread_ = std::thread([this] {
      while (!stop_) {
        tcp_.poll(5);
        open_sessions_ = object_.console().openSessions();
        connections_ = tcp_.connections();
      }
    });
  }
  ~Server() {
    stop_ = true;
    thread_.join();
  }
  std::uint16_t port() const { return tcp_.port(); }
  std::vector<msg::PilotRequest> requests() { return capture_.requests(); }
  std::size_t openSessions() const { return open_sessions_; }
  std::size_t connections() const { return connections_; }

 private:
  console::ConsoleObject object_;
  Capture capture_;
  host::TcpConsole tcp_;
  bool ok_ = false;
  std::atomic<bool> stop_{false};
  std::atomic<std::size_t> open_sessions_{0}, connections_{0};
  std::thread thread_;
};

class Client {
 public:
  explicit Client(std::uint16_t port) {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(port);
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    connected_ = ::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
  }
  ~Client() { close(); }
  bool connected() const { return connected_; }
  void close() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }
  void reset() {
    linger l{1, 0};
    ::setsockopt(fd_, SOL_SOCKET, SO_LINGER, &l, sizeof l);
    close();
  }
  void send(const std::string& s) { ASSERT_EQ(::send(fd_, s.data(), s.size(), MSG_NOSIGNAL), static_cast<ssize_t>(s.size())); }
  // One line without its CR LF; "<eof>" when the server closed, "<timeout>".
  std::string line(int timeout_ms = 3000) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
    for (;;) {
      const std::size_t nl = buf_.find("\r\n");
      if (nl != std::string::npos) {
        std::string l = buf_.substr(0, nl);
        buf_.erase(0, nl + 2);
        return l;
      }
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now()).count();
      if (left <= 0) return "<timeout>";
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, static_cast<int>(left)) <= 0) continue;
      char b[512];
      const ssize_t n = ::recv(fd_, b, sizeof b, 0);
      if (n <= 0) return "<eof>";
      buf_.append(b, static_cast<std::size_t>(n));
    }
  }
  // Sends a command and returns its reply up to the final ok/error line.
  std::vector<std::string> command(const std::string& c) {
    send(c + "\r\n");
    std::vector<std::string> out;
    for (;;) {
      out.push_back(line());
      const std::string& l = out.back();
      if (l == "ok" || l.rfind("ok:", 0) == 0 || l.rfind("error: ", 0) == 0 || l[0] == '<') return out;
    }
  }

 private:
  int fd_ = -1;
  bool connected_ = false;
  std::string buf_;
};

bool eventually(const std::function<bool()>& f) {
  for (int i = 0; i < 300; ++i) {
    if (f()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

TEST(ConsoleEndpoint, ParsesHostPortAndRefusesNonsense) {
  std::uint32_t h = 0;
  std::uint16_t p = 0;
  std::string err;
  EXPECT_TRUE(host::parseConsoleEndpoint("127.0.0.1:10001", &h, &p, &err));
  EXPECT_EQ(h, 0x7f000001u);
  EXPECT_EQ(p, 10001);
  EXPECT_TRUE(host::parseConsoleEndpoint("10002", &h, &p, &err));
  EXPECT_EQ(h, 0x7f000001u);   // loopback by default
  EXPECT_EQ(p, 10002);
  EXPECT_TRUE(host::parseConsoleEndpoint("0.0.0.0:7", &h, &p, &err));
  EXPECT_EQ(h, 0u);
  for (const char* bad : {"localhost:1", "1.2.3:4", "127.0.0.1:", "127.0.0.1:70000", "x", ":-1"}) {
    EXPECT_FALSE(host::parseConsoleEndpoint(bad, &h, &p, &err)) << bad;
    EXPECT_NE(err.find(bad), std::string::npos) << err;
  }
}

TEST(ConsoleTcp, GreetsAnswersAndSendsRequests) {
  Server server;
  Client c(server.port());
  ASSERT_TRUE(c.connected());
  EXPECT_EQ(c.line().rfind("hakobu console", 0), 0u);
  EXPECT_EQ(c.command("help").back(), "ok");
  const auto bad = c.command("fly away");
  ASSERT_EQ(bad.size(), 1u);
  EXPECT_EQ(bad[0], "error: unknown command 'fly'; 'help' lists commands");
  EXPECT_EQ(c.command("push 90 200").back(), "ok: request 1 push 90.0 deg 200 mm");
  const auto r = server.requests();
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].kind, msg::PilotRequest::kPushTarget);
  EXPECT_EQ(c.command("quit").back(), "ok: bye");
  EXPECT_EQ(c.line(), "<eof>");
}

TEST(ConsoleTcp, ConcurrentClientsEachGetTheirOwnRepliesAndUniqueIds) {
  Server server;
  constexpr int kClients = static_cast<int>(console::kMaxSessions);
  constexpr int kEach = 25;
  std::vector<std::thread> threads;
  std::atomic<int> good{0};
  for (int t = 0; t < kClients; ++t) {
    threads.emplace_back([&, t] {
      Client c(server.port());
      if (!c.connected() || c.line().rfind("hakobu console", 0) != 0) return;
      for (int i = 0; i < kEach; ++i) {
        if (c.command("get max_walk").size() != 2) return;
        if (c.command("stop").back().rfind("ok: request ", 0) != 0) return;
        // Send a command split over several TCP segments.
        c.send("ge");
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
        c.send("t subtend_angle\r");
        c.send("\n");
        const auto l = c.command("");   // empty line: no reply; reads the get's
        if (l.empty() || l.back() != "ok") return;
      }
      ++good;
    });
  }
  for (auto& t : threads) t.join();
  EXPECT_EQ(good.load(), kClients);
  const auto r = server.requests();
  ASSERT_EQ(r.size(), static_cast<std::size_t>(kClients * kEach));
  std::set<std::uint32_t> ids;
  for (const auto& q : r) ids.insert(q.request_id);
  EXPECT_EQ(ids.size(), r.size());
  EXPECT_TRUE(eventually([&] { return server.openSessions() == 0; }));
}

TEST(ConsoleTcp, AClientThatVanishesMidLineHarmsNothing) {
  Server server;
  {
    Client gone(server.port());
    ASSERT_TRUE(gone.connected());
    gone.line();
    gone.send("push 90 2");   // no line end: must never run
    ASSERT_TRUE(eventually([&] { return server.openSessions() == 1; }));
  }
  ASSERT_TRUE(eventually([&] { return server.openSessions() == 0; }));
  Client c(server.port());
  c.line();
  // Were the half line kept, "00" would complete "push 90 2" into a push.
  EXPECT_EQ(c.command("00").back(), "error: unknown command '00'; 'help' lists commands");
  EXPECT_EQ(c.command("stop").back(), "ok: request 1 stop");
  EXPECT_EQ(server.requests().size(), 1u);
  EXPECT_EQ(server.requests()[0].kind, msg::PilotRequest::kStop);
}

TEST(ConsoleTcp, AClientResetWhileRepliesAreQueuedHarmsNothing) {
  Server server;
  {
    Client rude(server.port());
    rude.line();
    for (int i = 0; i < 50; ++i) rude.send("help\r\n");   // lots of output, never read
    rude.reset();   // RST instead of FIN, with replies still queued
  }
  Client c(server.port());
  EXPECT_EQ(c.line().rfind("hakobu console", 0), 0u);
  EXPECT_EQ(c.command("stop").back(), "ok: request 1 stop");
}

TEST(ConsoleTcp, ClientsBeyondTheSessionsAreToldAndClosed) {
  Server server;
  std::vector<std::unique_ptr<Client>> held;
  for (std::size_t i = 0; i < console::kMaxSessions; ++i) {
    held.push_back(std::make_unique<Client>(server.port()));
    EXPECT_EQ(held.back()->line().rfind("hakobu console", 0), 0u);
  }
  Client extra(server.port());
  EXPECT_EQ(extra.line(), "error: console busy: every session is in use; try later");
  EXPECT_EQ(extra.line(), "<eof>");
  // The counts are published after each poll: see all sessions taken
  // before waiting for one to be given back.
  ASSERT_TRUE(eventually([&] { return server.openSessions() == console::kMaxSessions; }));
  held[0]->close();
  ASSERT_TRUE(eventually([&] { return server.openSessions() == console::kMaxSessions - 1; }));
  Client next(server.port());
  const std::string greeting = next.line();
  EXPECT_EQ(greeting.rfind("hakobu console", 0), 0u) << greeting;
}

TEST(ConsoleTcp, OverlongLineOverTcpIsRefused) {
  Server server;
  Client c(server.port());
  c.line();
  const auto l = c.command("stop" + std::string(300, ' ') + "x");
  ASSERT_EQ(l.size(), 1u);
  EXPECT_EQ(l[0], "error: line longer than 256 bytes refused; nothing done");
  EXPECT_TRUE(server.requests().empty());
}

TEST(ConsoleTcp, TokenGuardsMovingCommandsPerConnection) {
  Server server("opensesame");
  Client c(server.port());
  EXPECT_NE(c.line().find("auth TOKEN"), std::string::npos);
  EXPECT_EQ(c.command("goto 0 -400").back(), "error: goto moves the robot: 'auth TOKEN' first");
  EXPECT_EQ(c.command("auth opensesame").back(), "ok: authorised");
  EXPECT_EQ(c.command("goto 0 -400").back().rfind("ok: request 1 goto", 0), 0u);
  Client d(server.port());
  d.line();
  EXPECT_EQ(d.command("look").back(), "error: look moves the robot: 'auth TOKEN' first");
  EXPECT_EQ(server.requests().size(), 1u);
}

// The real telnet client (Debian's `telnet`), scripted by `expect`: option
// negotiation, CR NUL / CR LF line ends and a bad command on the way.
TEST(ConsoleTelnet, RealTelnetClientThroughExpect) {
  if (std::string(HAKOBU_EXPECT).find("NOTFOUND") != std::string::npos ||
      std::string(HAKOBU_TELNET).find("NOTFOUND") != std::string::npos)
    GTEST_SKIP() << "expect or telnet not installed (tools/deps.sh installs them)";
  Server server("tok3n");
  const std::string cmd = std::string(HAKOBU_EXPECT) + " -f " + HAKOBU_CONSOLE_EXPECT_SCRIPT + " " +
                          HAKOBU_TELNET + " " + std::to_string(server.port()) + " > " +
                          ::testing::TempDir() + "/telnet_session.log 2>&1";
  const int rc = std::system(cmd.c_str());
  EXPECT_EQ(rc, 0) << "see " << ::testing::TempDir() << "/telnet_session.log";
  const auto r = server.requests();
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0].kind, msg::PilotRequest::kStop);
  EXPECT_EQ(r[1].kind, msg::PilotRequest::kPushTarget);
  EXPECT_FLOAT_EQ(r[1].push_distance_mm, 250.0f);
}

}  // namespace
}  // namespace hakobu
