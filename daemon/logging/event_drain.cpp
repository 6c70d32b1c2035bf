#include "daemon/logging/event_drain.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

namespace saloam::logging {

FormattedEvent format_event(const Event& e, std::string_view thread) {
  using spdlog::level::info;
  using spdlog::level::warn;
  using spdlog::level::err;
  const auto text = e.text_view();
  switch (e.code) {
    case EventCode::kFirstScan:
      return {info, fmt::format("{}: first scan decoded (scan {}, {} points)", thread, e.a, e.b), false};
    case EventCode::kScanClosedByStall:
      return {warn, fmt::format("{}: scan {} closed by a stall after {} packets (packets stopped)", thread, e.a, e.b),
              true};
    case EventCode::kTimeJump:
      return {warn, fmt::format("{}: device time jumped ({} jumps so far); the scan was closed", thread, e.a), true};
    case EventCode::kPartialScanDropped:
      return {info, fmt::format("{}: partial scan dropped ({} so far)", thread, e.a), true};
    case EventCode::kScanQueueFull:
      return {warn, fmt::format("{}: scan queue full, scan dropped ({} so far): the labeller is behind", thread, e.a),
              true};
    case EventCode::kPipelineFull:
      return {warn, fmt::format("{}: odometry queue full, scan dropped ({} so far): odometry is behind", thread, e.a),
              true};
    case EventCode::kLabelError:
      return {warn, fmt::format("{}: scan {} has no labels, using geometric features: {}", thread, e.a, text), true};
    case EventCode::kSourceEnded:
      return {info, fmt::format("{}: end of the capture after {} packets", thread, e.a), false};
    case EventCode::kSourceCutShort:
      return {warn,
              fmt::format("{}: end of the capture after {} packets: it is cut short at {} (nothing after it can be "
                          "read; the packets before it are processed)",
                          thread, e.a, text),
              false};
    case EventCode::kSourceError:
      return {err, fmt::format("{}: packet source failed: {}", thread, text), false};
    case EventCode::kStallInjected:
      return {warn, fmt::format("{}: debug.stall_stage: stalling the {} stage now (fault injection)", thread, text),
              false};
    case EventCode::kCanOpenFailed:
      return {warn, fmt::format("{}: {} ({} failed opens so far; tried again every can.reopen_interval_ms)", thread,
                                text, e.a),
              true};
    case EventCode::kCount:
      break;
  }
  return {err, fmt::format("{}: unknown event {}", thread, static_cast<int>(e.code)), false};
}

std::size_t EventDrain::drain(std::int64_t now_ns) {
  std::size_t taken = 0;
  Event event;
  for (EventQueue* queue : queues_) {
    while (queue->pop(event)) {
      ++taken;
      const FormattedEvent f = format_event(event, queue->thread());
      std::string suffix;
      if (f.rate_limited) {
        const auto admitted = limiter_.admit(fmt::format("{}/{}", queue->thread(), static_cast<int>(event.code)), now_ns);
        if (!admitted) continue;
        suffix = suppressed_suffix(*admitted);
      }
      spdlog::log(static_cast<spdlog::level::level_enum>(f.level), "{}{}", f.text, suffix);
    }
  }
  const std::uint64_t lost = dropped();
  if (lost > reported_dropped_) {
    spdlog::warn("{} events were lost: an event queue was full (logging.event_ring)", lost - reported_dropped_);
    reported_dropped_ = lost;
  }
  return taken;
}

std::uint64_t EventDrain::dropped() const {
  std::uint64_t total = 0;
  for (const EventQueue* queue : queues_) total += queue->dropped();
  return total;
}

}  // namespace saloam::logging
