#pragma once
// What hot threads (receiver, decoder, labeller, publisher) do instead of logging: they push a
// small fixed-size record into their own SPSC ring and move on. A full ring refuses the event
// (counted); a non-hot thread drains the rings and logs (EventDrain). No allocation, no lock,
// no system call on the hot side.

#include <array>
#include <cstdint>
#include <string_view>

#include "core/ring/spsc_ring.hpp"

namespace saloam::logging {

/// Every event a hot thread reports; event_drain.cpp has the level and text of each.
enum class EventCode : std::uint16_t {
  kFirstScan,          ///< a: scan sequence, b: points
  kScanClosedByStall,  ///< a: scan sequence, b: packets
  kTimeJump,           ///< a: time jumps so far
  kPartialScanDropped, ///< a: partial scans dropped so far
  kScanQueueFull,      ///< a: scans dropped so far (labeller behind)
  kPipelineFull,       ///< a: scans dropped so far (odometry behind)
  kLabelError,         ///< a: scan sequence; text: what the label source said
  kSourceEnded,        ///< a: packets delivered
  kSourceCutShort,     ///< the capture ends in a record that cannot be read; a: packets delivered, text: frame and reason
  kSourceError,        ///< text: the source's message
  kStallInjected,      ///< text: the stage (debug.stall_stage)
  kCanOpenFailed,      ///< a: failed opens so far; text: why the last one failed
  kCount
};

struct Event {
  std::int64_t stamp_ns = 0;  ///< CLOCK_REALTIME when it happened
  EventCode code = EventCode::kFirstScan;
  std::int64_t a = 0;
  std::int64_t b = 0;
  std::array<char, 120> text{};  ///< NUL-terminated, truncated

  void set_text(std::string_view message);
  std::string_view text_view() const;
};

/// One hot thread's events. push: that thread only; pop: the draining thread only.
class EventQueue {
 public:
  /// `capacity`: a power of two. `thread` names the producer in the log.
  EventQueue(std::size_t capacity, std::string_view thread);

  /// Never blocks; false (and counted in dropped()) when the queue is full.
  bool push(EventCode code, std::int64_t a = 0, std::int64_t b = 0, std::string_view text = {});
  bool pop(Event& out) { return ring_.try_pop(out); }
  std::uint64_t dropped() const { return ring_.counters().dropped_newest; }
  std::string_view thread() const { return thread_; }

 private:
  ring::SpscRing<Event> ring_;
  std::string_view thread_;
};

}  // namespace saloam::logging
