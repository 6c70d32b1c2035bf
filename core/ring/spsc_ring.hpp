#pragma once
// Bounded lock-free single-producer single-consumer ring with an explicit full policy.
//
// Design: one sequence word per slot (after D. Vyukov's bounded queue). Position p = 0, 1, 2...
// lives in slot p & (capacity - 1), and the slot's `state` says what the slot holds:
//   2p        free, waiting for the item of position p
//   2p + 1    holds the item of position p
//   kReading  the consumer is copying the item out (drop-oldest policy only)
// A push reads and writes only the state of the producer's slot, a pop only that of the
// consumer's slot: neither side reads the other's index on the hot path, so there is no shared
// index to cache. head/tail are kept on separate cache lines, each next to the counters its
// own thread writes, and are read by other threads only for size_approx().
//
// Full policy (a constructor argument):
//  - kDropNewest: a push into a full ring is refused and counted; queued items are never
//    touched by the producer.
//  - kDropOldest: a push into a full ring takes the slot of the oldest unread item. The
//    producer and the consumer both claim that item with a compare-exchange on its state, so
//    exactly one of them gets it: if the producer wins, the item is counted in dropped_oldest
//    and overwritten; if the consumer is copying it at that moment, the new item is refused
//    instead (counted in dropped_newest), because the producer never waits for the consumer.
//    The consumer skips positions the producer overwrote.
// Guarantee (both policies): the consumer receives a subsequence of the stored items, in push
// order, none twice, and pushed == popped + dropped_oldest + items still queued.
// Neither side allocates after construction, blocks or spins on the other.

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

#include "core/ring/full_policy.hpp"

namespace saloam::ring {

/// What try_push did with the item.
enum class PushResult {
  kStored,               ///< queued
  kStoredDroppedOldest,  ///< queued; the oldest unread item was discarded to make room
  kRefused,              ///< not queued: the ring was full (counted in dropped_newest)
};

/// Snapshot of a ring's counters (each has a single writer; read relaxed from any thread).
struct RingCounters {
  std::uint64_t pushed = 0;          ///< items stored by try_push
  std::uint64_t popped = 0;          ///< items handed to the consumer
  std::uint64_t dropped_newest = 0;  ///< pushes refused because the ring was full
  std::uint64_t dropped_oldest = 0;  ///< stored items discarded unread (drop-oldest policy)
};

inline constexpr std::size_t kCacheLineBytes = 64;

template <typename T>
class SpscRing {
  static_assert(std::is_nothrow_default_constructible_v<T>, "slots are constructed up front");
  static_assert(std::is_nothrow_move_assignable_v<T>, "a pop must not throw halfway");

 public:
  /// `capacity` must be a power of two (>= 1); anything else throws std::invalid_argument.
  explicit SpscRing(std::size_t capacity, FullPolicy policy = FullPolicy::kDropNewest)
      : mask_(checked_capacity(capacity) - 1), policy_(policy), slots_(new Slot[capacity]) {
    for (std::size_t i = 0; i < capacity; ++i) slots_[i].state.store(free_state(i), std::memory_order_relaxed);
  }

  SpscRing(const SpscRing&) = delete;
  SpscRing& operator=(const SpscRing&) = delete;

  /// Producer thread only.
  PushResult try_push(const T& item) { return push_impl(item, false); }
  PushResult try_push(T&& item) { return push_impl(std::move(item), false); }
  /// Producer thread only, for a producer that waits for room and tries again (a lossless
  /// hand-over): stores the item if its slot is free and returns true; otherwise leaves the ring
  /// and its counters alone (nothing is refused or dropped, whatever the policy) and `item`
  /// unchanged.
  bool try_push_if_room(const T& item) { return push_impl(item, true) != PushResult::kRefused; }
  bool try_push_if_room(T&& item) { return push_impl(std::move(item), true) != PushResult::kRefused; }

  /// Consumer thread only: moves the oldest queued item into `out`; false when empty.
  bool try_pop(T& out) {
    std::uint64_t pos = tail_.position.load(std::memory_order_relaxed);
    for (;;) {
      Slot& slot = slots_[pos & mask_];
      std::uint64_t state = slot.state.load(std::memory_order_acquire);
      if (state == full_state(pos)) {
        if (policy_ == FullPolicy::kDropOldest &&
            !slot.state.compare_exchange_strong(state, kReading, std::memory_order_acquire,
                                                std::memory_order_relaxed)) {
          continue;  // the producer took this item a moment ago: look again
        }
        out = std::move(slot.value);
        slot.state.store(free_state(pos + capacity()), std::memory_order_release);
        tail_.position.store(pos + 1, std::memory_order_relaxed);
        bump(tail_.popped);
        return true;
      }
      if (state == free_state(pos)) {
        tail_.position.store(pos, std::memory_order_relaxed);
        return false;
      }
      // The producer overwrote position pos with position u = state / 2 (u = pos + k *
      // capacity). It has stored every position below u, so the oldest one that can still be
      // queued is u - capacity + 1.
      pos = (state >> 1) - capacity() + 1;
    }
  }

