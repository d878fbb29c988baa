#include "hal/host/realtime_loop.h"

namespace hakobu::host {

std::uint64_t WallClock::nowUs() const {
  auto d = std::chrono::steady_clock::now() - start_;
  return static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::microseconds>(d).count());
}

RealTimeLoop::~RealTimeLoop() {
  requestStop();
  join();
}

void RealTimeLoop::post(std::function<void()> fn) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    inbox_.push_back(std::move(fn));
  }
  wake_.notify_one();
}

bool RealTimeLoop::runPosted() {
  std::vector<std::function<void()>> work;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    work.swap(inbox_);
  }
  for (auto& fn : work) fn();
  return !work.empty();
}

void RealTimeLoop::run() {
  while (!stop_.load()) {
    bool busy = runPosted();
    while (runtime_.deliverOne()) busy = true;
    if (timers_.fireDue(clock_.nowUs())) busy = true;
    if (busy) continue;
    std::unique_lock<std::mutex> lock(mutex_);
    if (!inbox_.empty() || stop_.load()) continue;
    std::uint64_t due = 0;
    if (timers_.nextDue(&due))
      wake_.wait_until(lock, clock_.at(due));
    else
      wake_.wait(lock);
  }
}

void RealTimeLoop::start() {
  stop_.store(false);
  thread_ = std::thread([this] { run(); });
}

void RealTimeLoop::join() {
  if (thread_.joinable()) thread_.join();
}

void RealTimeLoop::requestStop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_.store(true);
  }
  wake_.notify_all();
}

}  // namespace hakobu::host
