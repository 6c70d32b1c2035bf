#include "daemon/status/status_tracker.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/pose/pose_estimate.hpp"

namespace saloam::status {

udp_pose::StatusReport StatusTracker::report(const StatusSample& s, bool periodic) {
  udp_pose::StatusReport r;
  r.host_stamp_ns = s.host_stamp_ns;
  // No pose's latency in the window (none published, or a lossless replay, which does not
  // measure it): NaN, not a latency of 0.
  r.latency_p50_ms = r.latency_p99_ms = std::numeric_limits<float>::quiet_NaN();
  const StatusSample* base = windows_ > 0 ? &window_[0] : nullptr;
  if (base != nullptr && s.monotonic_ns - base->monotonic_ns < period_ns_ / 2 && windows_ > 1) base = &window_[1];
  if (base != nullptr && s.monotonic_ns > base->monotonic_ns) {
    const double period_s = static_cast<double>(s.monotonic_ns - base->monotonic_ns) * 1e-9;
    r.packets_per_s = static_cast<float>(static_cast<double>(s.packets_total - base->packets_total) / period_s);
    r.scans_per_s = static_cast<float>(static_cast<double>(s.scans_total - base->scans_total) / period_s);
    const LatencySnapshot period = s.latency.since(base->latency);
    if (period.total() > 0) {
      r.latency_p50_ms = static_cast<float>(period.quantile_us(0.50) * 1e-3);
      r.latency_p99_ms = static_cast<float>(period.quantile_us(0.99) * 1e-3);
    }
  }
  r.drops = s.drops;
  r.packets_total = s.packets_total;
  r.scans_total = s.scans_total;
  r.poses_total = s.poses_total;
  r.pose_status = s.pose_status;
  r.degenerate_axes = s.degenerate_axes;
  r.label_source = s.label_source;
  r.sensor_present = s.sensor_present;
  r.can_open = s.can_open;
  r.can_frames_sent = s.can_frames_sent;
  r.can_frames_dropped = s.can_frames_dropped;
  r.udp_datagrams_sent = s.udp_datagrams_sent;
  r.udp_datagrams_dropped = s.udp_datagrams_dropped;
  if (periodic || windows_ == 0) {
    window_[1] = window_[0];
    window_[0] = s;
    windows_ = std::min(windows_ + 1, 2);
  }
  last_ = s;
  have_last_ = true;
  return r;
}

bool StatusTracker::changed(const StatusSample& s) const {
  if (!have_last_) return true;
  const StatusSample& p = last_;
  if (s.sensor_present != p.sensor_present || s.label_source != p.label_source || s.pose_status != p.pose_status ||
      s.degenerate_axes != p.degenerate_axes || s.can_open != p.can_open)
    return true;
  // A stage that starts dropping (not one that keeps dropping: that is in the periodic report).
  for (std::size_t i = 0; i < s.drops.size(); ++i) {
    if (s.drops[i] != p.drops[i] && p.drops[i] == 0) return true;
  }
  return false;
}

namespace {

std::string milliseconds(float ms) { return std::isnan(ms) ? "n/a" : fmt::format("{:.1f} ms", ms); }

}  // namespace

std::string describe(const udp_pose::StatusReport& r) {
  std::string drops;
  for (std::size_t i = 0; i < r.drops.size(); ++i) {
    if (r.drops[i] == 0) continue;
    drops += fmt::format("{}{} {}", drops.empty() ? "" : ", ", udp_pose::to_string(static_cast<udp_pose::Stage>(i)),
                         r.drops[i]);
  }
  return fmt::format(
      "sensor {}, {:.0f} pkt/s, {:.1f} scans/s, latency p50 {} p99 {}, poses {}, pose status 0x{:02x}, "
      "degenerate axes 0x{:02x}, labels {}, CAN {} ({} sent, {} dropped), UDP {} sent, {} dropped, drops: {}",
      r.sensor_present ? "present" : "LOST", r.packets_per_s, r.scans_per_s, milliseconds(r.latency_p50_ms),
      milliseconds(r.latency_p99_ms),
      r.poses_total, r.pose_status, r.degenerate_axes, udp_pose::to_string(r.label_source),
      r.can_open ? "open" : "closed", r.can_frames_sent, r.can_frames_dropped, r.udp_datagrams_sent,
      r.udp_datagrams_dropped, drops.empty() ? "none" : drops);
}

std::string short_status(const udp_pose::StatusReport& r) {
  if (!r.sensor_present) return fmt::format("sensor lost; {} poses published", r.poses_total);
  return fmt::format("{:.1f} scans/s, latency p99 {}, {} poses{}", r.scans_per_s, milliseconds(r.latency_p99_ms),
                     r.poses_total, (r.pose_status & kPoseValid) ? "" : " (no valid pose)");
}

}  // namespace saloam::status
