#include "hal/host/sim_loop.h"

namespace hakobu::host {

bool SimLoop::step() {
  if (runtime_.deliverOne()) {
    ++events_;
    return true;
  }
  std::uint64_t due = 0;
  if (!timers_.nextDue(&due)) return false;
  if (due > clock_.nowUs()) clock_.set(due);
  timers_.fireDue(clock_.nowUs());
  ++events_;
  return true;
}

std::size_t SimLoop::drain() {
  std::size_t n = 0;
  while (runtime_.deliverOne()) ++n;
  events_ += n;
  return n;
}

std::size_t SimLoop::runUntil(std::uint64_t t_us) {
  std::size_t n = drain();
  std::uint64_t due = 0;
  while (timers_.nextDue(&due) && due <= t_us) {
    if (due > clock_.nowUs()) clock_.set(due);
    timers_.fireDue(clock_.nowUs());
    ++events_;
    ++n;
    n += drain();
  }
  if (t_us > clock_.nowUs()) clock_.set(t_us);
  return n;
}

}  // namespace hakobu::host
