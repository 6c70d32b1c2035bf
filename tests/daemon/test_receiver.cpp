// saloamd's receiver thread (daemon/app/receiver): a packet source into the packet ring. Real
// time: order, every packet a full ring loses counted under both policies, live traffic received
// or counted lost, a prompt stop. Lossless: waits for room, loses and counts nothing. The end of a
// capture, a capture cut short and a source failure each reach the events. Labelled tsan.

#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include "daemon/app/receiver.hpp"
#include "drivers/source/pcap_source.hpp"
#include "drivers/source/pcap_writer.hpp"
#include "drivers/source/udp_source.hpp"
#include "tests/source/source_fixtures.hpp"
#include "tests/source/udp_sender.hpp"

namespace saloam::app {
namespace {

using namespace std::chrono_literals;
namespace test = source::test;

constexpr std::int64_t kCaptureStartNs = 1'600'000'000'000'000'000;  // 2020: older than any delivery

std::filesystem::path write_capture(const test::ScratchDir& dir, std::uint32_t packets) {
  const auto path = dir / "receiver.pcap";
  source::PcapWriter writer(path);
  for (std::uint32_t i = 0; i < packets; ++i) {
    writer.write_udp(kCaptureStartNs + std::int64_t{i} * 288'000, {0xC0A801C9, 2368}, {0xFFFFFFFF, 2368},
                     test::numbered_payload(i));
  }
  writer.close();
  return path;
}

std::uint32_t sequence_of(const velodyne::RawPacket& packet) {
  return std::uint32_t{packet.payload[0]} | std::uint32_t{packet.payload[1]} << 8 |
         std::uint32_t{packet.payload[2]} << 16 | std::uint32_t{packet.payload[3]} << 24;
}

source::UdpSourceConfig loopback_config() {
  source::UdpSourceConfig config;
  config.bind_address = "127.0.0.1";
  config.port = 0;  // any free port
  return config;
}

// A source's packets, then a failure (a pcap cut short only ends: see CutShort below).
class FailingSource final : public source::PacketSource {
 public:
  FailingSource(source::PacketSource& inner, int packets) : inner_(inner), left_(packets) {}
  source::ReadResult read(velodyne::RawPacket& packet, std::chrono::milliseconds timeout) override {
    if (left_-- == 0) throw source::SourceError("receiver.pcap: frame 10: the disk went away");
    return inner_.read(packet, timeout);
  }
  std::string describe() const override { return "failing " + inner_.describe(); }

 private:
  source::PacketSource& inner_;
  int left_;
};

// A receiver with its ring, doorbell, events and control: what the daemon wires around it.
struct Rig {
  explicit Rig(std::size_t ring_capacity, ring::FullPolicy policy = ring::FullPolicy::kDropNewest)
      : ring(ring_capacity, policy) {}
  Receiver make(source::PacketSource& source, ReceiverConfig config, const source::UdpSource* udp = nullptr) {
    return Receiver(source, udp, ring, counters, bell, events, control, config);
  }
  // Pops until the receiver has finished and the ring is drained; `pace`: a pause per packet.
  std::vector<velodyne::RawPacket> consume(std::chrono::microseconds pace = 0us) {
    std::vector<velodyne::RawPacket> packets;
    velodyne::RawPacket packet;
    for (;;) {
      const bool done = control.finished();
      while (ring.try_pop(packet)) {
        packets.push_back(packet);
        if (pace > 0us) std::this_thread::sleep_for(pace);
      }
      if (done) break;
      bell.wait(5ms, [this] { return !ring.empty_approx(); });
    }
    return packets;
  }
  std::vector<logging::Event> drain_events() {
    std::vector<logging::Event> out;
    logging::Event e;
    while (events.pop(e)) out.push_back(e);
    return out;
  }

