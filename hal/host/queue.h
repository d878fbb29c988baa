// One observer's bounded message queue, preallocated when the observer is
// first connected: depth + 1 slots of the message size (the extra slot holds
// the message being delivered, so a handler that sends to its own queue
// never overwrites the bytes it is reading).  No allocation per message.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "hal/object.h"

namespace hakobu::host {

class ObserverQueue {
 public:
  explicit ObserverQueue(hal::ObserverBase& observer);

  enum class Push { kQueued, kQueuedDroppedOldest, kRejected };
  // Copies `observer().size()` bytes in, tagged with a global sequence
  // number and the connection it came through.  When full: kNewestWins drops
  // the oldest (its connection is returned in *dropped_connection), kReject
  // refuses.  Updates the observer port's counters.
  Push push(const void* data, std::uint64_t sequence, std::size_t connection,
            std::size_t* dropped_connection);

  bool empty() const { return count_ == 0; }
  std::size_t size() const { return count_; }
  std::uint64_t headSequence() const { return slots_[ring_[head_]].sequence; }
  // Hands the oldest message to the observer's object.
  void deliverOne();

  hal::ObserverBase& observer() const { return observer_; }

 private:
  struct Slot {
    std::uint64_t sequence = 0;
    std::size_t connection = 0;
  };
  unsigned char* bytes(std::size_t slot) { return storage_.data() + slot * size_; }

  hal::ObserverBase& observer_;
  std::size_t size_;
  std::size_t depth_;
  std::vector<unsigned char> storage_;   // (depth + 1) * size bytes
  std::vector<Slot> slots_;              // depth + 1
  std::vector<std::size_t> ring_;        // slot indices, oldest at head_
  std::vector<std::size_t> free_;        // unused slot indices
  std::size_t head_ = 0;
  std::size_t count_ = 0;
};

}  // namespace hakobu::host
