#include "hal/host/timers.h"

#include <utility>

namespace hakobu::host {

TimerId Timers::at(std::uint64_t t_us, TimerFn fn) {
  entries_.push_back(Entry{next_id_, t_us, 0, std::move(fn)});
  return next_id_++;
}

TimerId Timers::every(std::uint64_t period_us, TimerFn fn, std::uint64_t first_us) {
  entries_.push_back(Entry{next_id_, first_us, period_us ? period_us : 1, std::move(fn)});
  return next_id_++;
}

void Timers::cancel(TimerId id) {
  for (std::size_t i = 0; i < entries_.size(); ++i)
    if (entries_[i].id == id) {
      entries_.erase(entries_.begin() + static_cast<std::ptrdiff_t>(i));
      return;
    }
}

std::size_t Timers::earliest() const {
  std::size_t best = 0;
  for (std::size_t i = 1; i < entries_.size(); ++i) {
    const Entry& e = entries_[i];
    const Entry& b = entries_[best];
    if (e.due_us < b.due_us || (e.due_us == b.due_us && e.id < b.id)) best = i;
  }
  return best;
}

bool Timers::nextDue(std::uint64_t* t_us) const {
  if (entries_.empty()) return false;
  *t_us = entries_[earliest()].due_us;
  return true;
}

bool Timers::fireDue(std::uint64_t now_us) {
  if (entries_.empty()) return false;
  std::size_t i = earliest();
  if (entries_[i].due_us > now_us) return false;
  TimerFn fn;
  std::uint64_t due = entries_[i].due_us;
  if (entries_[i].period_us) {
    entries_[i].due_us += entries_[i].period_us;
    fn = entries_[i].fn;   // a copy: the callback may add or cancel timers
  } else {
    fn = std::move(entries_[i].fn);
    entries_.erase(entries_.begin() + static_cast<std::ptrdiff_t>(i));
  }
  fn(due);
  return true;
}

}  // namespace hakobu::host
