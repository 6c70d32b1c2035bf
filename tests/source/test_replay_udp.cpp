// End to end on loopback: saloam-replay (a separate process) into UdpSource. Every packet of
// the capture arrives, byte for byte; bad input makes the tool fail with a clear message.

#include <gtest/gtest.h>

#include "drivers/source/pcap_source.hpp"
#include "drivers/source/pcap_writer.hpp"
#include "drivers/source/udp_source.hpp"
#include "tests/source/source_fixtures.hpp"
#include "tests/support/child_process.hpp"
#include "tests/support/test_data.hpp"

namespace saloam::source {
namespace {

using namespace std::chrono_literals;

// FNV-1a over the payloads, in order.
struct Digest {
  std::uint64_t packets = 0;
  std::uint64_t bytes = 0;
  std::uint64_t hash = 1469598103934665603ULL;
  void add(std::span<const std::uint8_t> payload) {
    ++packets;
    bytes += payload.size();
    for (std::uint8_t b : payload) hash = (hash ^ b) * 1099511628211ULL;
    hash = (hash ^ 0xFF) * 1099511628211ULL;  // packet boundary
  }
  friend bool operator==(const Digest&, const Digest&) = default;
};

Digest digest_of_capture(const std::filesystem::path& path) {
  velodyne::PacketCounters counters;
  PcapSource source({.path = path}, counters);
  Digest digest;
  CapturedDatagram captured;
  while (source.read_datagram(captured, 100ms) == ReadResult::kPacket) digest.add(captured.datagram.payload);
  return digest;
}

struct Received {
  Digest digest;
  UdpStats stats;
  int exit_code = 0;
  std::string err;
};

Received replay_into_udp(const std::filesystem::path& pcap, const std::vector<std::string>& extra_args,
                         const test::ScratchDir& dir) {
  velodyne::PacketCounters counters;
  UdpSourceConfig config;
  config.bind_address = "127.0.0.1";
  config.port = 0;
  config.receive_buffer_bytes = 64 << 20;  // all of it fits even if this thread is descheduled
  UdpSource source(config, counters);
  std::vector<std::string> args = {"--pcap", pcap.string(), "--to", format_endpoint(source.local_endpoint()), "--quiet"};
  args.insert(args.end(), extra_args.begin(), extra_args.end());
  saloam::test::Process replay(saloam::test::bin_file("saloam-replay"), args, dir.path(), "replay");
  Received received;
  velodyne::RawPacket packet;
  // Read until the tool has exited and the socket stayed quiet for a while.
  auto quiet_since = std::chrono::steady_clock::now();
  for (;;) {
    if (source.read(packet, 50ms) == ReadResult::kPacket) {
      received.digest.add(std::span(packet.payload.data(), std::min<std::size_t>(packet.size, packet.payload.size())));
      quiet_since = std::chrono::steady_clock::now();
    } else if (replay.exited() && std::chrono::steady_clock::now() - quiet_since > 300ms) {
      break;
    }
  }
  received.exit_code = replay.wait(60s);
  received.err = replay.err();
  received.stats = source.stats();
  return received;
}

std::filesystem::path write_numbered_capture(const test::ScratchDir& dir, std::uint32_t packets,
                                             std::int64_t gap_ns, bool with_positions) {
  const auto pcap = dir / "generated.pcap";
  PcapWriter writer(pcap);
  for (std::uint32_t i = 0; i < packets; ++i) {
    const std::int64_t stamp_ns = 1'600'000'000'000'000'000 + std::int64_t{i} * gap_ns;
    writer.write_udp(stamp_ns, {0xC0A801C9, 2368}, {0xFFFFFFFF, 2368}, test::numbered_payload(i));
    if (with_positions && i % 10 == 0) {
      writer.write_udp(stamp_ns, {0xC0A801C9, 8308}, {0xFFFFFFFF, 8308}, test::numbered_payload(i, 512));
    }
  }
  writer.close();
  return pcap;
}

TEST(ReplayUdp, EveryPacketOfAGeneratedCaptureArrives) {
  test::ScratchDir dir;
  const auto pcap = write_numbered_capture(dir, 3000, 288'000, true);
  const Received received = replay_into_udp(pcap, {"--rate", "max"}, dir);
  EXPECT_EQ(received.exit_code, 0) << received.err;
  EXPECT_EQ(received.stats.kernel_drops, 0u);
  EXPECT_EQ(received.digest, digest_of_capture(pcap)) << received.digest.packets << " packets arrived";
  EXPECT_EQ(received.digest.packets, 3000u);
  EXPECT_NE(received.err.find("sent 3000 packets (3618000 bytes)"), std::string::npos) << received.err;
  EXPECT_NE(received.err.find("3300 frames: 3000 delivered, 300 filtered out"), std::string::npos) << received.err;
}

TEST(ReplayUdp, EveryPacketOfTheRealHdl32eCaptureArrivesAtTenTimesCaptureSpeed) {
  SALOAM_REQUIRE_DATA(pcap, "pcap_hdl32e_veloview/monterey-first-100-packets.pcap");
  test::ScratchDir dir;
  const auto start = std::chrono::steady_clock::now();
  const Received received = replay_into_udp(pcap, {"--rate", "10"}, dir);
  const auto elapsed = std::chrono::steady_clock::now() - start;
  EXPECT_EQ(received.exit_code, 0) << received.err;
  EXPECT_EQ(received.digest.packets, 2702u);
  EXPECT_EQ(received.digest, digest_of_capture(pcap));
  EXPECT_GE(elapsed, 140ms) << "1.494 s of capture at 10x takes at least 0.149 s";
}

TEST(ReplayUdp, SourceFilterAndCountLimitWork) {
  SALOAM_REQUIRE_DATA(pcap, "pcap_vlp16_veloview/vlp-16-test-90deg-1-50-frames.pcap");
  test::ScratchDir dir;
  const Received wrong_sender = replay_into_udp(pcap, {"--rate", "max", "--source", "192.168.1.201"}, dir);
  EXPECT_EQ(wrong_sender.digest.packets, 0u);
  EXPECT_NE(wrong_sender.exit_code, 0);
  EXPECT_NE(wrong_sender.err.find("no frame of"), std::string::npos) << wrong_sender.err;
  const Received limited = replay_into_udp(pcap, {"--rate", "max", "--source", "192.168.1.200", "--count", "500"}, dir);
  EXPECT_EQ(limited.exit_code, 0) << limited.err;
  EXPECT_EQ(limited.digest.packets, 500u);
}

TEST(ReplayUdp, LoopSendsTheCaptureAgain) {
  test::ScratchDir dir;
  const auto pcap = write_numbered_capture(dir, 10, 1000, false);
  const Received received = replay_into_udp(pcap, {"--rate", "max", "--loop", "--count", "35"}, dir);
  EXPECT_EQ(received.exit_code, 0) << received.err;
  EXPECT_EQ(received.digest.packets, 35u);
  EXPECT_NE(received.err.find("3 passes"), std::string::npos) << received.err;
}

TEST(ReplayUdp, BadInputFailsWithAClearMessage) {
  test::ScratchDir dir;
  const auto tool = saloam::test::bin_file("saloam-replay");
  const auto garbage = dir / "garbage.pcap";
  test::write_bytes(garbage, test::numbered_payload(1, 500));
  struct Case {
    std::vector<std::string> args;
    std::string message;
  };
  const std::vector<Case> cases = {
      {{"--pcap", (dir / "missing.pcap").string()}, "missing.pcap"},
      {{"--pcap", garbage.string()}, garbage.string() + ": cannot read as pcap/pcapng"},
      {{"--pcap", garbage.string(), "--rate", "fast"}, "--rate: 'fast' is not capture, max or a positive factor"},
      {{"--pcap", garbage.string(), "--to", "127.0.0.1"}, "'127.0.0.1' is not HOST:PORT"},
      {{"--pcap", garbage.string(), "--to", "127.0.0.1:99999"}, "port '99999' is not a number in 1..65535"},
      {{}, "--pcap is required"},
  };
  for (const Case& c : cases) {
    const auto result = saloam::test::run_tool(tool, c.args, dir.path());
    EXPECT_NE(result.exit_code, 0) << c.message;
    EXPECT_NE(result.err.find(c.message), std::string::npos) << "expected '" << c.message << "' in: " << result.err;
  }
  const auto help = saloam::test::run_tool(tool, {"--help"}, dir.path());
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("--rate"), std::string::npos);
}

}  // namespace
}  // namespace saloam::source
