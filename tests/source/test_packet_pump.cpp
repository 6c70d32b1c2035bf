// PacketPump: a source on its own thread into the ring; order, loss accounting under both
// full policies, error hand-over, and a prompt stop. Labelled tsan.

#include <gtest/gtest.h>

#include <thread>

#include "drivers/source/packet_pump.hpp"
#include "drivers/source/pcap_source.hpp"
#include "drivers/source/pcap_writer.hpp"
#include "drivers/source/udp_source.hpp"
#include "tests/source/source_fixtures.hpp"
#include "tests/source/udp_sender.hpp"

namespace saloam::source {
namespace {

using namespace std::chrono_literals;

std::filesystem::path write_capture(const test::ScratchDir& dir, std::uint32_t packets) {
  const auto path = dir / "pump.pcap";
  PcapWriter writer(path);
  for (std::uint32_t i = 0; i < packets; ++i) {
    writer.write_udp(1'600'000'000'000'000'000 + std::int64_t{i} * 288'000, {0xC0A801C9, 2368}, {0xFFFFFFFF, 2368},
                     test::numbered_payload(i));
  }
  writer.close();
  return path;
}

std::uint32_t sequence_of(const velodyne::RawPacket& packet) {
  return std::uint32_t{packet.payload[0]} | std::uint32_t{packet.payload[1]} << 8 |
         std::uint32_t{packet.payload[2]} << 16 | std::uint32_t{packet.payload[3]} << 24;
}

UdpSourceConfig loopback_config() {
  UdpSourceConfig config;
  config.bind_address = "127.0.0.1";
  config.port = 0;  // any free port
  return config;
}

// Pops until the pump is finished and the ring is drained.
std::vector<std::uint32_t> consume(PacketPump& pump, PacketRing& ring) {
  std::vector<std::uint32_t> sequences;
  velodyne::RawPacket packet;
  for (;;) {
    const bool done = pump.finished();
    while (ring.try_pop(packet)) sequences.push_back(sequence_of(packet));
    if (done) break;
    std::this_thread::sleep_for(200us);
  }
  return sequences;
}

TEST(PacketPump, DeliversAWholeCaptureInOrder) {
  test::ScratchDir dir;
  constexpr std::uint32_t kPackets = 3000;
  velodyne::PacketCounters counters;
  PcapSource source({.path = write_capture(dir, kPackets)}, counters);
  PacketRing ring(4096);
  PacketPump pump(source, ring, counters);
  pump.start();
  const auto sequences = consume(pump, ring);
  ASSERT_EQ(sequences.size(), kPackets);
  for (std::uint32_t i = 0; i < kPackets; ++i) ASSERT_EQ(sequences[i], i);
  EXPECT_EQ(counters.ring_full.load(), 0u);
  EXPECT_FALSE(pump.error().has_value());
}

TEST(PacketPump, CountsEveryPacketTheFullRingLoses) {
  test::ScratchDir dir;
  constexpr std::uint32_t kPackets = 500;
  const auto path = write_capture(dir, kPackets);
  for (ring::FullPolicy policy : {ring::FullPolicy::kDropNewest, ring::FullPolicy::kDropOldest}) {
    SCOPED_TRACE(std::string(ring::to_string(policy)));
    velodyne::PacketCounters counters;
    PcapSource source({.path = path}, counters);
    PacketRing ring(16, policy);
    PacketPump pump(source, ring, counters);
    pump.start();
    while (!pump.finished()) std::this_thread::sleep_for(1ms);  // nobody pops meanwhile
    const auto sequences = consume(pump, ring);
    ASSERT_EQ(sequences.size(), 16u);
    const std::uint32_t first = policy == ring::FullPolicy::kDropNewest ? 0 : kPackets - 16;
    for (std::uint32_t i = 0; i < 16; ++i) EXPECT_EQ(sequences[i], first + i);
    EXPECT_EQ(counters.ring_full.load(), kPackets - 16);
    const ring::RingCounters rc = ring.counters();
    EXPECT_EQ(rc.dropped_newest + rc.dropped_oldest, kPackets - 16);
  }
}

// A capture's packets, then a failure (a pcap cut short only ends: PcapSource's tests).
class FailingSource final : public PacketSource {
 public:
  FailingSource(PacketSource& inner, int packets) : inner_(inner), left_(packets) {}
  ReadResult read(velodyne::RawPacket& packet, std::chrono::milliseconds timeout) override {
    if (left_-- == 0) throw SourceError("pump.pcap: frame 10: the disk went away");
    return inner_.read(packet, timeout);
  }
  std::string describe() const override { return "failing " + inner_.describe(); }

