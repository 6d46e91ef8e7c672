// The latest complete snapshot of something rebuilt beside the cycle (a sensed cloud),
// handed to the cycle without a lock: a triple buffer. One writer fills back() and
// publishes it; one reader takes the newest published snapshot. Both sides are
// wait-free and allocate nothing; the reader never sees a snapshot being written.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>

namespace kinsweep {

template <class T>
class SnapshotBuffer {
 public:
  SnapshotBuffer() = default;
  SnapshotBuffer(const SnapshotBuffer&) = delete;
  SnapshotBuffer& operator=(const SnapshotBuffer&) = delete;

  /// Writer: the slot to fill. Neither the reader's nor the latest published one.
  T& back() { return slots_[back_]; }

  /// Writer: makes back() the newest snapshot; back() is then another free slot
  /// (holding an older snapshot, whose buffers can be reused).
  void publish() {
    const std::uint8_t old = middle_.exchange(static_cast<std::uint8_t>(back_ | kFresh), std::memory_order_acq_rel);
    back_ = old & kIndex;
    ++published_;
  }

  /// Reader: the newest published snapshot, or the default T before the first
  /// publish(). Stays valid and unchanged until the reader's next call to latest().
  const T& latest() {
    if (middle_.load(std::memory_order_relaxed) & kFresh) {
      const std::uint8_t old = middle_.exchange(front_, std::memory_order_acq_rel);
      front_ = old & kIndex;
    }
    return slots_[front_];
  }

  /// Writer: how many snapshots were published.
  std::uint64_t published() const { return published_; }

 private:
  static constexpr std::uint8_t kIndex = 0x3, kFresh = 0x4;
  std::array<T, 3> slots_{};
  std::uint8_t back_ = 0;                // writer's
  std::atomic<std::uint8_t> middle_{1};  // shared: index | kFresh
  std::uint8_t front_ = 2;               // reader's
  std::uint64_t published_ = 0;
};

}  // namespace kinsweep
