#pragma once
// What the daemon reports at 1 Hz and on change, and its binary datagram (version 1, 160
// bytes, little-endian, CRC-32 at the end; docs/pose-datagram.md).

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "core/pose/pose_estimate.hpp"

namespace saloam::udp_pose {

/// Pipeline stages that can drop data, in datagram order.
enum class Stage : std::uint8_t {
  kReceiver = 0,   ///< packets: socket/pcap errors, truncated or foreign packets
  kRing = 1,       ///< packets: ring buffer full (decoder behind)
  kLabels = 2,     ///< scans: labels missing or late
  kOdometry = 3,   ///< scans: odometry queue full or solve refused
  kMapping = 4,    ///< scans: mapping queue full (skipped)
  kPublisher = 5,  ///< poses: a CAN or UDP send failed
};
inline constexpr std::size_t kStageCount = 6;
std::string_view to_string(Stage stage);
std::string_view to_string(LabelSource source);

/// Filled by the daemon; every rate is over the last reporting period.
struct StatusReport {
  std::int64_t host_stamp_ns = 0;      ///< CLOCK_REALTIME when the report was made
  float packets_per_s = 0.0F;          ///< LiDAR packets received per second
  float scans_per_s = 0.0F;            ///< scans assembled per second
  float latency_p50_ms = 0.0F;         ///< last packet of a scan -> pose published, median, ms; NaN: none measured
  float latency_p99_ms = 0.0F;         ///< same, 99th percentile, ms; NaN: none measured
  std::array<std::uint64_t, kStageCount> drops{};  ///< cumulative drops per Stage
  std::uint64_t packets_total = 0;
  std::uint64_t scans_total = 0;
  std::uint64_t poses_total = 0;
  std::uint32_t pose_status = 0;       ///< PoseStatus bits of the last pose
  std::uint8_t degenerate_axes = 0;    ///< of the last pose: x, y, z, roll, pitch, yaw
  LabelSource label_source = LabelSource::kNone;
  bool sensor_present = false;         ///< packets seen within the sensor timeout (200 ms)
  bool can_open = false;               ///< the CAN socket is open
  std::uint64_t can_frames_sent = 0;
  std::uint64_t can_frames_dropped = 0;
  std::uint64_t udp_datagrams_sent = 0;
  std::uint64_t udp_datagrams_dropped = 0;
};

inline constexpr std::uint32_t kStatusMagic = 0x54534C53;  ///< bytes "SLST"
inline constexpr std::uint16_t kStatusVersion = 1;
inline constexpr std::size_t kStatusDatagramSize = 160;
using StatusDatagram = std::array<std::uint8_t, kStatusDatagramSize>;

struct StatusMessage {
  std::uint32_t sequence = 0;
  StatusReport report;
};

void encode_status(const StatusReport& report, std::uint32_t sequence, StatusDatagram& out);
std::optional<StatusMessage> decode_status(std::span<const std::uint8_t> datagram, std::string& error);

}  // namespace saloam::udp_pose
