#pragma once
// Threads off a scan's critical path (the receiver, the decoder, mapping) may wait for a core;
// the labeller and odometry, which the pose waits for, should not. A background thread runs
// as SCHED_BATCH, which the kernel never lets preempt a running thread when it wakes: on the
// 2-core vehicle computer the receiver's and decoder's 3 500 wake-ups a second then stop
// taking the labeller's and odometry's cores in the middle of a scan. They still get their
// share (a batch thread waits at most for a scheduler tick or an idle core), and nothing
// waits on each of their wake-ups: the receive stamps come from the kernel, the queues absorb
// the delay, and at a scan's end, when the decoder closes it, the pose's threads are idle.
//
// A process-wide switch (the daemon's process.batch_background_threads), off by default so
// that offline tools and tests keep the kernel's default for every thread.

#include <cstdint>

namespace saloam::parallel {

/// Set once, before the threads start.
void set_background_scheduling(bool enabled);
bool background_scheduling();

/// Called by a background thread on itself: SCHED_BATCH when the switch is on, else nothing.
/// Never blocks, never throws; a refusal (a seccomp filter, a container) is counted.
void enter_background();

struct BackgroundCounts {
  std::uint32_t batch = 0;    ///< threads that run as SCHED_BATCH
  std::uint32_t refused = 0;  ///< threads the kernel refused it to
  int last_errno = 0;         ///< why, for the last refusal
};
BackgroundCounts background_counts();

}  // namespace saloam::parallel