 private:
  PacketSource& inner_;
  int left_;
};

TEST(PacketPump, HandsTheSourceErrorToTheConsumer) {
  test::ScratchDir dir;
  velodyne::PacketCounters counters;
  PcapSource capture({.path = write_capture(dir, 10)}, counters);
  FailingSource source(capture, 9);
  PacketRing ring(64);
  PacketPump pump(source, ring, counters);
  pump.start();
  const auto sequences = consume(pump, ring);
  EXPECT_EQ(sequences.size(), 9u);
  ASSERT_TRUE(pump.error().has_value());
  EXPECT_NE(pump.error()->find("frame 10"), std::string::npos) << *pump.error();
}

TEST(PacketPump, StopsAnIdleLiveSourcePromptly) {
  velodyne::PacketCounters counters;
  UdpSource source(loopback_config(), counters);
  PacketRing ring(64);
  PacketPump pump(source, ring, counters, {.read_timeout = 50ms});
  pump.start();
  std::this_thread::sleep_for(30ms);
  EXPECT_FALSE(pump.finished());
  const auto start = std::chrono::steady_clock::now();
  pump.stop();
  const auto took = std::chrono::steady_clock::now() - start;
  EXPECT_TRUE(pump.finished());
  EXPECT_LT(took, 1s) << "bounded by the 50 ms read timeout; generous for loaded CI machines";
  RecordProperty("stop_ms", static_cast<int>(std::chrono::duration_cast<std::chrono::milliseconds>(took).count()));
}

TEST(PacketPump, LiveTrafficIsReceivedOrCountedAsLost) {
  velodyne::PacketCounters counters;
  UdpSource source(loopback_config(), counters);
  PacketRing ring(256);
  PacketPump pump(source, ring, counters, {.read_timeout = 20ms});
  pump.start();
  constexpr std::uint32_t kPackets = 2000;
  std::vector<std::uint32_t> sequences;
  std::thread consumer([&] {
    velodyne::RawPacket packet;
    while (!pump.finished()) {
      while (ring.try_pop(packet)) sequences.push_back(sequence_of(packet));
      std::this_thread::sleep_for(100us);
    }
    while (ring.try_pop(packet)) sequences.push_back(sequence_of(packet));
  });
  test::UdpSender sender;
  for (std::uint32_t i = 0; i < kPackets; ++i) {
    ASSERT_TRUE(sender.send(source.local_endpoint(), test::numbered_payload(i)));
    if (i % 100 == 99) std::this_thread::sleep_for(1ms);
  }
  // The kernel reports drops with the next datagram it queues: one marker datagram at the end.
  std::this_thread::sleep_for(200ms);
  ASSERT_TRUE(sender.send(source.local_endpoint(), test::numbered_payload(kPackets)));
  std::this_thread::sleep_for(200ms);
  pump.stop();
  consumer.join();
  for (std::size_t i = 1; i < sequences.size(); ++i) ASSERT_LT(sequences[i - 1], sequences[i]) << "order kept";
  const std::uint64_t kernel_drops = source.stats().kernel_drops;
  EXPECT_EQ(sequences.size() + counters.ring_full.load() + kernel_drops, kPackets + 1u)
      << "received " << sequences.size() << ", ring_full " << counters.ring_full.load() << ", kernel drops " << kernel_drops;
}

}  // namespace
}  // namespace saloam::source
