// The real-time scheduler: wall-clock time, for the interactive simulator
// with a console.  The loop thread owns the Runtime: it delivers queued
// messages, fires timers when the wall clock reaches them and runs work
// posted from other threads (a TCP console, a UI) through a mutex-protected
// inbox, so objects never run concurrently.
//
//   host::RealTimeLoop loop(rt);
//   rt.init(loop.clock()); rt.start();
//   loop.every(33367, [&](uint64_t t) { sim.publishFrame(t); });
//   loop.start();                                   // its own thread
//   loop.post([&] { console_request.send(req); });  // from any thread
//   ...; loop.requestStop(); loop.join(); rt.stop();
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

#include "hal/host/runtime.h"
#include "hal/host/timers.h"
#include "hal/object.h"

namespace hakobu::host {

// Microseconds since construction, from std::chrono::steady_clock.
class WallClock : public hal::Clock {
 public:
  WallClock() : start_(std::chrono::steady_clock::now()) {}
  std::uint64_t nowUs() const override;
  std::chrono::steady_clock::time_point at(std::uint64_t t_us) const {
    return start_ + std::chrono::microseconds(t_us);
  }

 private:
  std::chrono::steady_clock::time_point start_;
};

class RealTimeLoop {
 public:
  explicit RealTimeLoop(Runtime& runtime) : runtime_(runtime) {}
  ~RealTimeLoop();
  RealTimeLoop(const RealTimeLoop&) = delete;
  RealTimeLoop& operator=(const RealTimeLoop&) = delete;

  const hal::Clock& clock() const { return clock_; }

  // Timers: add them before start(), or from the loop thread (inside a
  // callback or posted work).
  TimerId at(std::uint64_t t_us, TimerFn fn) { return timers_.at(t_us, std::move(fn)); }
  TimerId every(std::uint64_t period_us, TimerFn fn, std::uint64_t first_us = 0) {
    return timers_.every(period_us, std::move(fn), first_us);
  }
  void cancel(TimerId id) { timers_.cancel(id); }

  // Any thread: runs fn on the loop thread, in posting order.
  void post(std::function<void()> fn);
  // Runs on the calling thread until requestStop().
  void run();
  // Runs on a new thread; join() waits for it.
  void start();
  void join();
  // Any thread: the loop returns after the work in hand.
  void requestStop();

 private:
  bool runPosted();

  Runtime& runtime_;
  WallClock clock_;
  Timers timers_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::vector<std::function<void()>> inbox_;   // guarded by mutex_
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace hakobu::host
