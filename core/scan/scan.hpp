#pragma once
// A revolution of the sensor, assembled from packets.

#include <cstdint>
#include <string_view>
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
};

/// A revolution in the units of LidarPoint::azimuth_cdeg.
inline constexpr std::uint32_t kFullTurnCdeg = 36000;

/// Azimuth of points[j] past the scan's first firing, 0.01 deg in [0, 36000): how far the head
/// had turned when it fired (the raw block azimuths, which grow along the decoder's order).
inline std::uint32_t azimuth_from_start_cdeg(const Scan& scan, std::size_t j) {
  return (scan.points[j].azimuth_cdeg + kFullTurnCdeg - scan.points.front().azimuth_cdeg) % kFullTurnCdeg;
}

}  // namespace saloam
