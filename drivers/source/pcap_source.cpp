#include "drivers/source/pcap_source.hpp"

#include <pcap/pcap.h>

#include <algorithm>
#include <cstring>

#include <fmt/format.h>

namespace saloam::source {

struct PcapSource::Filter {
  bpf_program program{};
  ~Filter() { pcap_freecode(&program); }
};

namespace {

std::string base_filter(const PcapSourceConfig& config) {
  std::string expression = config.destination_port != 0 ? fmt::format("udp dst port {}", config.destination_port) : "udp";
  if (config.source_ipv4) expression += fmt::format(" and src host {}", format_ipv4(*config.source_ipv4));
  if (!config.extra_filter.empty()) expression += fmt::format(" and ({})", config.extra_filter);
  return expression;
}

// On Ethernet the same test behind zero, one or two VLAN tags: libpcap's `vlan` keyword
// shifts the offsets of everything after it, so each deeper level nests inside the previous.
std::string filter_for_link(const std::string& base, int link_type) {
  if (link_type != DLT_EN10MB) return base;
  return fmt::format("({0}) or (vlan and (({0}) or (vlan and ({0}))))", base);
}

}  // namespace

std::string summarize(const PcapStats& stats) {
  const std::uint64_t udp = stats.by_verdict[static_cast<std::size_t>(FrameVerdict::kUdp)];
  std::string out = fmt::format("{} frames: {} delivered, {} filtered out, {} not IPv4/UDP", stats.frames,
                                stats.delivered, stats.filtered, stats.frames - udp);
  std::string reasons;
  for (std::size_t i = 0; i < kFrameVerdictCount; ++i) {
    const auto verdict = static_cast<FrameVerdict>(i);
    if (verdict == FrameVerdict::kUdp || stats.by_verdict[i] == 0) continue;
    reasons += fmt::format("{}{} {}", reasons.empty() ? "" : ", ", stats.by_verdict[i], to_string(verdict));
  }
  if (!reasons.empty()) out += " (" + reasons + ")";
  if (stats.oversize != 0) out += fmt::format(", {} oversize", stats.oversize);
  if (stats.ip_length_mismatch != 0) out += fmt::format(", {} with an overstated IPv4 length", stats.ip_length_mismatch);
  if (stats.passes > 1) out += fmt::format(", {} passes", stats.passes);
  if (!stats.cut_short.empty()) out += fmt::format("; cut short at {}", stats.cut_short);
  return out;
}

void fill_raw_packet(velodyne::RawPacket& packet, const UdpDatagram& datagram, std::int64_t stamp_ns,
                     std::uint64_t index) {
  const std::size_t n = std::min(datagram.payload.size(), velodyne::kPacketBytes);
  std::memcpy(packet.payload.data(), datagram.payload.data(), n);
  if (n < velodyne::kPacketBytes) std::memset(packet.payload.data() + n, 0, velodyne::kPacketBytes - n);
  packet.size = static_cast<std::uint32_t>(datagram.payload.size());
  packet.host_stamp_ns = stamp_ns;
  packet.index = index;
  packet.source_ipv4 = datagram.source_ipv4;
  packet.source_port = datagram.source_port;
}

PcapSource::PcapSource(PcapSourceConfig config, velodyne::PacketCounters& counters, Clock& clock)
    : config_(std::move(config)), counters_(&counters), pacer_(config_.rate, clock) {
  open();
  if (!is_supported_link_type(link_type_)) {
    const std::string name = link_type_name(link_type_);
    close();
    throw SourceError(fmt::format("{}: link type {} (DLT {}) is not supported; supported: {}", config_.path.string(),
                                  name, link_type_, supported_link_types()));
  }
  filter_expression_ = filter_for_link(base_filter(config_), link_type_);
  filter_ = std::make_unique<Filter>();
  if (pcap_compile(handle_, &filter_->program, filter_expression_.c_str(), 1, PCAP_NETMASK_UNKNOWN) != 0) {
    const std::string reason = pcap_geterr(handle_);
    filter_.reset();
    close();
    throw SourceError(fmt::format("{}: BPF filter '{}' does not compile for link type {}: {}", config_.path.string(),
                                  filter_expression_, link_type_name(link_type_), reason));
  }
}

PcapSource::~PcapSource() {
  filter_.reset();
  close();
}

void PcapSource::open() {
  char error[PCAP_ERRBUF_SIZE] = {};
  handle_ = pcap_open_offline_with_tstamp_precision(config_.path.c_str(), PCAP_TSTAMP_PRECISION_NANO, error);
  if (handle_ == nullptr) {
    throw SourceError(fmt::format("{}: cannot read as pcap/pcapng: {}", config_.path.string(), error));
  }
  link_type_ = pcap_datalink(handle_);
  frame_in_file_ = 0;
  delivered_this_pass_ = 0;
}

void PcapSource::close() {
  if (handle_ != nullptr) pcap_close(handle_);
  handle_ = nullptr;
}

std::string PcapSource::describe() const { return "pcap " + config_.path.string(); }

bool PcapSource::next_datagram() {
  for (;;) {
    pcap_pkthdr* header = nullptr;
    const u_char* data = nullptr;
    const int rc = pcap_next_ex(handle_, &header, &data);
    if (rc == PCAP_ERROR_BREAK) return false;  // end of file
    if (rc != 1) {
      // Typically a capture cut off while it was written (the last record is short). libpcap
      // cannot resynchronise after a bad record, so the capture ends here; what came before
      // it stands.
      stats_.cut_short = fmt::format("frame {}: {}", frame_in_file_ + 1, pcap_geterr(handle_));
      return false;
    }
    ++frame_in_file_;
    ++stats_.frames;
    velodyne::PacketCounters::bump(counters_->received);
    const ParsedFrame parsed = parse_frame(link_type_, {data, header->caplen});
    ++stats_.by_verdict[static_cast<std::size_t>(parsed.verdict)];
    if (parsed.verdict != FrameVerdict::kUdp) {
      velodyne::PacketCounters::bump(counters_->not_udp);
      continue;
    }
    if (parsed.datagram.ip_length_mismatch) ++stats_.ip_length_mismatch;
    if (pcap_offline_filter(&filter_->program, header, data) == 0) {
      ++stats_.filtered;
      velodyne::PacketCounters::bump(counters_->foreign_source);
      continue;
    }
    // Nanosecond precision was requested: libpcap scales microsecond files up.
    const std::int64_t capture_ns = std::int64_t{header->ts.tv_sec} * 1'000'000'000 + header->ts.tv_usec;
    pending_ = CapturedDatagram{parsed.datagram, capture_ns, frame_in_file_};
    return true;
  }
}

bool PcapSource::start_next_pass() {
  ++stats_.passes;
  if (!config_.loop || delivered_this_pass_ == 0) return false;
  // The next pass continues the host stamps after this one, one mean packet gap later.
  const std::int64_t span_ns = last_stamp_ns_ - first_stamp_ns_;
  const std::int64_t gap_ns =
      delivered_this_pass_ > 1 ? span_ns / static_cast<std::int64_t>(delivered_this_pass_ - 1) : 1'000'000;
  loop_offset_ns_ += span_ns + std::max<std::int64_t>(gap_ns, 1);
  close();
  open();
  pacer_.restart();
  return true;
}

ReadResult PcapSource::read_datagram(CapturedDatagram& out, std::chrono::milliseconds timeout) {
  if (ended_) return ReadResult::kEnd;
  if (!pending_) {
    while (!next_datagram()) {
      if (!start_next_pass()) {
        ended_ = true;
        close();
        return ReadResult::kEnd;
      }
    }
  }
  if (!pacer_.wait(pending_->stamp_ns, bounded_timeout(timeout))) return ReadResult::kNoData;
  out = *pending_;
  pending_.reset();
  if (delivered_this_pass_ == 0) first_stamp_ns_ = out.stamp_ns;
  last_stamp_ns_ = out.stamp_ns;
  out.stamp_ns += loop_offset_ns_;
  ++delivered_this_pass_;
  ++stats_.delivered;
  if (out.datagram.payload.size() > velodyne::kPacketBytes) ++stats_.oversize;
  return ReadResult::kPacket;
}

ReadResult PcapSource::read(velodyne::RawPacket& packet, std::chrono::milliseconds timeout) {
  CapturedDatagram captured;
  const ReadResult result = read_datagram(captured, timeout);
  if (result == ReadResult::kPacket) fill_raw_packet(packet, captured.datagram, captured.stamp_ns, captured.frame);
  return result;
}

}  // namespace saloam::source
