#include "drivers/velodyne/scan_assembler.hpp"

#include <algorithm>
#include <utility>

namespace saloam::velodyne {

namespace {

constexpr std::int64_t kNsPerUs = 1000;
constexpr std::int64_t kNsPerMs = 1'000'000;
constexpr std::int64_t kHourUs = kMicrosecondsPerHour;
// Longest step across the top of the hour still taken as the roll-over, us: a minute of lost
// packets; 50 min after a corrupt stamp is not.
constexpr std::int64_t kMaxRollOverStepUs = 60'000'000;

}  // namespace

ScanAssembler::ScanAssembler(const ScanAssemblerConfig& config, Sink sink) : config_(config), sink_(std::move(sink)) {}

bool ScanAssembler::crosses_cut(std::uint16_t previous, std::uint16_t current) const {
  // Distances past the cut, in the direction of rotation. Crossing = the distance wraps
  // round by more than half a turn (small backwards jitter of the azimuth is not a crossing).
  const int turn = kAzimuthUnitsPerTurn;
  const int before = (previous - config_.cut_azimuth_cdeg + turn) % turn;
  const int after = (current - config_.cut_azimuth_cdeg + turn) % turn;
  return after < before && before - after > turn / 2;
}

void ScanAssembler::open(std::int64_t first_firing_ns, std::int64_t host_ns, bool starts_at_cut) {
  scan_ = Scan{};
  scan_.points.swap(spare_points_);
  scan_.points.clear();
  scan_.sequence = next_sequence_;
  scan_.device_stamp_ns = first_firing_ns;
  scan_.host_stamp_ns = host_ns;
  scan_.host_last_packet_ns = host_ns;
  scan_.points.reserve(std::max<std::size_t>(config_.reserve_points, last_scan_points_ + last_scan_points_ / 8));
  last_firing_ns_ = first_firing_ns;
  starts_at_cut_ = starts_at_cut;
  open_ = true;
}

void ScanAssembler::close(ScanCloseReason reason) {
  if (!open_) return;
  open_ = false;
  last_scan_points_ = scan_.points.size();
  const bool keep = starts_at_cut_ && (reason != ScanCloseReason::kEndOfStream || config_.emit_end_of_stream_scan);
  if (!keep && !config_.emit_partial_scans) {
    ++partial_scans_dropped_;
    recycle(std::move(scan_.points));  // the next scan fills it
    return;
  }
  scan_.close_reason = reason;
  scan_.duration_ns = static_cast<std::uint32_t>(last_firing_ns_ - scan_.device_stamp_ns);
  scan_.sequence = next_sequence_++;
  sink_(std::move(scan_));
}

void ScanAssembler::poll(std::int64_t host_now_ns) {
  if (open_ && have_host_ && host_now_ns - last_host_ns_ > config_.stall_timeout_ms * kNsPerMs) {
    close(ScanCloseReason::kStall);
    have_azimuth_ = false;
  }
}

void ScanAssembler::finish() { close(ScanCloseReason::kEndOfStream); }

void ScanAssembler::recycle(std::vector<LidarPoint>&& points) {
  if (points.capacity() > spare_points_.capacity()) spare_points_ = std::move(points);
}

void ScanAssembler::push(const DecodedPacket& packet, PacketCounters& counters) {
  poll(packet.host_stamp_ns);
  // The device counts microseconds within the hour: a larger stamp is corrupt, and taking it
  // would make the next good stamp look like the hour roll-over (every later time an hour off).
  if (packet.device_stamp_us >= kHourUs) {
    PacketCounters::bump(counters.time_jump);
    return;
  }

  // Unwrap the hourly roll-over; anything else that is not a small forward step is a jump.
  std::int64_t hours = hours_;
  bool jump = false;
  if (have_stamp_) {
    std::int64_t step_us = static_cast<std::int64_t>(packet.device_stamp_us) - last_stamp_us_;
    // The top of the hour only when the unwrapped step is short (lost packets at most): a long
    // one is a stamp that jumped ahead and came back, and the stream is still in this hour.
    if (step_us < -kHourUs / 2 && step_us + kHourUs <= kMaxRollOverStepUs) {
      ++hours;
      step_us += kHourUs;
    } else if (step_us > kHourUs / 2 && kHourUs - step_us <= kMaxRollOverStepUs) {
      // Back to just before the top of the hour: the roll-over just taken came from a corrupt
      // stamp. Undone, so that later times do not stay an hour ahead (a backwards jump).
      --hours;
      step_us -= kHourUs;
    }
    // The same device stamp again is a repeated datagram (a mirrored switch port, a replay
    // tool sending twice): its firings are in the scan already, and taking them again would
    // step the azimuth back across the cut. Drop it, count it, keep the scan.
    if (step_us == 0) {
      PacketCounters::bump(counters.time_jump);
      return;
    }
    jump = step_us < 0 || step_us > static_cast<std::int64_t>(config_.max_time_gap_ms) * 1000;
  }
  const std::int64_t origin_ns = (hours * kHourUs + packet.device_stamp_us) * kNsPerUs + packet.first_firing_offset_ns;
  last_host_ns_ = packet.host_stamp_ns;
  have_host_ = true;
  if (jump) {
    PacketCounters::bump(counters.time_jump);
    close(ScanCloseReason::kTimeJump);
    have_azimuth_ = false;
  }
  hours_ = hours;
  have_stamp_ = true;
  last_stamp_us_ = packet.device_stamp_us;

  bool counted = false;  // has this packet contributed a firing to the open scan?
  for (int f = 0; f < packet.firing_count; ++f) {
    const DecodedFiring& firing = packet.firings[static_cast<std::size_t>(f)];
    const std::int64_t firing_ns = origin_ns + firing.time_offset_ns;
    bool at_cut = false;
    if (have_azimuth_ && crosses_cut(last_azimuth_, firing.azimuth_cdeg)) {
      close(ScanCloseReason::kAzimuthCut);
      at_cut = true;
    }
    have_azimuth_ = true;
    last_azimuth_ = firing.azimuth_cdeg;
    if (open_ && firing_ns - scan_.device_stamp_ns > static_cast<std::int64_t>(config_.max_scan_duration_ms) * kNsPerMs) {
      close(ScanCloseReason::kStall);
    }
    if (!open_) {
      open(firing_ns, packet.host_stamp_ns, at_cut);
      counted = false;
    }
    if (!counted) {
      ++scan_.packet_count;
      counted = true;
    }
    scan_.host_last_packet_ns = packet.host_stamp_ns;
    // Stamps closer together than the firings they cover (saloam-kitti2pcap writes more
    // packets per revolution than the sensor fires) overlap the previous packet in time: the
    // points keep their device times, but none goes before the scan start (an unsigned offset
    // would wrap) and the scan's duration runs to its latest firing.
    last_firing_ns_ = std::max(last_firing_ns_, firing_ns);
    const auto packet_in_scan = static_cast<std::uint16_t>(scan_.packet_count - 1);
    const std::int64_t rebase_ns = origin_ns - scan_.device_stamp_ns;
    for (int i = 0; i < firing.point_count; ++i) {
      LidarPoint point = packet.points[static_cast<std::size_t>(firing.first_point + i)];
      point.time_offset_ns = static_cast<std::uint32_t>(std::max<std::int64_t>(0, rebase_ns + point.time_offset_ns));
      point.packet = packet_in_scan;
      scan_.points.push_back(point);
    }
  }
}

}  // namespace saloam::velodyne
