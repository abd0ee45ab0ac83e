#pragma once

#include <array>
#include <atomic>
#include <cstdint>

namespace snake {

/// A latest-value hand-off between one writer and one reader (a triple buffer): the writer never
/// waits and never overwrites what the reader holds; the reader always gets the newest complete
/// value. The three slots are constructed once (size them before use), so publishing a value
/// copies into preallocated storage and allocates nothing as long as T's copy does not grow.
template <class T>
class LatestValue {
 public:
  explicit LatestValue(const T& initial = T{}) : slots_{initial, initial, initial} {}

  /// Writer: the slot to fill; then publish().
  T& back() { return slots_[back_]; }

  /// Writer: makes the back slot the newest value.
  void publish() {
    const std::uint8_t previous =
        shared_.exchange(static_cast<std::uint8_t>(back_ | kFresh), std::memory_order_acq_rel);
    back_ = previous & kIndex;
  }

  /// Reader: true and `front()` refreshed when a newer value was published since the last call.
  bool refresh() {
    if ((shared_.load(std::memory_order_acquire) & kFresh) == 0) return false;
    const std::uint8_t previous = shared_.exchange(front_, std::memory_order_acq_rel);
    front_ = previous & kIndex;
    return true;
  }

  /// Reader: the value obtained by the last refresh().
  const T& front() const { return slots_[front_]; }

 private:
  static constexpr std::uint8_t kIndex = 0x3;
  static constexpr std::uint8_t kFresh = 0x4;

  std::array<T, 3> slots_;
  std::uint8_t back_ = 0;
  std::uint8_t front_ = 1;
  std::atomic<std::uint8_t> shared_{2};
};

}  // namespace snake
