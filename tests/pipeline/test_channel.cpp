// The queue between the pipeline's threads: lockstep waits are not drops, items move by swapping.

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

#include "core/pipeline/channel.hpp"

namespace saloam::pipeline {
namespace {

TEST(Channel, AWaitForRoomIsNotCountedAsADrop) {
  for (const ring::FullPolicy policy : {ring::FullPolicy::kDropNewest, ring::FullPolicy::kDropOldest}) {
    Channel<std::vector<int>> channel(1, policy);
    std::vector<int> first{1};
    channel.push_wait(first);
    std::atomic<bool> second_stored{false};
    std::vector<std::vector<int>> popped;
    std::thread consumer([&] {
      // The producer is waiting on the full queue by now (or soon); it must still be after this.
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      EXPECT_FALSE(second_stored.load());
      std::vector<int> out;
      while (channel.pop_wait(out)) popped.push_back(out);
    });
    std::vector<int> second{2, 2};
    channel.push_wait(second);
    second_stored.store(true);
    channel.close();
    consumer.join();
    ASSERT_EQ(popped.size(), 2U);
    EXPECT_EQ(popped[0], (std::vector<int>{1}));
    EXPECT_EQ(popped[1], (std::vector<int>{2, 2}));
    const ring::RingCounters c = channel.counters();
    EXPECT_EQ(c.pushed, 2U);
    EXPECT_EQ(c.popped, 2U);
    EXPECT_EQ(c.dropped_newest, 0U) << "a lockstep wait reported as a refused scan";
    EXPECT_EQ(c.dropped_oldest, 0U);
  }
}

TEST(Channel, ARefusedTryPushIsCountedAndLeavesTheItem) {
  Channel<std::vector<int>> channel(1, ring::FullPolicy::kDropNewest);
  std::vector<int> first{1};
  EXPECT_EQ(channel.try_push(first), ring::PushResult::kStored);
  std::vector<int> second{2};
  EXPECT_EQ(channel.try_push(second), ring::PushResult::kRefused);
  EXPECT_EQ(second, (std::vector<int>{2}));
  EXPECT_EQ(channel.counters().dropped_newest, 1U);
}

}  // namespace
}  // namespace saloam::pipeline
