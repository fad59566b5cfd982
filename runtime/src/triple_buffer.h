// A single-producer, single-consumer triple buffer: the producer writes a whole value into its private slot
// and publishes it with one atomic exchange; the consumer takes the newest published value with another.
// Neither waits, neither sees a value half-written, and old values are simply overwritten.
#pragma once
#include <atomic>
#include <cstdint>

namespace voxshell {

template <class T>
class TripleBuffer {
 public:
  T& write_slot() { return slot_[back_]; }
  void publish() {
    const uint32_t old = middle_.exchange(back_ | kFresh, std::memory_order_acq_rel);
    back_ = old & 3;
  }
  // True if a newer value was taken; read_slot() holds the newest either way.
  bool take() {
    if (!(middle_.load(std::memory_order_acquire) & kFresh)) return false;
    const uint32_t old = middle_.exchange(front_, std::memory_order_acq_rel);
    front_ = old & 3;
    return true;
  }
  const T& read_slot() const { return slot_[front_]; }

 private:
  static constexpr uint32_t kFresh = 4;
  T slot_[3]{};
  std::atomic<uint32_t> middle_{1};
  uint32_t back_ = 0, front_ = 2;  // owned by the producer and by the consumer
};

}  // namespace voxshell
