#pragma once
// A bounded queue between two threads: core/ring's SpscRing with a way to wait (C++20 atomic
// wait/notify) for the offline (lockstep) mode, and its plain non-blocking operations for the
// real-time mode. Items move by swapping (Swapped<T>: std::swap, three moves, or a swap found by
// ADL), so that the producer gets an old buffer back for each item it hands over and the
// consumer gives its old one back: no allocation in steady state (a vector's move only takes its
// buffer).

#include <atomic>
#include <cstdint>
#include <utility>

#include "core/ring/spsc_ring.hpp"

namespace saloam::pipeline {

/// A queue element that moves by swapping its value (noexcept, no allocation).
template <typename T>
struct Swapped {
  T value;
  Swapped() noexcept {}
  Swapped(Swapped&& other) noexcept { swap_values(other); }
  Swapped& operator=(Swapped&& other) noexcept {
    swap_values(other);
    return *this;
  }
  Swapped(const Swapped&) = delete;
  Swapped& operator=(const Swapped&) = delete;
  ~Swapped() = default;

 private:
  void swap_values(Swapped& other) noexcept {
    using std::swap;
    swap(value, other.value);
  }
};

template <typename T>
class Channel {
 public:
  Channel(std::size_t capacity, ring::FullPolicy policy) : ring_(capacity, policy) {}

  // Producer side.
  /// Never waits: stores `item` (which receives an old buffer in exchange) or refuses it per the
  /// policy (then `item` is unchanged).
  ring::PushResult try_push(T& item) {
    Swapped<T> carrier;
    exchange(carrier, item);
    const ring::PushResult result = ring_.try_push(std::move(carrier));
    exchange(carrier, item);
    if (result != ring::PushResult::kRefused) ring_bell(pushed_bell_);
    return result;
  }
  /// Waits while the queue is full (lockstep mode only; the consumer must be running). A wait is
  /// not a refusal: the counters show no drop.
  void push_wait(T& item) {
    Swapped<T> carrier;
    exchange(carrier, item);
    for (;;) {
      const std::uint32_t seen = popped_bell_.load(std::memory_order_acquire);
      if (ring_.try_push_if_room(std::move(carrier))) break;  // a full ring leaves the carrier alone
      popped_bell_.wait(seen, std::memory_order_acquire);
    }
    exchange(carrier, item);  // the slot's old buffer
    ring_bell(pushed_bell_);
  }
  /// No more items: a consumer waiting in pop_wait returns false once the queue is empty.
  void close() {
    closed_.store(true, std::memory_order_release);
    ring_bell(pushed_bell_);
  }

  // Consumer side.
  /// The oldest item into `out` (whose old buffer goes back to the producer); false if empty.
  bool try_pop(T& out) {
    Swapped<T> carrier;
    exchange(carrier, out);
    const bool popped = ring_.try_pop(carrier);
    exchange(carrier, out);
    if (popped) ring_bell(popped_bell_);
    return popped;
  }

  enum class Waited : std::uint8_t { kItem, kClosed, kInterrupted };
  /// Waits for an item (kItem), or until the queue is closed and empty (kClosed), or until
  /// `interrupt` is set and wake() has rung (kInterrupted): another thread's request reaches a
  /// consumer that has no item to take.
  Waited pop_wait_unless(T& out, const std::atomic<bool>& interrupt) {
    for (;;) {
      const std::uint32_t seen = pushed_bell_.load(std::memory_order_acquire);
      if (try_pop(out)) return Waited::kItem;
      if (closed_.load(std::memory_order_acquire)) return try_pop(out) ? Waited::kItem : Waited::kClosed;
      if (interrupt.load(std::memory_order_acquire)) return Waited::kInterrupted;
      pushed_bell_.wait(seen, std::memory_order_acquire);
    }
  }
  /// Any thread: wakes a consumer waiting in pop_wait_unless so that it checks its flag.
  void wake() { ring_bell(pushed_bell_); }
  /// Waits for an item; false when the queue is closed and empty.
  bool pop_wait(T& out) {
    static const std::atomic<bool> never{false};
    return pop_wait_unless(out, never) == Waited::kItem;
  }

  ring::RingCounters counters() const { return ring_.counters(); }
  std::size_t size_approx() const { return ring_.size_approx(); }
  /// close() was called (items may still be queued).
  bool closed() const { return closed_.load(std::memory_order_acquire); }

 private:
  static void exchange(Swapped<T>& carrier, T& item) noexcept {
    using std::swap;
    swap(carrier.value, item);
  }
  static void ring_bell(std::atomic<std::uint32_t>& bell) {
    bell.fetch_add(1, std::memory_order_acq_rel);
    bell.notify_all();
  }

  ring::SpscRing<Swapped<T>> ring_;
  std::atomic<std::uint32_t> pushed_bell_{0};
  std::atomic<std::uint32_t> popped_bell_{0};
  std::atomic<bool> closed_{false};
};

}  // namespace saloam::pipeline
