#include "daemon/app/stage_control.hpp"

#include <chrono>
#include <thread>

#include "daemon/app/clock.hpp"

namespace saloam::app {

void StageControl::beat(std::stop_token stop, logging::EventQueue& events) {
  heartbeat_.store(heartbeat_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
  if (stall_at_ns_ < 0 || monotonic_ns() < stall_at_ns_) return;
  events.push(logging::EventCode::kStallInjected, 0, 0, name_);
  // No heartbeat and no work from now on; still stoppable, so SIGTERM works as usual.
  while (!stop.stop_requested()) std::this_thread::sleep_for(std::chrono::milliseconds(10));
}

}  // namespace saloam::app