  PacketRing ring;
  velodyne::PacketCounters counters;
  Doorbell bell;
  logging::EventQueue events{64, "receiver"};
  StageControl control{"receiver"};
};

std::vector<std::uint32_t> sequences(const std::vector<velodyne::RawPacket>& packets) {
  std::vector<std::uint32_t> out;
  for (const auto& p : packets) out.push_back(sequence_of(p));
  return out;
}

const logging::Event* find_event(const std::vector<logging::Event>& events, logging::EventCode code) {
  for (const auto& e : events) {
    if (e.code == code) return &e;
  }
  return nullptr;
}

TEST(Receiver, DeliversAWholeCaptureInOrderAndSaysItEnded) {
  test::ScratchDir dir;
  constexpr std::uint32_t kPackets = 3000;
  Rig rig(4096);
  source::PcapSource source({.path = write_capture(dir, kPackets)}, rig.counters);
  Receiver receiver = rig.make(source, {});
  receiver.start();
  const auto got = sequences(rig.consume());
  ASSERT_EQ(got.size(), kPackets);
  for (std::uint32_t i = 0; i < kPackets; ++i) ASSERT_EQ(got[i], i);
  EXPECT_EQ(rig.counters.ring_full.load(), 0U);
  EXPECT_FALSE(receiver.error().has_value());
  const auto events = rig.drain_events();
  const logging::Event* ended = find_event(events, logging::EventCode::kSourceEnded);
  ASSERT_NE(ended, nullptr);
  EXPECT_EQ(ended->a, kPackets);
}

TEST(Receiver, CountsEveryPacketTheFullRingLosesInRealTime) {
  test::ScratchDir dir;
  constexpr std::uint32_t kPackets = 500;
  const auto path = write_capture(dir, kPackets);
  for (ring::FullPolicy policy : {ring::FullPolicy::kDropNewest, ring::FullPolicy::kDropOldest}) {
    SCOPED_TRACE(std::string(ring::to_string(policy)));
    Rig rig(16, policy);
    source::PcapSource source({.path = path}, rig.counters);
    Receiver receiver = rig.make(source, {});
    receiver.start();
    while (!rig.control.finished()) std::this_thread::sleep_for(1ms);  // nobody pops meanwhile
    const auto got = sequences(rig.consume());
    ASSERT_EQ(got.size(), 16U);
    const std::uint32_t first = policy == ring::FullPolicy::kDropNewest ? 0 : kPackets - 16;
    for (std::uint32_t i = 0; i < 16; ++i) EXPECT_EQ(got[i], first + i);
    EXPECT_EQ(rig.counters.ring_full.load(), kPackets - 16);
    const ring::RingCounters rc = rig.ring.counters();
    EXPECT_EQ(rc.dropped_newest + rc.dropped_oldest, kPackets - 16);
  }
}

TEST(Receiver, LosslessWaitsForRoomAndLosesNothing) {
  test::ScratchDir dir;
  constexpr std::uint32_t kPackets = 400;
  Rig rig(16);
  source::PcapSource source({.path = write_capture(dir, kPackets)}, rig.counters);
  Receiver receiver = rig.make(source, {.lossless = true});
  receiver.start();
  const auto got = sequences(rig.consume(50us));  // slower than the source: the ring fills
  ASSERT_EQ(got.size(), kPackets);
  for (std::uint32_t i = 0; i < kPackets; ++i) ASSERT_EQ(got[i], i);
  EXPECT_EQ(rig.counters.ring_full.load(), 0U);
  const ring::RingCounters rc = rig.ring.counters();
  EXPECT_EQ(rc.pushed, kPackets);
  EXPECT_EQ(rc.dropped_newest, 0U) << "a wait for room counted as a refused packet";
  EXPECT_EQ(rc.dropped_oldest, 0U);
}

TEST(Receiver, RestampsAReplayWithTheDeliveryTime) {
  test::ScratchDir dir;
  Rig rig(64);
  source::PcapSource source({.path = write_capture(dir, 20)}, rig.counters);
  Receiver receiver = rig.make(source, {.restamp = true});
  const auto before = std::chrono::system_clock::now().time_since_epoch();
  receiver.start();
  const auto packets = rig.consume();
  const auto after = std::chrono::system_clock::now().time_since_epoch();
  ASSERT_EQ(packets.size(), 20U);
  for (const auto& p : packets) {
    EXPECT_GE(p.host_stamp_ns, std::chrono::duration_cast<std::chrono::nanoseconds>(before).count());
    EXPECT_LE(p.host_stamp_ns, std::chrono::duration_cast<std::chrono::nanoseconds>(after).count());
  }
}

TEST(Receiver, ACaptureCutShortEndsWithTheFrameAndTheReason) {
  test::ScratchDir dir;
  const auto path = write_capture(dir, 10);
  test::Bytes bytes = test::read_bytes(path);
  bytes.resize(bytes.size() - 100);  // in the middle of frame 10's data
  test::write_bytes(path, bytes);
  Rig rig(64);
  source::PcapSource source({.path = path}, rig.counters);
  Receiver receiver = rig.make(source, {});
  receiver.start();
  EXPECT_EQ(rig.consume().size(), 9U);
  EXPECT_FALSE(receiver.error().has_value()) << "an end, not a failure";
  const auto events = rig.drain_events();
  EXPECT_EQ(find_event(events, logging::EventCode::kSourceEnded), nullptr);
  const logging::Event* cut = find_event(events, logging::EventCode::kSourceCutShort);
  ASSERT_NE(cut, nullptr);
  EXPECT_EQ(cut->a, 9);
  EXPECT_EQ(std::string(cut->text_view()).rfind("frame 10: ", 0), 0U) << cut->text_view();
}

TEST(Receiver, HandsTheSourceErrorToTheDaemon) {
  test::ScratchDir dir;
  Rig rig(64);
  source::PcapSource capture({.path = write_capture(dir, 10)}, rig.counters);
  FailingSource source(capture, 9);
  Receiver receiver = rig.make(source, {});
  receiver.start();
  EXPECT_EQ(rig.consume().size(), 9U);
  ASSERT_TRUE(receiver.error().has_value());
  EXPECT_NE(receiver.error()->find("frame 10"), std::string::npos) << *receiver.error();
  const auto events = rig.drain_events();
  const logging::Event* failed = find_event(events, logging::EventCode::kSourceError);
  ASSERT_NE(failed, nullptr);
  EXPECT_NE(std::string(failed->text_view()).find("the disk went away"), std::string::npos);
}

TEST(Receiver, StopsAnIdleLiveSourcePromptly) {
  Rig rig(64);
  source::UdpSource source(loopback_config(), rig.counters);
  Receiver receiver = rig.make(source, {.read_timeout = 50ms}, &source);
  receiver.start();
  std::this_thread::sleep_for(30ms);
  EXPECT_FALSE(rig.control.finished());
  const auto start = std::chrono::steady_clock::now();
  receiver.stop();
  const auto took = std::chrono::steady_clock::now() - start;
  EXPECT_TRUE(rig.control.finished());
  EXPECT_LT(took, 1s) << "bounded by the 50 ms read timeout; generous for loaded CI machines";
  RecordProperty("stop_ms", static_cast<int>(std::chrono::duration_cast<std::chrono::milliseconds>(took).count()));
}

TEST(Receiver, LiveTrafficIsReceivedOrCountedAsLost) {
  Rig rig(256);
  source::UdpSource source(loopback_config(), rig.counters);
  Receiver receiver = rig.make(source, {.read_timeout = 20ms}, &source);
  receiver.start();
  constexpr std::uint32_t kPackets = 2000;
  std::vector<std::uint32_t> got;
  std::thread consumer([&] { got = sequences(rig.consume()); });
  test::UdpSender sender;
  for (std::uint32_t i = 0; i < kPackets; ++i) {
    ASSERT_TRUE(sender.send(source.local_endpoint(), test::numbered_payload(i)));
    if (i % 100 == 99) std::this_thread::sleep_for(1ms);
  }
  // The kernel reports drops with the next datagram it queues: one marker datagram at the end.
  std::this_thread::sleep_for(200ms);
  ASSERT_TRUE(sender.send(source.local_endpoint(), test::numbered_payload(kPackets)));
  std::this_thread::sleep_for(200ms);
  receiver.stop();
  consumer.join();
  for (std::size_t i = 1; i < got.size(); ++i) ASSERT_LT(got[i - 1], got[i]) << "order kept";
  const std::uint64_t kernel_drops = receiver.kernel_drops();
  EXPECT_EQ(kernel_drops, source.stats().kernel_drops);
  EXPECT_EQ(got.size() + rig.counters.ring_full.load() + kernel_drops, kPackets + 1U)
      << "received " << got.size() << ", ring_full " << rig.counters.ring_full.load() << ", kernel drops "
      << kernel_drops;
}

}  // namespace
}  // namespace saloam::app
