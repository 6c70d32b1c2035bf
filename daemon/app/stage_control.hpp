#pragma once
// What every daemon-run stage thread shares: a heartbeat per loop iteration (the supervisor's
// progress check, progress_monitor.hpp), a finished flag (it ran to the end of its input), and
// the test-only stall of debug.stall_stage.

#include <atomic>
#include <cstdint>
#include <stop_token>
#include <string_view>
#include <thread>
#include <utility>

#include "daemon/logging/event_queue.hpp"

namespace saloam::app {

class StageControl {
 public:
  /// `stall_at_monotonic_ns` < 0: never stall (the normal case).
  explicit StageControl(std::string_view name, std::int64_t stall_at_monotonic_ns = -1)
      : name_(name), stall_at_ns_(stall_at_monotonic_ns) {}

  /// Once per loop iteration: beats, and parks the thread for good (until stop) when the
  /// injected stall is due.
  void beat(std::stop_token stop, logging::EventQueue& events);

  void set_finished() { finished_.store(true, std::memory_order_release); }
  bool finished() const { return finished_.load(std::memory_order_acquire); }
  std::uint64_t heartbeat() const { return heartbeat_.load(std::memory_order_relaxed); }
  std::string_view name() const { return name_; }

 private:
  std::string_view name_;
  std::int64_t stall_at_ns_;
  std::atomic<std::uint64_t> heartbeat_{0};
  std::atomic<bool> finished_{false};
};

/// A stage's thread: started with its loop, stopped (asked, then joined) by stop() or at
/// destruction.
class StageThread {
 public:
  StageThread() = default;
  ~StageThread() { stop(); }
  StageThread(const StageThread&) = delete;
  StageThread& operator=(const StageThread&) = delete;

  template <typename Loop>
  void start(Loop&& loop) {
    thread_ = std::jthread(std::forward<Loop>(loop));
  }
  void stop() {
    if (!thread_.joinable()) return;
    thread_.request_stop();
    thread_.join();
  }

 private:
  std::jthread thread_;
};

}  // namespace saloam::app
