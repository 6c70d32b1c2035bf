// Two threads through SpscRing, a million items (each ring of 2..1024 slots wraps
// hundreds of times or more): nothing reordered, duplicated or torn, and every item that does not
// arrive is counted. Labelled tsan: also runs under ThreadSanitizer. Sized to take seconds, also
// on a loaded 2-core CI machine: the consumer yields when the ring is empty, so that a producer
// sharing its core is not starved for a whole time slice per ring-full of items.

#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cstdint>
#include <thread>
#include <vector>

#include "core/ring/spsc_ring.hpp"

namespace saloam::ring {
namespace {

#if defined(__SANITIZE_THREAD__)
constexpr std::uint64_t kItems = 100'000;  // TSan runs ~10x slower
#else
constexpr std::uint64_t kItems = 1'000'000;
#endif

// An item large enough that a torn copy would show: every word derives from the sequence.
struct Item {
  std::uint64_t seq = 0;
  std::array<std::uint64_t, 15> words{};

  static Item make(std::uint64_t seq) {
    Item item;
    item.seq = seq;
    for (std::size_t i = 0; i < item.words.size(); ++i) item.words[i] = seq * 0x9E3779B97F4A7C15ULL + i;
    return item;
  }
  bool intact() const {
    for (std::size_t i = 0; i < words.size(); ++i) {
      if (words[i] != seq * 0x9E3779B97F4A7C15ULL + i) return false;
    }
    return true;
  }
};

struct Outcome {
  std::vector<std::uint8_t> refused;   // written by the producer only
  std::vector<std::uint8_t> received;  // written by the consumer only
  std::uint64_t received_count = 0;
  std::uint64_t out_of_order = 0;
  std::uint64_t torn = 0;
  RingCounters counters;
};

// `retry`: the producer waits for room (try_push_if_room) until the item is stored (lossless use).
// `slow_every`: the consumer dawdles every that many items, so that the ring fills up.
Outcome run(FullPolicy policy, std::size_t capacity, bool retry, std::uint64_t slow_every) {
  SpscRing<Item> ring(capacity, policy);
  Outcome out;
  out.refused.assign(kItems, 0);
  out.received.assign(kItems, 0);
  std::atomic<bool> producer_done{false};

  std::thread consumer([&] {
    Item item;
    std::uint64_t last = 0;
    bool first = true;
    auto take = [&] {
      if (!item.intact()) ++out.torn;
      if (!first && item.seq <= last) ++out.out_of_order;
      if (item.seq < kItems) out.received[item.seq] += 1;
      first = false;
      last = item.seq;
      ++out.received_count;
      if (slow_every != 0 && out.received_count % slow_every == 0) {
        for (int i = 0; i < 2000; ++i) std::atomic_signal_fence(std::memory_order_seq_cst);
        std::this_thread::yield();
      }
    };
    while (!producer_done.load(std::memory_order_acquire)) {
      if (ring.try_pop(item)) {
        take();
      } else {
        std::this_thread::yield();
      }
    }
    while (ring.try_pop(item)) take();
  });

  for (std::uint64_t seq = 0; seq < kItems; ++seq) {
    const Item item = Item::make(seq);
    if (retry) {
      while (!ring.try_push_if_room(item)) std::this_thread::yield();
    } else if (ring.try_push(item) == PushResult::kRefused) {
      out.refused[seq] = 1;
    }
  }
  producer_done.store(true, std::memory_order_release);
  consumer.join();
  out.counters = ring.counters();
  return out;
}

void expect_every_item_accounted(const Outcome& out) {
  EXPECT_EQ(out.torn, 0u);
  EXPECT_EQ(out.out_of_order, 0u);
  std::uint64_t refused = 0;
  std::uint64_t missing = 0;
  for (std::uint64_t seq = 0; seq < kItems; ++seq) {
    ASSERT_LE(out.received[seq] + out.refused[seq], 1) << "item " << seq << " delivered twice or both refused and delivered";
    refused += out.refused[seq];
    missing += (out.received[seq] + out.refused[seq] == 0) ? 1 : 0;
  }
  const RingCounters& c = out.counters;
  EXPECT_EQ(c.dropped_newest, refused);
  EXPECT_EQ(c.dropped_oldest, missing) << "items neither refused nor delivered must be counted as dropped_oldest";
  EXPECT_EQ(c.popped, out.received_count);
  EXPECT_EQ(c.pushed, c.popped + c.dropped_oldest);
  EXPECT_EQ(c.pushed + c.dropped_newest, kItems);
}

// A producer that waits for room loses nothing and counts nothing as dropped, whatever the
// ring's policy: a wait is not a refusal (the lockstep pipeline's drop counts rely on it).
void expect_lossless(FullPolicy policy) {
  // 1024 slots: still ~300 wrap-arounds, and a producer that must wait for the consumer does
  // so ~300 times rather than ~5000 (each wait can cost a time slice on a loaded machine).
  const Outcome out = run(policy, 1024, /*retry=*/true, /*slow_every=*/0);
  expect_every_item_accounted(out);
  EXPECT_EQ(out.received_count, kItems);
  EXPECT_EQ(out.counters.pushed, kItems);
  EXPECT_EQ(out.counters.dropped_newest, 0u);
  EXPECT_EQ(out.counters.dropped_oldest, 0u);
}

TEST(SpscRingStress, LosslessWhenTheProducerWaitsForRoom) { expect_lossless(FullPolicy::kDropNewest); }

TEST(SpscRingStress, WaitingForRoomNeverDropsTheOldest) { expect_lossless(FullPolicy::kDropOldest); }

TEST(SpscRingStress, DropNewestCountsEveryLoss) {
  const Outcome out = run(FullPolicy::kDropNewest, 16, /*retry=*/false, /*slow_every=*/1000);
  expect_every_item_accounted(out);
  EXPECT_GT(out.counters.dropped_newest, 0u) << "the consumer was slowed down: the ring must have filled";
  EXPECT_EQ(out.counters.dropped_oldest, 0u);
}

TEST(SpscRingStress, DropOldestCountsEveryLoss) {
  const Outcome out = run(FullPolicy::kDropOldest, 16, /*retry=*/false, /*slow_every=*/1000);
  expect_every_item_accounted(out);
  EXPECT_GT(out.counters.dropped_oldest, 0u) << "the consumer was slowed down: the ring must have filled";
}

TEST(SpscRingStress, DropOldestWithATinyRingRacesOnEverySlot) {
  // Capacity 2: the producer and the consumer fight over the same slots all the time, which
  // exercises the compare-exchange on both sides.
  const Outcome out = run(FullPolicy::kDropOldest, 2, /*retry=*/false, /*slow_every=*/0);
  expect_every_item_accounted(out);
}

}  // namespace
}  // namespace saloam::ring
