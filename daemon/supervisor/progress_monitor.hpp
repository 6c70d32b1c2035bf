#pragma once
// Decides, stage by stage, whether the daemon is making progress; the watchdog is pinged only
// while every stage is.
//
// Progress, precisely. A stage is stalled when, for longer than the stall timeout,
//  (a) its loop heartbeat did not advance (stages that run their own loop: every iteration
//      ends within a bounded wait, so a live loop beats at least every read/poll timeout even
//      when nothing arrives), or
//  (b) it had work pending (items handed to it minus items it finished or dropped > 0) and
//      finished none of it.
// An idle sensor therefore stalls nothing: the receiver's loop keeps beating on its read
// timeouts, and the later stages have no pending work. A thread stuck in a call, or a stage
// that stops consuming its queue, is a stall.

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace saloam::supervisor {

/// What one stage's counters say, sampled by the supervisor.
struct StageProbe {
  std::string_view name;
  bool has_loop = false;       ///< the stage runs a loop that beats (a)
  std::uint64_t heartbeat = 0; ///< loop iterations
  std::uint64_t accepted = 0;  ///< items handed to the stage
  std::uint64_t finished = 0;  ///< items it finished or dropped (<= accepted)
};

struct Stall {
  std::string stage;
  std::string reason;  ///< "loop stopped 1.6 s ago" / "3 items pending, none finished for 1.6 s"
};

class ProgressMonitor {
 public:
  explicit ProgressMonitor(std::int64_t stall_timeout_ns) : stall_timeout_ns_(stall_timeout_ns) {}

  /// Checks every stage (the same stages, in the same order, at every call). Returns the
  /// stalled ones; empty = healthy.
  const std::vector<Stall>& check(std::int64_t now_ns, std::span<const StageProbe> probes);
  bool healthy() const { return stalls_.empty(); }

 private:
  struct Track {
    std::uint64_t heartbeat = 0;
    std::uint64_t finished = 0;
    std::int64_t heartbeat_ns = 0;  ///< when the heartbeat last changed
    std::int64_t progress_ns = 0;   ///< when `finished` last changed, or the stage last had nothing pending
  };
  std::int64_t stall_timeout_ns_;
  std::vector<Track> tracks_;
  std::vector<Stall> stalls_;
};

}  // namespace saloam::supervisor
