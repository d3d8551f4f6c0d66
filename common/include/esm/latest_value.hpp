#pragma once
// A single-producer, single-consumer hand-off of the latest value: a triple buffer. The producer
// fills its slot and swaps it with the shared middle slot; the consumer swaps the middle slot with its
// own when a fresh one is there. Neither side ever waits for the other or copies a value, and the
// consumer always sees a whole value, never a half-written one. Values are written in place, so a
// large fixed-capacity T costs nothing per hand-off.

#include <array>
#include <atomic>
#include <cstdint>

namespace esm {

template <typename T>
class LatestValue {
 public:
  // The producer's slot: fill it, then publish().
  T& write_slot() { return slots_[write_]; }
  void publish() { write_ = middle_.exchange(write_ | kFresh, std::memory_order_acq_rel) & kIndex; }

  // The consumer: takes the newest published value if there is one; returns whether it did.
  bool take() {
    if ((middle_.load(std::memory_order_relaxed) & kFresh) == 0) return false;
    read_ = middle_.exchange(read_, std::memory_order_acq_rel) & kIndex;
    return true;
  }
  // The value last taken (a default T before any).
  const T& read() const { return slots_[read_]; }

 private:
  static constexpr std::uint8_t kIndex = 0x3;
  static constexpr std::uint8_t kFresh = 0x4;
  std::array<T, 3> slots_{};
  std::uint8_t write_ = 0;
  std::atomic<std::uint8_t> middle_{1};
  std::uint8_t read_ = 2;
  static_assert(std::atomic<std::uint8_t>::is_always_lock_free);
};

}  // namespace esm
