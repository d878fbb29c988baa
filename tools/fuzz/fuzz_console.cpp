// Fuzzes the console: any bytes from any number of clients, opening and
// closing sessions, and any message contents from the observers.  Checks:
// no out-of-bounds access (ASan), every reply is one bounded CR LF line of
// printable text, sessions stay bounded, every request the console sends
// is within the limits the language promises.
// fuzz-deps: hakobu_console
// fuzz-seeds: tools/fuzz/seeds/console
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>

// The console library is robot-side code built without RTTI, so UBSan's
// vptr check (which needs its type_info) is off for its inline functions
// and for the calls into it; every other check stays on.
#pragma clang attribute push(__attribute__((no_sanitize("vptr"))), apply_to = function)
#include "firmware/console/console.h"
#pragma clang attribute pop

namespace {

using namespace hakobu;

struct CheckingOutput : console::Output {
  bool write(int s, const char* t, std::size_t n) override {
    if (s < 0 || s >= static_cast<int>(console::kMaxSessions)) __builtin_trap();
    if (n < 2 || n > console::kReplyBytes || t[n - 2] != '\r' || t[n - 1] != '\n') __builtin_trap();
    for (std::size_t i = 0; i + 2 < n; ++i) {
      const unsigned char c = static_cast<unsigned char>(t[i]);
      if (c < 0x20 || c >= 0x7f) __builtin_trap();
    }
    return true;
  }
  void hangUp(int s) override {
    if (s < 0 || s >= static_cast<int>(console::kMaxSessions)) __builtin_trap();
  }
};

struct CheckingSink : console::RequestSink {
  bool refuse = false;
  bool send(const msg::PilotRequest& r) override {
    if (r.kind > msg::PilotRequest::kLook) __builtin_trap();
    const float xs[] = {r.goal_x_mm, r.goal_y_mm, r.world_x_mm, r.world_y_mm};
    for (float x : xs)
      if (!std::isfinite(x) || std::fabs(x) > 10000.0f) __builtin_trap();
    if (r.kind == msg::PilotRequest::kPushTarget && !(r.push_distance_mm > 0.0f && r.push_distance_mm <= 5000.0f))
      __builtin_trap();
    if (!std::isfinite(r.safe_distance_mm) || r.safe_distance_mm < 50.0f || r.safe_distance_mm > 1000.0f)
      __builtin_trap();
    return !refuse;
  }
};

}  // namespace

extern "C" __attribute__((no_sanitize("vptr"))) int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  CheckingOutput out;
  CheckingSink sink;
  console::Console c;
  c.setOutput(&out);
  c.setRequestSink(&sink);
  std::size_t i = 0;
  if (size > 0 && (data[0] & 1)) c.setToken("tok");
  int sessions[console::kMaxSessions + 1];
  std::size_t n = 0;
  sessions[n++] = c.open();
  while (i < size) {
    const std::uint8_t op = data[i++];
    const int s = sessions[(op >> 3) % n];
    switch (op & 7) {
      case 0:
        if (n <= console::kMaxSessions) {
          sessions[n] = c.open();
          if (sessions[n] >= 0) ++n;
        }
        break;
      case 1:
        c.close(s);
        break;
      case 2: {   // a message from an observer, from the next bytes
        msg::TargetModel t{};
        const std::size_t k = size - i < sizeof t ? size - i : sizeof t;
        std::memcpy(&t, data + i, k);
        i += k;
        c.onTarget(t);
        break;
      }
      case 3: {
        msg::PilotEvent e{};
        const std::size_t k = size - i < sizeof e ? size - i : sizeof e;
        std::memcpy(&e, data + i, k);
        i += k;
        c.onEvent(e);
        break;
      }
      case 4: {
        msg::LineSet l{};
        const std::size_t k = size - i < 64 ? size - i : 64;
        std::memcpy(&l, data + i, k);
        i += k;
        c.onLines(l);
        break;
      }
      case 5:
        sink.refuse = !sink.refuse;
        break;
      default: {   // bytes from the client
        const std::size_t k = i < size ? data[i++] : 0;
        const std::size_t take = size - i < k ? size - i : k;
        c.receive(s, data + i, take);
        i += take;
        break;
      }
    }
    if (c.openSessions() > console::kMaxSessions) __builtin_trap();
  }
  return 0;
}
