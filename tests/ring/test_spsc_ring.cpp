// Single-thread semantics of SpscRing: capacity checks, FIFO order, both full policies and
// their counters, wrap-around, move-only items.

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "core/ring/spsc_ring.hpp"

namespace saloam::ring {
namespace {

std::vector<int> drain(SpscRing<int>& ring) {
  std::vector<int> out;
  int value = 0;
  while (ring.try_pop(value)) out.push_back(value);
  return out;
}

TEST(SpscRing, RefusesCapacitiesThatAreNotPowersOfTwo) {
  for (std::size_t bad : {0, 3, 6, 12, 1000}) {
    EXPECT_THROW(SpscRing<int>{bad}, std::invalid_argument) << bad;
  }
  for (std::size_t good : {1, 2, 4, 1024}) {
    SpscRing<int> ring(good);
    EXPECT_EQ(ring.capacity(), good);
  }
}

TEST(SpscRing, EmptyRingPopsNothing) {
  SpscRing<int> ring(8);
  int value = 42;
  EXPECT_FALSE(ring.try_pop(value));
  EXPECT_EQ(value, 42);
  EXPECT_EQ(ring.size_approx(), 0u);
  EXPECT_TRUE(ring.empty_approx());
}

TEST(SpscRing, KeepsOrderAcrossManyLaps) {
  for (FullPolicy policy : {FullPolicy::kDropNewest, FullPolicy::kDropOldest}) {
    SpscRing<int> ring(4, policy);
    int expected = 0;
    int next = 0;
    for (int round = 0; round < 1000; ++round) {
      const int burst = round % 5;  // 0..4 items, never more than the capacity
      for (int i = 0; i < burst; ++i) ASSERT_EQ(ring.try_push(next++), PushResult::kStored);
      EXPECT_EQ(ring.size_approx(), static_cast<std::size_t>(burst));
      int value = -1;
      while (ring.try_pop(value)) ASSERT_EQ(value, expected++);
    }
    EXPECT_EQ(expected, next);
    const RingCounters c = ring.counters();
    EXPECT_EQ(c.pushed, static_cast<std::uint64_t>(next));
    EXPECT_EQ(c.popped, static_cast<std::uint64_t>(next));
    EXPECT_EQ(c.dropped_newest, 0u);
    EXPECT_EQ(c.dropped_oldest, 0u);
  }
}

TEST(SpscRing, DropNewestRefusesWhenFullAndKeepsTheQueue) {
  SpscRing<int> ring(4, FullPolicy::kDropNewest);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(ring.try_push(i), PushResult::kStored);
  EXPECT_EQ(ring.size_approx(), 4u);
  for (int i = 4; i < 7; ++i) EXPECT_EQ(ring.try_push(i), PushResult::kRefused);
  EXPECT_EQ(drain(ring), (std::vector<int>{0, 1, 2, 3}));
  const RingCounters c = ring.counters();
  EXPECT_EQ(c.pushed, 4u);
  EXPECT_EQ(c.dropped_newest, 3u);
  EXPECT_EQ(c.dropped_oldest, 0u);
  EXPECT_EQ(c.popped, 4u);
  // Room again after the drain.
  EXPECT_EQ(ring.try_push(7), PushResult::kStored);
  EXPECT_EQ(drain(ring), (std::vector<int>{7}));
}

TEST(SpscRing, TryPushIfRoomNeitherRefusesNorDrops) {
  for (const FullPolicy policy : {FullPolicy::kDropNewest, FullPolicy::kDropOldest}) {
    SpscRing<int> ring(2, policy);
    EXPECT_TRUE(ring.try_push_if_room(0));
    EXPECT_TRUE(ring.try_push_if_room(1));
    EXPECT_FALSE(ring.try_push_if_room(2));  // full: not stored, the queue untouched
    EXPECT_FALSE(ring.try_push_if_room(3));
    const RingCounters full = ring.counters();
    EXPECT_EQ(full.pushed, 2u);
    EXPECT_EQ(full.dropped_newest, 0u);
    EXPECT_EQ(full.dropped_oldest, 0u);
    int out = -1;
    ASSERT_TRUE(ring.try_pop(out));
    EXPECT_EQ(out, 0);
    EXPECT_TRUE(ring.try_push_if_room(2));  // room again
    EXPECT_EQ(drain(ring), (std::vector<int>{1, 2}));
  }
}

TEST(SpscRing, DropOldestKeepsTheFreshestItems) {
  SpscRing<int> ring(4, FullPolicy::kDropOldest);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(ring.try_push(i), PushResult::kStored);
  for (int i = 4; i < 10; ++i) EXPECT_EQ(ring.try_push(i), PushResult::kStoredDroppedOldest);
  EXPECT_EQ(ring.size_approx(), 4u);
  EXPECT_EQ(drain(ring), (std::vector<int>{6, 7, 8, 9}));
  const RingCounters c = ring.counters();
  EXPECT_EQ(c.pushed, 10u);
  EXPECT_EQ(c.dropped_oldest, 6u);
  EXPECT_EQ(c.dropped_newest, 0u);
  EXPECT_EQ(c.popped, 4u);
  EXPECT_EQ(c.pushed, c.popped + c.dropped_oldest);
}

TEST(SpscRing, DropOldestInterleavedWithPops) {
  SpscRing<int> ring(4, FullPolicy::kDropOldest);
  for (int i = 0; i < 6; ++i) ring.try_push(i);  // 0 and 1 dropped
  int value = -1;
  ASSERT_TRUE(ring.try_pop(value));
  EXPECT_EQ(value, 2);
  for (int i = 6; i < 9; ++i) ring.try_push(i);  // room for 6, then 3 and 4 dropped
  EXPECT_EQ(drain(ring), (std::vector<int>{5, 6, 7, 8}));
  // The producer lapped the consumer several times over: the consumer jumps straight on.
  for (int i = 9; i < 9 + 4 * 10 + 2; ++i) ring.try_push(i);
  EXPECT_EQ(drain(ring), (std::vector<int>{47, 48, 49, 50}));
  const RingCounters c = ring.counters();
  EXPECT_EQ(c.pushed, 51u);
  EXPECT_EQ(c.popped, 9u);
  EXPECT_EQ(c.dropped_oldest, 42u);
}

TEST(SpscRing, CapacityOneWorksForBothPolicies) {
  SpscRing<int> newest(1, FullPolicy::kDropNewest);
  EXPECT_EQ(newest.try_push(1), PushResult::kStored);
  EXPECT_EQ(newest.try_push(2), PushResult::kRefused);
  EXPECT_EQ(drain(newest), (std::vector<int>{1}));

  SpscRing<int> oldest(1, FullPolicy::kDropOldest);
  EXPECT_EQ(oldest.try_push(1), PushResult::kStored);
  EXPECT_EQ(oldest.try_push(2), PushResult::kStoredDroppedOldest);
  EXPECT_EQ(oldest.try_push(3), PushResult::kStoredDroppedOldest);
  EXPECT_EQ(drain(oldest), (std::vector<int>{3}));
  EXPECT_EQ(oldest.try_push(4), PushResult::kStored);
  EXPECT_EQ(drain(oldest), (std::vector<int>{4}));
}

TEST(SpscRing, PopBatchTakesWhatIsThere) {
  SpscRing<int> ring(8);
  for (int i = 0; i < 5; ++i) ring.try_push(i);
  std::array<int, 3> batch{};
  EXPECT_EQ(ring.try_pop_batch(batch), 3u);
  EXPECT_EQ(batch, (std::array<int, 3>{0, 1, 2}));
  EXPECT_EQ(ring.try_pop_batch(batch), 2u);
  EXPECT_EQ(batch[0], 3);
  EXPECT_EQ(batch[1], 4);
  EXPECT_EQ(ring.try_pop_batch(batch), 0u);
}

TEST(SpscRing, CarriesMoveOnlyItems) {
  SpscRing<std::unique_ptr<int>> ring(2, FullPolicy::kDropOldest);
  ring.try_push(std::make_unique<int>(1));
  ring.try_push(std::make_unique<int>(2));
  ring.try_push(std::make_unique<int>(3));  // destroys 1
  std::unique_ptr<int> out;
  ASSERT_TRUE(ring.try_pop(out));
  EXPECT_EQ(*out, 2);
  ASSERT_TRUE(ring.try_pop(out));
  EXPECT_EQ(*out, 3);
  EXPECT_FALSE(ring.try_pop(out));
}

TEST(SpscRing, SlotsAndSidesAreOnTheirOwnCacheLines) {
  struct Small {
    std::uint8_t byte = 0;
  };
  SpscRing<Small> ring(2);
  EXPECT_GE(sizeof(ring), 3 * kCacheLineBytes);
  EXPECT_EQ(alignof(SpscRing<Small>), kCacheLineBytes);
}

TEST(FullPolicy, ParsesTheConfigSpelling) {
  EXPECT_EQ(parse_full_policy("drop-newest"), FullPolicy::kDropNewest);
  EXPECT_EQ(parse_full_policy("drop-oldest"), FullPolicy::kDropOldest);
  EXPECT_EQ(parse_full_policy("drop_oldest"), std::nullopt);
  EXPECT_EQ(parse_full_policy(""), std::nullopt);
  EXPECT_EQ(to_string(FullPolicy::kDropOldest), "drop-oldest");
  EXPECT_EQ(parse_full_policy(to_string(FullPolicy::kDropNewest)), FullPolicy::kDropNewest);
}

}  // namespace
}  // namespace saloam::ring
