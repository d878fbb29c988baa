#include "hal/host/queue.h"

#include <cstring>

namespace hakobu::host {

ObserverQueue::ObserverQueue(hal::ObserverBase& observer)
    : observer_(observer),
      size_(observer.size()),
      depth_(observer.depth() ? observer.depth() : 1),
      storage_((depth_ + 1) * size_),
      slots_(depth_ + 1),
      ring_(depth_) {
  free_.reserve(depth_ + 1);
  for (std::size_t i = depth_ + 1; i-- > 0;) free_.push_back(i);
}

ObserverQueue::Push ObserverQueue::push(const void* data, std::uint64_t sequence,
                                        std::size_t connection, std::size_t* dropped_connection) {
  hal::PortCounters& c = observer_.counters();
  Push result = Push::kQueued;
  if (count_ == depth_) {
    if (observer_.overflow() == hal::Overflow::kReject) {
      ++c.rejected;
      return Push::kRejected;
    }
    std::size_t oldest = ring_[head_];
    head_ = (head_ + 1) % depth_;
    --count_;
    free_.push_back(oldest);
    *dropped_connection = slots_[oldest].connection;
    ++c.dropped;
    result = Push::kQueuedDroppedOldest;
  }
  std::size_t slot = free_.back();
  free_.pop_back();
  std::memcpy(bytes(slot), data, size_);
  slots_[slot].sequence = sequence;
  slots_[slot].connection = connection;
  ring_[(head_ + count_) % depth_] = slot;
  ++count_;
  ++c.sent;
  if (count_ > c.max_depth) c.max_depth = static_cast<std::uint32_t>(count_);
  return result;
}

void ObserverQueue::deliverOne() {
  std::size_t slot = ring_[head_];
  head_ = (head_ + 1) % depth_;
  --count_;
  // The slot is in neither the ring nor the free list while the handler runs.
  observer_.deliver(bytes(slot));
  free_.push_back(slot);
}

}  // namespace hakobu::host
