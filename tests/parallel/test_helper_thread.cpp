// The fork-join helper: both halves run, the helper's on another thread unless the caller takes
// it back; failures reach the caller; it is reusable and shuts down with or without a task
// handed over.

#include <gtest/gtest.h>

#include <sched.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <stdexcept>
#include <thread>
#include <vector>

#include "core/parallel/helper_thread.hpp"

namespace saloam::parallel {
namespace {

// Keeps the calling thread busy (not asleep) for `duration`.
void busy_for(std::chrono::microseconds duration) {
  const auto end = std::chrono::steady_clock::now() + duration;
  while (std::chrono::steady_clock::now() < end) {
  }
}

TEST(HelperThread, RunsTheOtherHalfOnItsOwnThreadAndJoins) {
  HelperThread helper("test-helper");
  std::vector<int> here_out(1000), helper_out(1000);
  int on_helper = 0, on_caller = 0;
  for (int round = 0; round < 200; ++round) {
    std::thread::id helper_id;
    fork_join(
        &helper,
        [&] {
          for (int i = 0; i < 1000; ++i) here_out[i] = i + round;
          // Time for the helper to take its half in every tenth round, however it was woken.
          if (round % 10 == 0) busy_for(std::chrono::milliseconds(2));
        },
        [&] {
          helper_id = std::this_thread::get_id();
          for (int i = 0; i < 1000; ++i) helper_out[i] = 2 * i + round;
        });
    // Both halves are complete when fork_join returns (TSan checks the hand-over).
    ASSERT_EQ(here_out[999], 999 + round);
    ASSERT_EQ(helper_out[999], 1998 + round);
    ++(helper_id == std::this_thread::get_id() ? on_caller : on_helper);
  }
  EXPECT_GT(on_helper, 0);
  // What the helper had not taken within the caller's polling after its half, the caller ran.
  EXPECT_EQ(helper.taken_back(), static_cast<std::uint64_t>(on_caller));
}

TEST(HelperThread, ATaskTheHelperHasNotTakenRunsOnTheCaller) {
  // A background helper never polls: it sleeps between tasks, and a caller whose half is empty
  // is at its wait() long before the helper is woken. Each task still runs exactly once.
  HelperThread helper("test-late", /*background=*/true);
  const std::thread::id caller = std::this_thread::get_id();
  int runs = 0, on_caller = 0;
  for (int round = 0; round < 2000; ++round) {
    fork_join(
        &helper, [] {},
        [&] {
          ++runs;
          on_caller += std::this_thread::get_id() == caller;
        });
  }
  EXPECT_EQ(runs, 2000);
  EXPECT_GT(helper.taken_back(), 0U);
  EXPECT_EQ(helper.taken_back(), static_cast<std::uint64_t>(on_caller));
  // A failure of a task taken back reaches the caller the same way.
  EXPECT_THROW(fork_join(&helper, [] {}, [] { throw std::runtime_error("late"); }), std::runtime_error);
}

TEST(HelperThread, WithoutAHelperBothHalvesRunHereInOrder) {
  std::vector<int> order;
  fork_join(nullptr, [&] { order.push_back(1); }, [&] { order.push_back(2); });
  EXPECT_EQ(order, (std::vector<int>{1, 2}));
}

TEST(HelperThread, FailuresReachTheCallerAndTheHelperStaysUsable) {
  HelperThread helper("test-helper");
  EXPECT_THROW(fork_join(&helper, [] {}, [] { throw std::runtime_error("helper"); }), std::runtime_error);
  std::atomic<bool> helper_started{false}, helper_finished{false};
  // The caller's own failure waits for the helper's half if it has started (it uses the
  // caller's state); a half not yet started is dropped, as without a helper.
  for (int round = 0; round < 20; ++round) {
    helper_started = helper_finished = false;
    EXPECT_THROW(fork_join(
                     &helper,
                     [&] {
                       if (round % 2 == 0) busy_for(std::chrono::milliseconds(2));
                       throw std::logic_error("here");
                     },
                     [&] {
                       helper_started = true;
                       std::this_thread::sleep_for(std::chrono::milliseconds(5));
                       helper_finished = true;
                     }),
                 std::logic_error);
    EXPECT_EQ(helper_started, helper_finished) << round;
  }
  int value = 0;
  fork_join(&helper, [] {}, [&] { value = 7; });
  EXPECT_EQ(value, 7);
}

TEST(HelperThread, ANestedForkJoinOnTheSameHelperIsRefused) {
  HelperThread helper("test-nested");
  std::atomic<bool> release{false};
  bool refused = false;
  // The outer task holds the helper; a fork-join inside the caller's half must not hand over a
  // second task (it would overwrite the first), in release builds as well.
  fork_join(
      &helper,
      [&] {
        try {
          fork_join(&helper, [] {}, [] {});
        } catch (const std::logic_error&) {
          refused = true;
        }
        release = true;
      },
      [&] {
        while (!release) std::this_thread::yield();
      });
  EXPECT_TRUE(refused);
  int value = 0;
  fork_join(&helper, [] {}, [&] { value = 3; });
  EXPECT_EQ(value, 3);
}

TEST(HelperThread, AFastSeriesOfForkJoinsEachRunsBothHalves) {
  // Within a burst both sides poll instead of sleeping: every task is still run exactly once.
  HelperThread helper("test-burst");
  std::vector<int> counts(2, 0);
  for (int round = 0; round < 20000; ++round) fork_join(&helper, [&] { ++counts[0]; }, [&] { ++counts[1]; });
  EXPECT_EQ(counts, (std::vector<int>{20000, 20000}));
}

TEST(HelperThread, WithTheRealTimePollingEveryTaskRunsOnce) {
  // Gaps shorter than the polling (the helper never sleeps) and longer (it does), set while a
  // helper exists: each task still runs once, and the setting reads back.
  EXPECT_EQ(helper_spin(), HelperThread::kSpin);
  HelperThread helper("test-poll");
  set_other_cpus_idle(true);
  EXPECT_EQ(helper_spin(), HelperThread::kRealTimeSpin);
  std::vector<int> counts(2, 0);
  for (int round = 0; round < 100; ++round) {
    std::this_thread::sleep_for(round % 2 == 0 ? HelperThread::kRealTimeSpin / 4 : HelperThread::kRealTimeSpin * 2);
    fork_join(&helper, [&] { ++counts[0]; }, [&] { ++counts[1]; });
  }
  set_other_cpus_idle(false);
  EXPECT_EQ(counts, (std::vector<int>{100, 100}));
}

TEST(HelperThread, WokenOffTheCallersCpuItStillRunsEveryTaskOnce) {
  set_other_cpus_idle(true);
  std::vector<int> counts(2, 0);
  int elsewhere = 0;
  {
    HelperThread helper("test-steer");
    for (int round = 0; round < 200; ++round) {
      std::this_thread::sleep_for(helper_spin() * 3);  // the helper falls asleep: the steered wake-up
      int here_cpu = -1, helper_cpu = -1;
      fork_join(
          &helper,
          [&] {
            ++counts[0];
            here_cpu = sched_getcpu();
            busy_for(std::chrono::milliseconds(1));  // the helper wakes before the caller would take its task back
          },
          [&] {
            ++counts[1];
            helper_cpu = sched_getcpu();
          });
      elsewhere += here_cpu != helper_cpu;
    }
  }
  set_other_cpus_idle(false);
  EXPECT_EQ(counts, (std::vector<int>{200, 200}));
  cpu_set_t cpus;
  CPU_ZERO(&cpus);
  ASSERT_EQ(sched_getaffinity(0, sizeof cpus, &cpus), 0);
  // With two CPUs or more the helper ran on another CPU than the caller (not always: when the
  // others are busy, the caller lets it have its own).
  if (CPU_COUNT(&cpus) >= 2) {
    EXPECT_GT(elsewhere, 0);
  }
}

TEST(HelperThread, ForHalvesCoversTheRangeOnceWithOrWithoutAHelper) {
  HelperThread helper("test-halves");
  for (const std::size_t n : {0UL, 1UL, 2UL, 7UL, 1000UL}) {
    for (HelperThread* h : {&helper, static_cast<HelperThread*>(nullptr)}) {
      std::vector<int> visits(n, 0);
      for_halves(h, n, [&](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i) ++visits[i];
      });
      EXPECT_EQ(visits, std::vector<int>(n, 1)) << "n " << n << (h ? " with" : " without") << " a helper";
    }
  }
  // The first half here, the second as one task (on the helper, or taken back by the caller).
  std::vector<std::thread::id> by(10);
  for_halves(&helper, by.size(), [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) by[i] = std::this_thread::get_id();
  });
  for (std::size_t i = 0; i < by.size(); ++i) {
    EXPECT_EQ(by[i], i < 5 ? std::this_thread::get_id() : by[5]) << i;
  }
}

TEST(HelperThread, ShutsDownIdleOrWithATaskHandedOver) {
  { HelperThread idle("test-idle"); }
  std::atomic<bool> ran{false};
  auto task = [&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    ran = true;
  };
  {
    HelperThread busy("test-busy");
    busy.run(task);
  }  // the destructor waits for the task
  EXPECT_TRUE(ran);
}

}  // namespace
}  // namespace saloam::parallel