  /// Consumer thread only: pops up to out.size() items; returns how many.
  std::size_t try_pop_batch(std::span<T> out) {
    std::size_t n = 0;
    while (n < out.size() && try_pop(out[n])) ++n;
    return n;
  }

  std::size_t capacity() const { return mask_ + 1; }
  FullPolicy policy() const { return policy_; }

  /// Items queued, approximately when called while the other thread works (any thread).
  std::size_t size_approx() const {
    const std::uint64_t tail = tail_.position.load(std::memory_order_relaxed);
    const std::uint64_t head = head_.position.load(std::memory_order_relaxed);
    return head > tail ? static_cast<std::size_t>(std::min<std::uint64_t>(head - tail, capacity())) : 0;
  }
  bool empty_approx() const { return size_approx() == 0; }

  /// Counters, any thread (each value is exact for its own thread's view).
  RingCounters counters() const {
    return {head_.pushed.load(std::memory_order_relaxed), tail_.popped.load(std::memory_order_relaxed),
            head_.dropped_newest.load(std::memory_order_relaxed),
            head_.dropped_oldest.load(std::memory_order_relaxed)};
  }

 private:
  struct alignas(kCacheLineBytes) Slot {
    std::atomic<std::uint64_t> state{0};
    T value{};
  };
  // Each thread's index and counters on a line of their own.
  struct alignas(kCacheLineBytes) ProducerSide {
    std::atomic<std::uint64_t> position{0};
    std::atomic<std::uint64_t> pushed{0};
    std::atomic<std::uint64_t> dropped_newest{0};
    std::atomic<std::uint64_t> dropped_oldest{0};
  };
  struct alignas(kCacheLineBytes) ConsumerSide {
    std::atomic<std::uint64_t> position{0};
    std::atomic<std::uint64_t> popped{0};
  };

  static constexpr std::uint64_t kReading = ~std::uint64_t{0};
  static constexpr std::uint64_t free_state(std::uint64_t pos) { return 2 * pos; }
  static constexpr std::uint64_t full_state(std::uint64_t pos) { return 2 * pos + 1; }

  // Single-writer counters: a load and a store, no read-modify-write.
  static void bump(std::atomic<std::uint64_t>& counter) {
    counter.store(counter.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
  }

  static std::size_t checked_capacity(std::size_t capacity) {
    if (capacity == 0 || (capacity & (capacity - 1)) != 0 || capacity > (std::size_t{1} << 40)) {
      throw std::invalid_argument("SpscRing: capacity " + std::to_string(capacity) +
                                  " is not a power of two between 1 and 2^40");
    }
    return capacity;
  }

  // `retrying`: the producer waits for room and tries again, so a full ring neither refuses
  // (counts) the item nor drops the oldest, whatever the policy: the item is only delayed.
  template <typename U>
  PushResult push_impl(U&& item, bool retrying) {
    const std::uint64_t pos = head_.position.load(std::memory_order_relaxed);
    Slot& slot = slots_[pos & mask_];
    std::uint64_t state = slot.state.load(std::memory_order_acquire);
    PushResult result = PushResult::kStored;
    while (state != free_state(pos)) {
      // The slot holds position pos - capacity, unread (or being read).
      if (retrying) return PushResult::kRefused;
      if (policy_ == FullPolicy::kDropNewest || state == kReading) {
        bump(head_.dropped_newest);
        return PushResult::kRefused;
      }
      if (slot.state.compare_exchange_strong(state, free_state(pos), std::memory_order_acquire,
                                             std::memory_order_acquire)) {
        bump(head_.dropped_oldest);
        result = PushResult::kStoredDroppedOldest;
        break;
      }
      // The consumer claimed the item first: state is now kReading, or free if it finished.
    }
    slot.value = std::forward<U>(item);
    slot.state.store(full_state(pos), std::memory_order_release);
    head_.position.store(pos + 1, std::memory_order_relaxed);
    bump(head_.pushed);
    return result;
  }

  const std::size_t mask_;
  const FullPolicy policy_;
  std::unique_ptr<Slot[]> slots_;
  ProducerSide head_;
  ConsumerSide tail_;
};

}  // namespace saloam::ring
