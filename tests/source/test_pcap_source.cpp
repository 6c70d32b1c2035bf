// PcapSource on captures generated here: every link type, VLAN tags, pcapng, BPF filters,
// mixed traffic with every frame counted, loop, and bad input (labelled asan).

#include <gtest/gtest.h>

#include <pcap/pcap.h>

#include <random>

#include "drivers/source/pcap_source.hpp"
#include "drivers/source/pcap_writer.hpp"
#include "tests/source/source_fixtures.hpp"

namespace saloam::source {
namespace {

using test::Bytes;
using test::numbered_payload;
using test::ScratchDir;

const UdpEndpoint kSensor{0xC0A801C9, 2368};  // 192.168.1.201
const UdpEndpoint kOther{0xC0A801CA, 2368};   // 192.168.1.202
const UdpEndpoint kHost{0xFFFFFFFF, 2368};
const UdpEndpoint kPositionHost{0xFFFFFFFF, 8308};
constexpr std::int64_t kStart_ns = 1'700'000'000'000'000'000;
constexpr std::chrono::milliseconds kTimeout{100};

std::int64_t stamp_of(int i) { return kStart_ns + i * 552'000 + 123; }  // HDL-32E packet spacing

// Reads the whole source.
std::vector<velodyne::RawPacket> read_all(PcapSource& source) {
  std::vector<velodyne::RawPacket> out;
  velodyne::RawPacket packet;
  while (source.read(packet, kTimeout) == ReadResult::kPacket) out.push_back(packet);
  return out;
}

void expect_accounted(const velodyne::PacketCounters& counters, const PcapStats& stats) {
  EXPECT_EQ(counters.received.load(), stats.frames);
  EXPECT_EQ(counters.received.load(), stats.delivered + counters.not_udp.load() + counters.foreign_source.load());
}

void write_data_packets(PcapWriter& writer, int count, const UdpEndpoint& from = kSensor) {
  for (int i = 0; i < count; ++i) {
    writer.write_udp(stamp_of(i), from, kHost, numbered_payload(static_cast<std::uint32_t>(i)));
  }
}

struct LinkCase {
  std::string name;
  LinkLayer link;
  std::vector<VlanTag> tags;
};

std::vector<LinkCase> link_cases() {
  std::vector<LinkCase> cases;  // one by one: see the GCC 12 note in test_pcap_writer.cpp
  cases.push_back({"ethernet", LinkLayer::kEthernet, {}});
  cases.push_back({"dot1q", LinkLayer::kEthernet, {{0x8100, 42, 0}}});
  cases.push_back({"qinq-88a8", LinkLayer::kEthernet, {{0x88A8, 100, 0}, {0x8100, 42, 0}}});
  cases.push_back({"qinq-9100", LinkLayer::kEthernet, {{0x9100, 7, 0}, {0x8100, 42, 0}}});
  cases.push_back({"sll", LinkLayer::kLinuxSll, {}});
  cases.push_back({"sll2", LinkLayer::kLinuxSll2, {}});
  cases.push_back({"raw", LinkLayer::kRawIp, {}});
  cases.push_back({"ipv4", LinkLayer::kIpv4, {}});
  return cases;
}

TEST(PcapSource, ReadsEveryLinkTypeAndFiltersPositionPackets) {
  ScratchDir dir;
  for (const LinkCase& c : link_cases()) {
    SCOPED_TRACE(c.name);
    const auto path = dir / (c.name + ".pcap");
    PcapWriterConfig config;
    config.link = c.link;
    config.vlan_tags = c.tags;
    PcapWriter writer(path, config);
    write_data_packets(writer, 3);
    writer.write_udp(stamp_of(3), {kSensor.ipv4, 8308}, kPositionHost, numbered_payload(99, 512));
    write_data_packets(writer, 1);
    writer.close();

    velodyne::PacketCounters counters;
    PcapSource source({.path = path}, counters);
    EXPECT_EQ(source.link_type(), writer.link_type());
    const auto packets = read_all(source);
    ASSERT_EQ(packets.size(), 4u) << "filter: " << source.filter_expression();
    for (std::size_t i = 0; i < 3; ++i) {
      const auto expected = numbered_payload(static_cast<std::uint32_t>(i));
      EXPECT_TRUE(std::equal(expected.begin(), expected.end(), packets[i].payload.begin()));
      EXPECT_EQ(packets[i].size, 1206u);
      EXPECT_EQ(packets[i].host_stamp_ns, stamp_of(static_cast<int>(i)) / 1000 * 1000) << "microsecond pcap";
      EXPECT_EQ(packets[i].index, i + 1) << "frame number";
      EXPECT_EQ(packets[i].source_ipv4, kSensor.ipv4);
      EXPECT_EQ(packets[i].source_port, kSensor.port);
    }
    EXPECT_EQ(packets[3].index, 5u);
    EXPECT_EQ(counters.received.load(), 5u);
    EXPECT_EQ(counters.foreign_source.load(), 1u);
    EXPECT_EQ(counters.not_udp.load(), 0u);
    expect_accounted(counters, source.stats());
  }
}

TEST(PcapSource, CountsEveryKindOfForeignFrame) {
  ScratchDir dir;
  const auto path = dir / "mixed.pcap";
  PcapWriter writer(path);
  int stamp = 0;
  auto next_stamp = [&] { return stamp_of(stamp++); };
  writer.write_udp(next_stamp(), kSensor, kHost, numbered_payload(0));                             // data
  writer.write_udp(next_stamp(), {kSensor.ipv4, 8308}, kPositionHost, numbered_payload(1, 512));  // position
  writer.write_udp(next_stamp(), kSensor, {0x0A000001, 53}, numbered_payload(2, 40));             // other port
  writer.write_frame(next_stamp(), test::ethernet(test::ipv4_udp(28), {}, 0x0806));               // ARP
  writer.write_frame(next_stamp(), test::ethernet(test::ipv4_udp(60), {}, 0x86DD));               // IPv6
  writer.write_frame(next_stamp(), test::ethernet(test::ipv4_udp(60, 6)));                        // TCP
  writer.write_frame(next_stamp(), test::ethernet(test::ipv4_udp(1206, 17, 0x2000)));             // fragment
  writer.write_frame(next_stamp(), test::ethernet(test::ipv4_udp(60, 17, 0x4000, 4)));            // bad IHL
  const Bytes whole = test::ethernet(test::ipv4_udp(1206));
  writer.write_frame(next_stamp(), Bytes(whole.begin(), whole.begin() + 600));                    // cut frame
  writer.write_frame(next_stamp(), Bytes(whole.begin(), whole.begin() + 5));                      // runt
  writer.write_udp(next_stamp(), kSensor, kHost, numbered_payload(3, 1500));                      // oversize data
  writer.write_udp(next_stamp(), kSensor, kHost, numbered_payload(4, 100));                       // undersize data
  writer.close();

  velodyne::PacketCounters counters;
  PcapSource source({.path = path}, counters);
  const auto packets = read_all(source);
  ASSERT_EQ(packets.size(), 3u);
  EXPECT_EQ(packets[0].size, 1206u);
  EXPECT_EQ(packets[1].size, 1500u) << "the real size, for the decoder to count as wrong";
  const auto oversize = numbered_payload(3, 1500);
  EXPECT_TRUE(std::equal(packets[1].payload.begin(), packets[1].payload.end(), oversize.begin()));
  EXPECT_EQ(packets[2].size, 100u);
  EXPECT_TRUE(std::all_of(packets[2].payload.begin() + 100, packets[2].payload.end(), [](auto b) { return b == 0; }));

  const PcapStats& stats = source.stats();
  auto verdicts = [&](FrameVerdict v) { return stats.by_verdict[static_cast<std::size_t>(v)]; };
  EXPECT_EQ(stats.frames, 12u);
  EXPECT_EQ(verdicts(FrameVerdict::kUdp), 5u);
  EXPECT_EQ(verdicts(FrameVerdict::kNotIpv4), 2u);
  EXPECT_EQ(verdicts(FrameVerdict::kNotUdp), 1u);
  EXPECT_EQ(verdicts(FrameVerdict::kFragment), 1u);
  EXPECT_EQ(verdicts(FrameVerdict::kBadIpv4Header), 1u);
  EXPECT_EQ(verdicts(FrameVerdict::kTruncated), 2u);
  EXPECT_EQ(stats.filtered, 2u);
  EXPECT_EQ(stats.oversize, 1u);
  EXPECT_EQ(counters.received.load(), 12u);
  EXPECT_EQ(counters.not_udp.load(), 7u);
  EXPECT_EQ(counters.foreign_source.load(), 2u);
  expect_accounted(counters, stats);
}

TEST(PcapSource, FiltersOnSourceAddressPortAndAnExtraExpression) {
  ScratchDir dir;
  const auto path = dir / "two-sensors.pcap";
  {
    PcapWriter writer(path);
    for (int i = 0; i < 10; ++i) {
      writer.write_udp(stamp_of(i), i % 2 ? kOther : kSensor, kHost, numbered_payload(static_cast<std::uint32_t>(i)));
    }
    writer.write_udp(stamp_of(10), {kSensor.ipv4, 4000}, {kHost.ipv4, 2369}, numbered_payload(10));
    writer.close();
  }
  auto count = [&](PcapSourceConfig config) {
    config.path = path;
    velodyne::PacketCounters counters;
    PcapSource source(config, counters);
    const std::size_t n = read_all(source).size();
    expect_accounted(counters, source.stats());
    return n;
  };
  EXPECT_EQ(count({}), 10u);
  EXPECT_EQ(count({.source_ipv4 = kSensor.ipv4}), 5u);
  EXPECT_EQ(count({.source_ipv4 = kOther.ipv4}), 5u);
  EXPECT_EQ(count({.destination_port = 2369}), 1u);
  EXPECT_EQ(count({.destination_port = 0}), 11u) << "port 0 = any";
  EXPECT_EQ(count({.destination_port = 0, .extra_filter = "udp src port 4000"}), 1u);
  try {
    velodyne::PacketCounters counters;
    PcapSource source({.path = path, .extra_filter = "udp port banana"}, counters);
    FAIL() << "expected SourceError";
  } catch (const SourceError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path.string()), std::string::npos) << what;
    EXPECT_NE(what.find("BPF filter"), std::string::npos) << what;
  }
}

// ---- loop ----

TEST(PcapSource, LoopsWithIncreasingHostStamps) {
  ScratchDir dir;
  const auto path = dir / "loop.pcap";
  {
    PcapWriter writer(path, {.nanosecond_stamps = true});
    write_data_packets(writer, 4);
    writer.write_udp(stamp_of(4), {kSensor.ipv4, 8308}, kPositionHost, numbered_payload(9, 512));
    writer.close();
  }
  velodyne::PacketCounters counters;
  PcapSource source({.path = path, .loop = true}, counters);
  velodyne::RawPacket packet;
  std::vector<std::int64_t> stamps;
  std::vector<std::uint64_t> frames;
  for (int i = 0; i < 12; ++i) {
    ASSERT_EQ(source.read(packet, kTimeout), ReadResult::kPacket);
    stamps.push_back(packet.host_stamp_ns);
    frames.push_back(packet.index);
  }
  // Pass k is shifted by k * (span + mean gap) = k * 4 gaps.
  const std::int64_t gap = 552'000;
  for (int i = 0; i < 12; ++i) EXPECT_EQ(stamps[i], stamp_of(i % 4) + (i / 4) * 4 * gap) << i;
  EXPECT_EQ(frames, (std::vector<std::uint64_t>{1, 2, 3, 4, 1, 2, 3, 4, 1, 2, 3, 4}));
  EXPECT_EQ(source.stats().passes, 2u);
  EXPECT_EQ(counters.foreign_source.load(), 2u) << "the position packet, once per completed pass";
}

TEST(PcapSource, LoopEndsWhenAPassDeliversNothing) {
  ScratchDir dir;
  const auto path = dir / "positions-only.pcap";
  {
    PcapWriter writer(path);
    writer.write_udp(stamp_of(0), {kSensor.ipv4, 8308}, kPositionHost, numbered_payload(9, 512));
    writer.close();
  }
  velodyne::PacketCounters counters;
  PcapSource source({.path = path, .loop = true}, counters);
  velodyne::RawPacket packet;
  EXPECT_EQ(source.read(packet, kTimeout), ReadResult::kEnd);
  EXPECT_EQ(source.read(packet, kTimeout), ReadResult::kEnd);
  EXPECT_EQ(counters.received.load(), 1u);
}

TEST(PcapSource, DatagramViewKeepsTheWholeOversizePayload) {
  ScratchDir dir;
  const auto path = dir / "big.pcap";
  {
    PcapWriter writer(path);
    writer.write_udp(stamp_of(0), kSensor, kHost, numbered_payload(5, 4000));
    writer.close();
  }
  velodyne::PacketCounters counters;
  PcapSource source({.path = path}, counters);
  CapturedDatagram captured;
  ASSERT_EQ(source.read_datagram(captured, kTimeout), ReadResult::kPacket);
  const auto expected = numbered_payload(5, 4000);
  EXPECT_TRUE(std::equal(expected.begin(), expected.end(), captured.datagram.payload.begin(), captured.datagram.payload.end()));
  EXPECT_EQ(captured.frame, 1u);
  EXPECT_EQ(source.read_datagram(captured, kTimeout), ReadResult::kEnd);
}

// ---- bad input ----

std::string error_of(const std::filesystem::path& path) {
  try {
    velodyne::PacketCounters counters;
    PcapSource source({.path = path}, counters);
    velodyne::RawPacket packet;
    while (source.read(packet, kTimeout) == ReadResult::kPacket) {
    }
  } catch (const SourceError& e) {
    return e.what();
  }
  return "";
}

TEST(PcapSourceBadInput, MissingGarbageAndEmptyFilesAreRefusedByName) {
  ScratchDir dir;
  const auto missing = dir / "missing.pcap";
  EXPECT_NE(error_of(missing).find(missing.string()), std::string::npos);

  const auto garbage = dir / "garbage.pcap";
  std::mt19937_64 rng(7);
  Bytes noise(4096);
  for (auto& b : noise) b = static_cast<std::uint8_t>(rng());
  test::write_bytes(garbage, noise);
  const std::string garbage_error = error_of(garbage);
  EXPECT_NE(garbage_error.find(garbage.string()), std::string::npos) << garbage_error;
  EXPECT_NE(garbage_error.find("pcap"), std::string::npos) << garbage_error;

  const auto empty = dir / "empty.pcap";
  test::write_bytes(empty, {});
  EXPECT_NE(error_of(empty).find(empty.string()), std::string::npos);
}

TEST(PcapSourceBadInput, HeaderOnlyPcapEndsAtOnce) {
  ScratchDir dir;
  const auto path = dir / "header-only.pcap";
  PcapWriter(path).close();
  velodyne::PacketCounters counters;
  PcapSource source({.path = path}, counters);
  velodyne::RawPacket packet;
  EXPECT_EQ(source.read(packet, kTimeout), ReadResult::kEnd);
  EXPECT_EQ(counters.received.load(), 0u);
}

TEST(PcapSourceBadInput, TruncatedFileDeliversWhatItHasThenNamesTheFrame) {
  ScratchDir dir;
  const auto path = dir / "cut.pcap";
  {
    PcapWriter writer(path);
    write_data_packets(writer, 10);
    writer.close();
  }
  Bytes bytes = test::read_bytes(path);
  const std::size_t record = 16 + 14 + 20 + 8 + 1206;
  bytes.resize(24 + 5 * record + 700);  // in the middle of frame 6's data
  test::write_bytes(path, bytes);
  velodyne::PacketCounters counters;
  PcapSource source({.path = path}, counters);
  velodyne::RawPacket packet;
  for (int i = 0; i < 5; ++i) ASSERT_EQ(source.read(packet, kTimeout), ReadResult::kPacket);
  EXPECT_TRUE(source.cut_short().empty()) << "not before the end";
  // The capture ends at the short record: an end, not an error, so that what came before stands.
  EXPECT_EQ(source.read(packet, kTimeout), ReadResult::kEnd);
  EXPECT_EQ(source.read(packet, kTimeout), ReadResult::kEnd);
  const std::string why = source.cut_short();
  EXPECT_EQ(why.rfind("frame 6: ", 0), 0U) << why;
  EXPECT_NE(why.find("truncated"), std::string::npos) << why;
  EXPECT_EQ(source.stats().delivered, 5U);
  expect_accounted(counters, source.stats());
  EXPECT_NE(summarize(source.stats()).find("cut short at frame 6: "), std::string::npos) << summarize(source.stats());
}

TEST(PcapSourceBadInput, ACleanEndIsNotCutShort) {
  ScratchDir dir;
  const auto path = dir / "whole.pcap";
  {
    PcapWriter writer(path);
    write_data_packets(writer, 3);
    writer.close();
  }
  velodyne::PacketCounters counters;
  PcapSource source({.path = path}, counters);
  EXPECT_EQ(read_all(source).size(), 3U);
  EXPECT_TRUE(source.cut_short().empty()) << source.cut_short();
}

TEST(PcapSourceBadInput, UnknownLinkTypeNamesFileAndDlt) {
  ScratchDir dir;
  const auto path = dir / "ppp.pcap";
  // Classic pcap header, link type 9 (PPP).
  test::write_bytes(path, {0xD4, 0xC3, 0xB2, 0xA1, 2, 0, 4, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0xFF, 0xFF, 0, 0, 9, 0, 0, 0});
  const std::string what = error_of(path);
  EXPECT_NE(what.find(path.string()), std::string::npos) << what;
  EXPECT_NE(what.find("PPP (DLT 9)"), std::string::npos) << what;
  EXPECT_NE(what.find("supported: EN10MB"), std::string::npos) << what;
}

TEST(PcapSourceBadInput, CorruptedCapturesNeverCrashAndStayAccounted) {
  ScratchDir dir;
  const auto clean = dir / "clean.pcap";
  {
    PcapWriter writer(clean);
    for (int i = 0; i < 40; ++i) {
      writer.write_udp(stamp_of(i), i % 5 ? kSensor : UdpEndpoint{kSensor.ipv4, 8308},
                       i % 5 ? kHost : kPositionHost, numbered_payload(static_cast<std::uint32_t>(i), 200 + i * 30));
    }
    writer.close();
  }
  const Bytes original = test::read_bytes(clean);
  std::mt19937_64 rng(2024);
  std::uniform_int_distribution<std::size_t> position(24, original.size() - 1);
  int errors = 0;
  int cut_short = 0;
  for (int trial = 0; trial < 300; ++trial) {
    Bytes bytes = original;
    const int flips = 1 + trial % 8;
    for (int f = 0; f < flips; ++f) bytes[position(rng)] = static_cast<std::uint8_t>(rng());
    const auto path = dir / "corrupt.pcap";
    test::write_bytes(path, bytes);
    velodyne::PacketCounters counters;
    try {
      PcapSource source({.path = path}, counters);
      velodyne::RawPacket packet;
      while (source.read(packet, kTimeout) == ReadResult::kPacket) {
        ASSERT_LE(packet.size, 65535u);
      }
      expect_accounted(counters, source.stats());
      if (!source.cut_short().empty()) ++cut_short;
    } catch (const SourceError& e) {
      ++errors;
      EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos);
    }
  }
  RecordProperty("trials_with_errors", errors);
  RecordProperty("trials_cut_short", cut_short);
}

}  // namespace
}  // namespace saloam::source
