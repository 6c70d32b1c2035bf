#pragma once
// The newest value of something one thread produces and another reads (the map correction):
// a triple buffer. Neither side waits or allocates; the reader always gets a whole value.

#include <atomic>
#include <cstdint>

namespace saloam::pipeline {

template <typename T>
class LatestValue {
 public:
  /// Writer thread only.
  void publish(const T& value) {
    buffers_[back_] = value;
    const std::uint8_t previous = middle_.exchange(static_cast<std::uint8_t>(back_ | kFresh), std::memory_order_acq_rel);
    back_ = previous & kIndex;
  }
  /// Reader thread only: the newest published value (a default T before the first publish);
  /// returns whether it is newer than the previous read.
  bool read(T& out) {
    bool fresh = false;
    if ((middle_.load(std::memory_order_acquire) & kFresh) != 0) {
      const std::uint8_t previous = middle_.exchange(front_, std::memory_order_acq_rel);
      front_ = previous & kIndex;
      fresh = true;
    }
    out = buffers_[front_];
    return fresh;
  }

 private:
  static constexpr std::uint8_t kIndex = 0x3;
  static constexpr std::uint8_t kFresh = 0x4;
  T buffers_[3]{};
  std::uint8_t back_ = 0;                 // writer's
  std::atomic<std::uint8_t> middle_{1};   // exchanged; kFresh when it holds an unread value
  std::uint8_t front_ = 2;                // reader's
};

}  // namespace saloam::pipeline
