#pragma once
// Turns cumulative counters, sampled by the supervisor, into the status report: rates and
// latency percentiles over the last period, cumulative drops per stage, and whether anything
// that deserves an immediate report changed (sensor presence, label source, pose status bits,
// degenerate axes, a stage starting to drop).

#include <array>
#include <cstdint>
#include <string>

#include "daemon/status/latency_histogram.hpp"
#include "drivers/udp_pose/status_report.hpp"

namespace saloam::status {

/// Cumulative values at one instant (what the stages' counters say).
struct StatusSample {
  std::int64_t host_stamp_ns = 0;  ///< CLOCK_REALTIME
  std::int64_t monotonic_ns = 0;   ///< for rates
  std::uint64_t packets_total = 0;
  std::uint64_t scans_total = 0;
  std::uint64_t poses_total = 0;
  std::array<std::uint64_t, udp_pose::kStageCount> drops{};
  std::uint32_t pose_status = 0;
  std::uint8_t degenerate_axes = 0;
  LabelSource label_source = LabelSource::kNone;
  bool sensor_present = false;
  bool can_open = false;
  std::uint64_t can_frames_sent = 0;
  std::uint64_t can_frames_dropped = 0;
  std::uint64_t udp_datagrams_sent = 0;
  std::uint64_t udp_datagrams_dropped = 0;
  LatencySnapshot latency;  ///< scan's last packet -> pose published, cumulative
};

/// Rates and percentiles are over a window of 0.5 to 1.5 periods ending at the sample: from
/// the last periodic report, or the one before it when the last is too recent (a report on
/// change just after a periodic one), so that no rate comes from a few milliseconds.
class StatusTracker {
 public:
  explicit StatusTracker(std::int64_t period_ns) : period_ns_(period_ns) {}

  /// The report at `sample`; `periodic`: this is the report of the regular period (it starts
  /// a new window), not one made because something changed.
  udp_pose::StatusReport report(const StatusSample& sample, bool periodic);
  /// True if `sample` differs from the last report in something worth reporting at once.
  bool changed(const StatusSample& sample) const;

 private:
  std::int64_t period_ns_;
  int windows_ = 0;           // periodic samples held: 0, 1 or 2
  StatusSample window_[2];    // [0] the last periodic sample, [1] the one before
  bool have_last_ = false;
  StatusSample last_;         // the last reported sample (for changed())
};

/// One log line: "sensor present, 3472 pkt/s, 10.0 scans/s, latency p50 8.1 ms p99 12.3 ms, ...".
std::string describe(const udp_pose::StatusReport& report);
/// The systemd STATUS= text (short).
std::string short_status(const udp_pose::StatusReport& report);

}  // namespace saloam::status
