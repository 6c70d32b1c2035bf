#include "core/parallel/background.hpp"

#include <pthread.h>
#include <sched.h>

#include <atomic>

namespace saloam::parallel {
namespace {

std::atomic<bool> enabled{false};
std::atomic<std::uint32_t> batch{0};
std::atomic<std::uint32_t> refused{0};
std::atomic<int> last_errno{0};

}  // namespace

void set_background_scheduling(bool on) { enabled.store(on, std::memory_order_relaxed); }
bool background_scheduling() { return enabled.load(std::memory_order_relaxed); }

void enter_background() {
  if (!background_scheduling()) return;
  const sched_param param{};  // SCHED_BATCH has priority 0 only
  const int error = pthread_setschedparam(pthread_self(), SCHED_BATCH, &param);
  if (error == 0) {
    batch.fetch_add(1, std::memory_order_relaxed);
  } else {
    last_errno.store(error, std::memory_order_relaxed);
    refused.fetch_add(1, std::memory_order_relaxed);
  }
}

BackgroundCounts background_counts() {
  return {batch.load(std::memory_order_relaxed), refused.load(std::memory_order_relaxed),
          last_errno.load(std::memory_order_relaxed)};
}

}  // namespace saloam::parallel
