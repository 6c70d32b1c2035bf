// PcapSource on pcapng files written block by block here (SHB, IDB with and without
// if_tsresol, EPB, an unknown block), in both byte orders. Labelled asan.

#include <gtest/gtest.h>

#include <pcap/pcap.h>

#include <optional>

#include "drivers/source/pcap_source.hpp"
#include "tests/source/source_fixtures.hpp"

namespace saloam::source {
namespace {

using test::Bytes;
using test::numbered_payload;
using test::ScratchDir;

class PcapngBuilder {
 public:
  explicit PcapngBuilder(bool big_endian) : big_endian_(big_endian) {}

  void section_header() {
    Bytes body;
    put32(body, 0x1A2B3C4D);  // byte-order magic
    put16(body, 1);
    put16(body, 0);
    put32(body, 0xFFFFFFFF);  // section length -1 (unknown), 64 bits
    put32(body, 0xFFFFFFFF);
    block(0x0A0D0D0A, body);
  }
  // `tsresol`: exponent of 10 for the time unit (6 = us, the default when absent; 9 = ns).
  void interface(std::uint16_t linktype, std::optional<std::uint8_t> tsresol) {
    Bytes body;
    put16(body, linktype);
    put16(body, 0);
    put32(body, 0);  // snaplen: no limit
    if (tsresol) {
      put16(body, 9);  // if_tsresol
      put16(body, 1);
      body.push_back(*tsresol);
      body.resize(body.size() + 3, 0);
      put32(body, 0);  // opt_endofopt
    }
    block(0x00000001, body);
  }
  void packet(std::uint64_t stamp_units, const Bytes& frame) {
    Bytes body;
    put32(body, 0);  // interface 0
    put32(body, static_cast<std::uint32_t>(stamp_units >> 32));
    put32(body, static_cast<std::uint32_t>(stamp_units));
    put32(body, static_cast<std::uint32_t>(frame.size()));
    put32(body, static_cast<std::uint32_t>(frame.size()));
    body.insert(body.end(), frame.begin(), frame.end());
    body.resize((body.size() + 3) / 4 * 4, 0);
    block(0x00000006, body);
  }
  // A block libpcap does not know must be skipped.
  void custom_block() { block(0x40000BAD, Bytes(8, 0x55)); }
  const Bytes& bytes() const { return bytes_; }

 private:
  void put16(Bytes& out, std::uint16_t v) const {
    if (big_endian_) {
      out.push_back(static_cast<std::uint8_t>(v >> 8));
      out.push_back(static_cast<std::uint8_t>(v));
    } else {
      out.push_back(static_cast<std::uint8_t>(v));
      out.push_back(static_cast<std::uint8_t>(v >> 8));
    }
  }
  void put32(Bytes& out, std::uint32_t v) const {
    if (big_endian_) {
      put16(out, static_cast<std::uint16_t>(v >> 16));
      put16(out, static_cast<std::uint16_t>(v));
    } else {
      put16(out, static_cast<std::uint16_t>(v));
      put16(out, static_cast<std::uint16_t>(v >> 16));
    }
  }
  // type, total length, body, total length again.
  void block(std::uint32_t type, const Bytes& body) {
    const auto total = static_cast<std::uint32_t>(12 + body.size());
    put32(bytes_, type);
    put32(bytes_, total);
    bytes_.insert(bytes_.end(), body.begin(), body.end());
    put32(bytes_, total);
  }
  bool big_endian_;
  Bytes bytes_;
};

Bytes data_frame(std::uint32_t seq) {
  // Ethernet + IPv4 + UDP to port 2368 carrying numbered_payload(seq).
  Bytes ip = test::ipv4_udp(1206);
  ip[20 + 2] = 2368 >> 8;
  ip[20 + 3] = 2368 & 0xFF;
  const auto payload = numbered_payload(seq);
  std::copy(payload.begin(), payload.end(), ip.begin() + 28);
  return test::ethernet(ip);
}

TEST(PcapSource, ReadsPcapngInBothByteOrdersAndResolutions) {
  ScratchDir dir;
  for (bool big_endian : {false, true}) {
    for (bool nanoseconds : {false, true}) {
      SCOPED_TRACE(std::string(big_endian ? "big" : "little") + "-endian, " + (nanoseconds ? "ns" : "us"));
      PcapngBuilder ng(big_endian);
      ng.section_header();
      ng.interface(1, nanoseconds ? std::optional<std::uint8_t>(9) : std::nullopt);
      const std::uint64_t unit_ns = nanoseconds ? 1 : 1000;
      const std::uint64_t base_units = 1'700'000'000'000'000'000ULL / unit_ns;
      for (std::uint32_t i = 0; i < 3; ++i) {
        if (i == 1) ng.custom_block();
        ng.packet(base_units + i * 552'001, data_frame(i));
      }
      const auto path = dir / "capture.pcapng";
      test::write_bytes(path, ng.bytes());
      velodyne::PacketCounters counters;
      PcapSource source({.path = path}, counters);
      EXPECT_EQ(source.link_type(), DLT_EN10MB);
      std::vector<velodyne::RawPacket> packets;
      velodyne::RawPacket packet;
      while (source.read(packet, std::chrono::milliseconds(100)) == ReadResult::kPacket) packets.push_back(packet);
      ASSERT_EQ(packets.size(), 3u);
      for (std::uint32_t i = 0; i < 3; ++i) {
        const auto expected = numbered_payload(i);
        EXPECT_TRUE(std::equal(expected.begin(), expected.end(), packets[i].payload.begin())) << i;
        EXPECT_EQ(packets[i].host_stamp_ns, static_cast<std::int64_t>((base_units + i * 552'001) * unit_ns)) << i;
      }
      EXPECT_EQ(counters.received.load(), 3u);
    }
  }
}

}  // namespace
}  // namespace saloam::source
