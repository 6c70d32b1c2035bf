#pragma once
// A revolution of the sensor, assembled from packets.

#include <cstdint>
#include <string_view>
#include <utility>
#include <vector>

#include "core/scan/lidar_point.hpp"

namespace saloam {

/// Why the assembler closed a scan.
enum class ScanCloseReason : std::uint8_t {
  kAzimuthCut,   ///< a firing crossed the configured cut azimuth: a full revolution
  kStall,        ///< no packet for longer than the stall timeout
  kTimeJump,     ///< device time went backwards or jumped forwards
  kEndOfStream,  ///< the source ended (end of a pcap, shutdown)
};

std::string_view to_string(ScanCloseReason reason);

/// Points of one scan in decoder output order (packet, block, channel, return).
struct Scan {
  std::uint64_t sequence = 0;          ///< 0, 1, 2, ... since the assembler started
  std::int64_t device_stamp_ns = 0;    ///< device time of the first firing, hour roll-over unwrapped
  std::int64_t host_stamp_ns = 0;      ///< host receive time of the first packet (CLOCK_REALTIME)
  std::int64_t host_last_packet_ns = 0;  ///< host receive time of the last packet (latency origin)
  std::uint32_t duration_ns = 0;       ///< last firing time - first firing time
  std::uint32_t packet_count = 0;      ///< packets that contributed at least one firing
  ScanCloseReason close_reason = ScanCloseReason::kAzimuthCut;
  std::vector<LidarPoint> points;

  /// Exchanges everything, the points' buffers included (stages hand scans on by swapping, so
  /// that buffers go round instead of being allocated per scan).
  void swap(Scan& other) noexcept {
    using std::swap;
    swap(sequence, other.sequence);
    swap(device_stamp_ns, other.device_stamp_ns);
    swap(host_stamp_ns, other.host_stamp_ns);
    swap(host_last_packet_ns, other.host_last_packet_ns);
    swap(duration_ns, other.duration_ns);
    swap(packet_count, other.packet_count);
    swap(close_reason, other.close_reason);
    points.swap(other.points);
  }
  friend void swap(Scan& a, Scan& b) noexcept { a.swap(b); }
};

}  // namespace saloam
