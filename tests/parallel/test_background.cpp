// Background scheduling: off, a thread keeps the kernel's default policy; on, it runs as
// SCHED_BATCH (which any unprivileged thread may choose), counted; a background helper thread
// switches itself too.

#include <gtest/gtest.h>

#include <pthread.h>
#include <sched.h>

#include <atomic>
#include <thread>

#include "core/parallel/background.hpp"
#include "core/parallel/helper_thread.hpp"

namespace saloam::parallel {
namespace {

int policy_of_this_thread() {
  int policy = -1;
  sched_param param{};
  pthread_getschedparam(pthread_self(), &policy, &param);
  return policy;
}

// The policy of a new thread that enters the background.
int policy_of_a_background_thread() {
  int policy = -1;
  std::thread([&] {
    enter_background();
    policy = policy_of_this_thread();
  }).join();
  return policy;
}

// One test: the switch is process-wide, and its effect is seen on threads started after it.
TEST(Background, OffKeepsTheDefaultOnSwitchesToBatch) {
  ASSERT_FALSE(background_scheduling()) << "off by default (offline tools and tests)";
  EXPECT_EQ(policy_of_a_background_thread(), SCHED_OTHER);
  EXPECT_EQ(background_counts().batch, 0U);

  set_background_scheduling(true);
  EXPECT_EQ(policy_of_a_background_thread(), SCHED_BATCH);
  EXPECT_EQ(background_counts().batch, 1U);
  EXPECT_EQ(background_counts().refused, 0U);

  HelperThread background_helper("test-bg", true), helper("test-fg");
  // The policy of each helper's own thread: the caller's half lasts until the helper has taken
  // its half (else the caller would take it back and run it at its own policy).
  const auto policy_on = [](HelperThread& on) {
    int policy = -1;
    std::atomic<bool> taken{false};
    fork_join(
        &on, [&] { while (!taken) std::this_thread::yield(); },
        [&] {
          policy = policy_of_this_thread();
          taken = true;
        });
    return policy;
  };
  EXPECT_EQ(policy_on(background_helper), SCHED_BATCH);
  EXPECT_EQ(policy_on(helper), SCHED_OTHER);
  EXPECT_EQ(policy_of_this_thread(), SCHED_OTHER) << "only the threads that enter the background";
  set_background_scheduling(false);
}

}  // namespace
}  // namespace saloam::parallel
