#pragma once
// Replays the Velodyne data packets of a pcap or pcapng capture through libpcap.
//
// Per frame: libpcap reads it; parse_frame finds the IPv4/UDP datagram (anything else is
// counted not_udp); the BPF filter (UDP destination port, optional source address, optional
// extra expression), compiled for the capture's link type, decides whether it is ours (else
// foreign_source); the pacer holds it until it is due. Host stamp = capture time.

#include <array>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "drivers/source/frame_parser.hpp"
#include "drivers/source/ipv4.hpp"
#include "drivers/source/pacer.hpp"
#include "drivers/source/packet_source.hpp"
#include "drivers/velodyne/packet_counters.hpp"

typedef struct pcap pcap_t;

namespace saloam::source {

struct PcapSourceConfig {
  std::filesystem::path path{};                    ///< .pcap or .pcapng
  std::uint16_t destination_port = velodyne::kDefaultDataPort;  ///< UDP destination port; 0 = any
  std::optional<std::uint32_t> source_ipv4{};      ///< only datagrams from this sender (host order)
  std::string extra_filter{};                      ///< BPF expression ANDed to the above; empty = none
  ReplayRate rate = ReplayRate::max();             ///< pacing
  bool loop = false;                               ///< restart at the end (a new time base per pass)
};

/// What the source saw, frame by frame (PacketCounters has the summary).
struct PcapStats {
  std::uint64_t frames = 0;                               ///< frames read from the file, all passes
  std::uint64_t delivered = 0;                            ///< datagrams handed out
  std::uint64_t filtered = 0;                             ///< UDP datagrams the BPF filter rejected
  std::array<std::uint64_t, kFrameVerdictCount> by_verdict{};  ///< frames per FrameVerdict
  std::uint64_t passes = 0;                               ///< completed passes over the file
  std::uint64_t oversize = 0;                             ///< delivered payloads longer than kPacketBytes
  std::uint64_t ip_length_mismatch = 0;                   ///< UDP frames whose IPv4 total length overstated the frame
  /// Empty, or "frame N: libpcap's reason" for a file that cannot be read past frame N - 1
  /// (cut off in the middle of a record, or a corrupt record header): the capture ends there.
  std::string cut_short;
};

/// A datagram as found in the capture, valid until the next read.
struct CapturedDatagram {
  UdpDatagram datagram;
  std::int64_t stamp_ns = 0;  ///< capture time (+ loop offset), ns since the epoch
  std::uint64_t frame = 0;    ///< frame number in the file, 1-based
};

class PcapSource final : public PacketSource {
 public:
  /// Opens the file and compiles the filter. Throws SourceError naming the file (not a
  /// capture, unsupported link type with its DLT, bad filter expression). A record that
  /// cannot be read later ends the capture there, with the frame and the reason in
  /// stats().cut_short: the packets before it are delivered.
  PcapSource(PcapSourceConfig config, velodyne::PacketCounters& counters, Clock& clock = steady_clock());
  ~PcapSource() override;
  PcapSource(const PcapSource&) = delete;
  PcapSource& operator=(const PcapSource&) = delete;

  ReadResult read(velodyne::RawPacket& packet, std::chrono::milliseconds timeout) override;
  /// The same, without copying: the whole UDP payload, however long (saloam-replay).
  ReadResult read_datagram(CapturedDatagram& out, std::chrono::milliseconds timeout);
  std::string describe() const override;
  std::string cut_short() const override { return stats_.cut_short; }

  int link_type() const { return link_type_; }
  const std::string& filter_expression() const { return filter_expression_; }
  const PcapStats& stats() const { return stats_; }

 private:
  void open();
  void close();
  // Reads frames until one passes the filter; false at the end of the file, or where a frame
  // cannot be read (stats_.cut_short says why: libpcap cannot go on past it).
  bool next_datagram();
  // Loop mode: reopens the file; false when looping cannot continue.
  bool start_next_pass();

  PcapSourceConfig config_;
  velodyne::PacketCounters* counters_;
  Pacer pacer_;
  pcap_t* handle_ = nullptr;
  struct Filter;
  std::unique_ptr<Filter> filter_;
  int link_type_ = 0;
  std::string filter_expression_;
  PcapStats stats_;
  std::uint64_t frame_in_file_ = 0;
  std::uint64_t delivered_this_pass_ = 0;
  std::optional<CapturedDatagram> pending_;  // read, waiting to be due
  std::int64_t first_stamp_ns_ = 0;  // of this pass, before the loop offset
  std::int64_t last_stamp_ns_ = 0;
  std::int64_t loop_offset_ns_ = 0;  // keeps host stamps increasing across passes
  bool ended_ = false;
};

/// One line for tools and logs: "3001 frames: 2702 delivered, 299 filtered, 0 not UDP (...)".
std::string summarize(const PcapStats& stats);

/// Copies a datagram into a RawPacket (payload truncated to kPacketBytes, the rest zeroed).
void fill_raw_packet(velodyne::RawPacket& packet, const UdpDatagram& datagram, std::int64_t stamp_ns,
                     std::uint64_t index);

}  // namespace saloam::source
