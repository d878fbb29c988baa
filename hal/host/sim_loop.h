// The deterministic scheduler: one thread, a simulated clock that only moves
// when the loop moves it.  Same objects, same input, same output, bit for bit
// (tests, replay, the batch simulator).
//
// Order of events: every queued message is delivered (oldest first) before
// the clock moves; then the earliest timer fires, the clock jumping to its
// due time; timers due at the same time fire in creation order.
#pragma once

#include <cstddef>
#include <cstdint>
#include <utility>

#include "hal/host/runtime.h"
#include "hal/host/timers.h"
#include "hal/object.h"

namespace hakobu::host {

class SimClock : public hal::Clock {
 public:
  std::uint64_t nowUs() const override { return now_us_; }
  void set(std::uint64_t t_us) { now_us_ = t_us; }

 private:
  std::uint64_t now_us_ = 0;
};

class SimLoop {
 public:
  explicit SimLoop(Runtime& runtime) : runtime_(runtime) {}

  const hal::Clock& clock() const { return clock_; }
  std::uint64_t nowUs() const { return clock_.nowUs(); }

  // Timers (callbacks get their due time; the clock reads the same).
  TimerId at(std::uint64_t t_us, TimerFn fn) { return timers_.at(t_us, std::move(fn)); }
  TimerId every(std::uint64_t period_us, TimerFn fn, std::uint64_t first_us = 0) {
    return timers_.every(period_us, std::move(fn), first_us);
  }
  void cancel(TimerId id) { timers_.cancel(id); }

  // One event: a queued message, else the next timer. False when neither is left.
  bool step();
  // Every event due at or before t_us, then sets the clock to t_us (never
  // backwards). Returns the number of events.
  std::size_t runUntil(std::uint64_t t_us);
  // Delivers every queued message without moving the clock.
  std::size_t drain();
  std::uint64_t events() const { return events_; }

 private:
  Runtime& runtime_;
  SimClock clock_;
  Timers timers_;
  std::uint64_t events_ = 0;
};

}  // namespace hakobu::host
