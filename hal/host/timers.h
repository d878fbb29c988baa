// Timed callbacks for the loops: one-shot and periodic, ordered by due time
// then by creation, so equal times fire in a fixed order (determinism).
// Sources such as the simulator publish their frames from these.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

namespace hakobu::host {

using TimerId = std::uint64_t;
using TimerFn = std::function<void(std::uint64_t now_us)>;

class Timers {
 public:
  // Fires once at t_us.
  TimerId at(std::uint64_t t_us, TimerFn fn);
  // Fires at first_us, first_us + period_us, ... (period_us > 0).
  TimerId every(std::uint64_t period_us, TimerFn fn, std::uint64_t first_us);
  void cancel(TimerId id);
  bool empty() const { return entries_.empty(); }
  // The earliest due time; false when there is no timer.
  bool nextDue(std::uint64_t* t_us) const;
  // Fires the earliest timer if it is due at or before now_us; false otherwise.
  bool fireDue(std::uint64_t now_us);

 private:
  struct Entry {
    TimerId id;
    std::uint64_t due_us;
    std::uint64_t period_us;   // 0: one-shot
    TimerFn fn;
  };
  std::size_t earliest() const;
  std::vector<Entry> entries_;
  TimerId next_id_ = 1;
};

}  // namespace hakobu::host
