#pragma once
// Decoded packets -> Scans (core/scan/scan.hpp), one per revolution.
//
// A scan is cut per firing: the first firing whose azimuth passes the cut azimuth starts the
// next scan, so the packet that crosses it is split (no point lost or duplicated). A scan is
// also closed when no packet arrives for the stall timeout (host time; poll() notices it
// without a packet), when the device time jumps (backwards, or forwards by more than the gap
// limit; counted in PacketCounters::time_jump), when it grows longer than any revolution can
// (the head stopped while packets continue: closed as a stall), and by finish(). A packet with
// the same device stamp as the last one (a duplicated datagram), or whose stamp is not within
// the hour (corrupt), is dropped and counted in time_jump; the open scan stays open. Stamps
// that advance by less than a packet lasts are kept (no offset goes before the scan start).
//
// Device time: microseconds since the top of the hour, unwrapped across the hourly roll-over
// (3.6e9 us), in ns since the top of the hour the stream started. Point time_offset_ns counts
// from the scan's first firing (Scan::device_stamp_ns).

#include <cstdint>
#include <functional>

#include "core/scan/scan.hpp"
#include "drivers/velodyne/decoder.hpp"
#include "drivers/velodyne/packet_counters.hpp"

namespace saloam::velodyne {

struct ScanAssemblerConfig {
  /// Azimuth where scans start, 0.01 deg (0 = straight ahead, 9000 = right). 18000 puts the
  /// seam behind the vehicle, where the roof-mounted sensor sees its own body, so that nothing
  /// ahead is ever split across two scans 100 ms apart (KITTI scans start behind as well).
  std::uint16_t cut_azimuth_cdeg = 18000;
  /// Close the open scan after this long without a packet (host time), ms. 300 ms is three
  /// revolutions at 10 Hz: longer than any scheduling hiccup, short enough for odometry.
  std::uint32_t stall_timeout_ms = 300;
  /// Device time may advance at most this much between packets, ms (a 64E packet spans 0.29 ms;
  /// 50 ms is half a revolution of lost packets). Larger steps, and any backwards step other
  /// than the hourly roll-over, are time jumps.
  std::uint32_t max_time_gap_ms = 50;
  /// A scan longer than this (device time) is closed as a stall, ms: the head is not turning.
  std::uint32_t max_scan_duration_ms = 1000;
  /// Emit partial scans: those that did not begin at a cut (the stream's first scan, the first
  /// after a stall or a time jump). Downstream stages expect whole revolutions, hence off.
  bool emit_partial_scans = false;
  /// Emit the scan finish() closes, which ends with the data short of the cut (a partial scan
  /// too) when it began at a cut. On by default: kitti2pcap and the simulator need a
  /// recording's last packets; saloam-decode turns it off unless --partial.
  bool emit_end_of_stream_scan = true;
  /// Points reserved when a scan opens, at least (one allocation per scan, none per packet);
  /// later scans reserve 1/8 more than the previous one had, so dual-return scans (~220 k
  /// points) stop reallocating after the first.
  std::uint32_t reserve_points = 140000;
};

class ScanAssembler {
 public:
  using Sink = std::function<void(Scan&&)>;

  ScanAssembler(const ScanAssemblerConfig& config, Sink sink);

  /// Adds an accepted packet. May emit scans (before, and because of, this packet).
  void push(const DecodedPacket& packet, PacketCounters& counters);
  /// Closes the open scan if no packet came for the stall timeout before `host_now_ns`.
  void poll(std::int64_t host_now_ns);
  /// Closes the open scan (end of stream / shutdown).
  void finish();
  /// Hands back the points buffer of a scan the consumer is done with: the next scan fills it
  /// (cleared, capacity kept) instead of a fresh allocation, whose ~5 MB of untouched pages
  /// would otherwise be faulted in point by point on the packet thread.
  void recycle(std::vector<LidarPoint>&& points);
  /// The scan being assembled (its points so far), or nullptr between scans.
  const Scan* open_scan() const { return open_ ? &scan_ : nullptr; }
  /// A recycled buffer waits for the next scan.
  bool has_spare() const { return spare_points_.capacity() > 0; }

  std::uint64_t scans_emitted() const { return next_sequence_; }
  std::uint64_t partial_scans_dropped() const { return partial_scans_dropped_; }

 private:
  void open(std::int64_t first_firing_ns, std::int64_t host_ns, bool starts_at_cut);
  void close(ScanCloseReason reason);
  bool crosses_cut(std::uint16_t previous, std::uint16_t current) const;

  ScanAssemblerConfig config_;
  Sink sink_;
  Scan scan_;
  std::vector<LidarPoint> spare_points_;  // a consumer's old buffer, for the next scan
  bool open_ = false;
  bool starts_at_cut_ = false;
  std::int64_t last_firing_ns_ = 0;
  std::int64_t last_host_ns_ = 0;
  bool have_host_ = false;
  bool have_stamp_ = false;
  std::uint32_t last_stamp_us_ = 0;
  std::int64_t hours_ = 0;  // hourly roll-overs since the stream started
  bool have_azimuth_ = false;
  std::uint16_t last_azimuth_ = 0;
  std::size_t last_scan_points_ = 0;
  std::uint64_t next_sequence_ = 0;
  std::uint64_t partial_scans_dropped_ = 0;
};

}  // namespace saloam::velodyne
