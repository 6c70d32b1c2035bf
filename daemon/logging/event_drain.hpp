#pragma once
// Drains the hot threads' event queues into the logger (a non-hot thread: the supervisor),
// warnings rate-limited per event kind, and reports events lost to full queues.

#include <cstdint>
#include <string>
#include <vector>

#include "daemon/logging/event_queue.hpp"
#include "daemon/logging/rate_limiter.hpp"

namespace saloam::logging {

/// "first scan decoded: scan 0, 131072 points" etc.; the level is spdlog's.
struct FormattedEvent {
  int level = 0;  ///< spdlog::level::level_enum
  std::string text;
  bool rate_limited = false;  ///< warnings: subject to the rate limiter
};
FormattedEvent format_event(const Event& event, std::string_view thread);

class EventDrain {
 public:
  explicit EventDrain(std::int64_t warning_interval_ns) : limiter_(warning_interval_ns) {}
  void add(EventQueue& queue) { queues_.push_back(&queue); }

  /// Logs every queued event; returns how many were taken.
  std::size_t drain(std::int64_t now_ns);
  /// Events refused by full queues, all threads.
  std::uint64_t dropped() const;

 private:
  std::vector<EventQueue*> queues_;
  RateLimiter limiter_;
  std::uint64_t reported_dropped_ = 0;
};

}  // namespace saloam::logging
