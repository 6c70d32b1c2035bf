// UdpSource on loopback: batches, kernel stamps, timeouts, filters, sizes, the receive
// buffer request, kernel drop counting, multicast, and bad configurations.

#include <gtest/gtest.h>

#include <ctime>
#include <filesystem>
#include <thread>

#include "drivers/source/udp_source.hpp"
#include "tests/source/source_fixtures.hpp"
#include "tests/source/udp_sender.hpp"

namespace saloam::source {
namespace {

using namespace std::chrono_literals;
using test::numbered_payload;
using test::UdpSender;

std::int64_t realtime_ns() {
  timespec now{};
  ::clock_gettime(CLOCK_REALTIME, &now);
  return std::int64_t{now.tv_sec} * 1'000'000'000 + now.tv_nsec;
}

UdpSourceConfig loopback_config() {
  UdpSourceConfig config;
  config.bind_address = "127.0.0.1";
  config.port = 0;  // the kernel picks a free port
  return config;
}

TEST(UdpSource, ReceivesQueuedDatagramsInBatchesWithKernelStamps) {
  velodyne::PacketCounters counters;
  UdpSource source(loopback_config(), counters);
  UdpSender sender;
  const std::int64_t before_ns = realtime_ns();
  for (std::uint32_t i = 0; i < 100; ++i) ASSERT_TRUE(sender.send(source.local_endpoint(), numbered_payload(i)));
  const std::int64_t after_ns = realtime_ns();

  // Not monotonic here: while the kernel turns arrival stamping on (below), the datagrams queued
  // before it are stamped at the read and those after at their arrival, which is earlier.
  velodyne::RawPacket packet;
  for (std::uint32_t i = 0; i < 100; ++i) {
    ASSERT_EQ(source.read(packet, 1s), ReadResult::kPacket) << i;
    const auto expected = numbered_payload(i);
    ASSERT_TRUE(std::equal(expected.begin(), expected.end(), packet.payload.begin())) << i;
    EXPECT_EQ(packet.size, 1206u);
    EXPECT_EQ(packet.index, i + 1);
    EXPECT_EQ(packet.source_ipv4, sender.local().ipv4);
    EXPECT_EQ(packet.source_port, sender.local().port);
    EXPECT_GE(packet.host_stamp_ns, before_ns);
    EXPECT_LE(packet.host_stamp_ns, realtime_ns());
  }
  EXPECT_EQ(source.read(packet, 0ms), ReadResult::kNoData);
  (void)after_ns;

  // The kernel turns arrival stamping on lazily (a deferred static key) once a first socket
  // asks for it; until then it stamps at recvmsg. Now that it is on, stamps are arrival
  // times: earlier than the read, which happens 50 ms after the send.
  std::this_thread::sleep_for(100ms);
  for (std::uint32_t i = 100; i < 110; ++i) ASSERT_TRUE(sender.send(source.local_endpoint(), numbered_payload(i)));
  const std::int64_t sent_ns = realtime_ns();
  std::this_thread::sleep_for(50ms);
  std::int64_t previous_ns = 0;
  for (std::uint32_t i = 100; i < 110; ++i) {
    ASSERT_EQ(source.read(packet, 1s), ReadResult::kPacket);
    EXPECT_LE(packet.host_stamp_ns, sent_ns) << "kernel arrival stamp, not the read time";
    EXPECT_GE(packet.host_stamp_ns, previous_ns) << "arrival stamps follow the arrival order";
    previous_ns = packet.host_stamp_ns;
  }
  const UdpStats& stats = source.stats();
  EXPECT_EQ(stats.datagrams, 110u);
  EXPECT_EQ(stats.software_stamps, 0u) << "SO_TIMESTAMPNS stamps expected on Linux";
  EXPECT_EQ(stats.largest_batch, 32u) << "all 100 were queued: full batches";
  EXPECT_LE(stats.batches, 5u);
  EXPECT_EQ(counters.received.load(), 110u);
  EXPECT_EQ(stats.kernel_drops, 0u);
}

TEST(UdpSource, TimeoutReportsNoData) {
  velodyne::PacketCounters counters;
  UdpSource source(loopback_config(), counters);
  velodyne::RawPacket packet;
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(source.read(packet, 60ms), ReadResult::kNoData);
  const auto elapsed = std::chrono::steady_clock::now() - start;
  EXPECT_GE(elapsed, 60ms);
  EXPECT_LT(elapsed, 5s);
  EXPECT_EQ(counters.received.load(), 0u);
}

TEST(UdpSource, FiltersOnSenderAddressAndPort) {
  velodyne::PacketCounters counters;
  UdpSourceConfig config = loopback_config();
  config.source_ipv4 = *parse_ipv4("127.0.0.2");
  UdpSource source(config, counters);
  UdpSender sensor("127.0.0.2");
  UdpSender stranger("127.0.0.1");
  for (std::uint32_t i = 0; i < 20; ++i) {
    ASSERT_TRUE((i % 2 ? stranger : sensor).send(source.local_endpoint(), numbered_payload(i)));
  }
  velodyne::RawPacket packet;
  for (std::uint32_t i = 0; i < 20; i += 2) {
    ASSERT_EQ(source.read(packet, 1s), ReadResult::kPacket);
    EXPECT_EQ(packet.payload[0], i);
    EXPECT_EQ(packet.source_ipv4, *parse_ipv4("127.0.0.2"));
  }
  EXPECT_EQ(source.read(packet, 20ms), ReadResult::kNoData);
  EXPECT_EQ(counters.received.load(), 20u);
  EXPECT_EQ(counters.foreign_source.load(), 10u);

  velodyne::PacketCounters port_counters;
  UdpSourceConfig port_config = loopback_config();
  UdpSender right_port("127.0.0.1");
  port_config.source_port = right_port.local().port;
  UdpSource port_source(port_config, port_counters);
  ASSERT_TRUE(stranger.send(port_source.local_endpoint(), numbered_payload(1)));
  ASSERT_TRUE(right_port.send(port_source.local_endpoint(), numbered_payload(2)));
  ASSERT_EQ(port_source.read(packet, 1s), ReadResult::kPacket);
  EXPECT_EQ(packet.payload[0], 2);
  EXPECT_EQ(port_counters.foreign_source.load(), 1u);
}

TEST(UdpSource, ReportsTheRealSizeOfOversizeAndShortDatagrams) {
  velodyne::PacketCounters counters;
  UdpSource source(loopback_config(), counters);
  UdpSender sender;
  const auto big = numbered_payload(1, 1500);
  ASSERT_TRUE(sender.send(source.local_endpoint(), big));
  ASSERT_TRUE(sender.send(source.local_endpoint(), numbered_payload(2, 100)));
  ASSERT_TRUE(sender.send(source.local_endpoint(), {}));
  velodyne::RawPacket packet;
  ASSERT_EQ(source.read(packet, 1s), ReadResult::kPacket);
  EXPECT_EQ(packet.size, 1500u);
  EXPECT_TRUE(std::equal(packet.payload.begin(), packet.payload.end(), big.begin()));
  ASSERT_EQ(source.read(packet, 1s), ReadResult::kPacket);
  EXPECT_EQ(packet.size, 100u);
  EXPECT_TRUE(std::all_of(packet.payload.begin() + 100, packet.payload.end(), [](auto b) { return b == 0; }))
      << "no stale bytes from the previous, longer datagram";
  ASSERT_EQ(source.read(packet, 1s), ReadResult::kPacket);
  EXPECT_EQ(packet.size, 0u);
  EXPECT_EQ(source.stats().oversize, 1u);
}

TEST(UdpSource, SaysWhenTheKernelClampsTheReceiveBuffer) {
  velodyne::PacketCounters counters;
  UdpSourceConfig small = loopback_config();
  small.receive_buffer_bytes = 256 * 1024;
  UdpSource fits(small, counters);
  EXPECT_FALSE(fits.receive_buffer().clamped);
  EXPECT_GE(fits.receive_buffer().granted_bytes, 2 * 256 * 1024) << "the kernel doubles the request";
  EXPECT_TRUE(fits.warning().empty());

  const long rmem_max = fits.receive_buffer().rmem_max_bytes;
  if (rmem_max <= 0 || rmem_max > (1L << 29)) GTEST_SKIP() << "net.core.rmem_max unreadable or huge: " << rmem_max;
  UdpSourceConfig big = loopback_config();
  big.receive_buffer_bytes = static_cast<int>(rmem_max * 2);
  big.force_receive_buffer = false;
  UdpSource clamped(big, counters);
  EXPECT_TRUE(clamped.receive_buffer().clamped);
  EXPECT_EQ(clamped.receive_buffer().granted_bytes, 2 * rmem_max);
  const std::string& warning = clamped.warning();
  EXPECT_NE(warning.find("asked for " + std::to_string(rmem_max * 2) + " bytes"), std::string::npos) << warning;
  EXPECT_NE(warning.find("granted " + std::to_string(2 * rmem_max)), std::string::npos) << warning;
  EXPECT_NE(warning.find("net.core.rmem_max = " + std::to_string(rmem_max)), std::string::npos) << warning;

  big.force_receive_buffer = true;
  UdpSource forced(big, counters);
  if (!forced.receive_buffer().forced) GTEST_SKIP() << "no CAP_NET_ADMIN: SO_RCVBUFFORCE not available";
  EXPECT_FALSE(forced.receive_buffer().clamped);
  EXPECT_TRUE(forced.warning().empty());
}

TEST(UdpSource, CountsWhatTheKernelDroppedOnAFullBuffer) {
  velodyne::PacketCounters counters;
  UdpSourceConfig config = loopback_config();
  config.receive_buffer_bytes = 16 * 1024;  // a few datagrams only
  config.force_receive_buffer = false;
  UdpSource source(config, counters);
  UdpSender sender;
  for (std::uint32_t i = 0; i < 200; ++i) sender.send(source.local_endpoint(), numbered_payload(i));
  velodyne::RawPacket packet;
  std::uint64_t got = 0;
  while (source.read(packet, 20ms) == ReadResult::kPacket) ++got;
  // The kernel reports drops on the next datagram it queues.
  ASSERT_TRUE(sender.send(source.local_endpoint(), numbered_payload(200)));
  ASSERT_EQ(source.read(packet, 1s), ReadResult::kPacket);
  ++got;
  EXPECT_LT(got, 201u) << "the small buffer must have overflowed";
  EXPECT_EQ(got + source.stats().kernel_drops, 201u) << "every datagram received or counted as dropped";
  // The status thread reads PacketCounters, not the source's own stats: the drops must be there.
  EXPECT_EQ(counters.kernel_drops.load(), source.stats().kernel_drops);
}

TEST(UdpSource, JoinsAMulticastGroup) {
  velodyne::PacketCounters counters;
  UdpSourceConfig config;
  config.bind_address = "0.0.0.0";
  config.port = 0;
  config.multicast_group = "239.255.76.67";
  config.multicast_interface = "127.0.0.1";
  config.reuse_address = true;
  std::unique_ptr<UdpSource> source;
  try {
    source = std::make_unique<UdpSource>(config, counters);
  } catch (const SourceError& e) {
    GTEST_SKIP() << "multicast join refused on this host: " << e.what();
  }
  UdpSender sender;
  ASSERT_TRUE(sender.multicast_via("127.0.0.1"));
  if (!sender.send({*parse_ipv4("239.255.76.67"), source->local_endpoint().port}, numbered_payload(5))) {
    GTEST_SKIP() << "no multicast route on loopback";
  }
  velodyne::RawPacket packet;
  ASSERT_EQ(source->read(packet, 1s), ReadResult::kPacket);
  EXPECT_EQ(packet.payload[0], 5);
  EXPECT_NE(source->describe().find("group 239.255.76.67"), std::string::npos);
}

TEST(UdpSource, RefusesBadConfigurationsNamingTheProblem) {
  velodyne::PacketCounters counters;
  auto error_of = [&](const UdpSourceConfig& config) -> std::string {
    try {
      UdpSource source(config, counters);
    } catch (const SourceError& e) {
      return e.what();
    }
    return "";
  };
  UdpSourceConfig bad_address = loopback_config();
  bad_address.bind_address = "192.168.1.300";
  EXPECT_NE(error_of(bad_address).find("bind_address '192.168.1.300'"), std::string::npos);

  UdpSource taken(loopback_config(), counters);
  UdpSourceConfig same_port = loopback_config();
  same_port.port = taken.local_endpoint().port;
  const std::string in_use = error_of(same_port);
  EXPECT_NE(in_use.find("bind"), std::string::npos) << in_use;
  EXPECT_NE(in_use.find(std::to_string(same_port.port)), std::string::npos) << in_use;

  UdpSourceConfig bad_group = loopback_config();
  bad_group.multicast_group = "not-a-group";
  EXPECT_NE(error_of(bad_group).find("multicast_group 'not-a-group'"), std::string::npos);

  UdpSourceConfig zero_batch = loopback_config();
  zero_batch.batch_size = 0;
  EXPECT_NE(error_of(zero_batch).find("batch_size 0"), std::string::npos);
}

// An unbounded timeout (milliseconds::max()) must not overflow the deadline arithmetic
// (signed overflow: UBSan stops the asan build here before the fix).
TEST(UdpSource, UnboundedTimeoutStillDelivers) {
  velodyne::PacketCounters counters;
  UdpSource source(loopback_config(), counters);
  UdpSender sender;
  ASSERT_TRUE(sender.send(source.local_endpoint(), numbered_payload(7)));
  velodyne::RawPacket packet;
  ASSERT_EQ(source.read(packet, std::chrono::milliseconds::max()), ReadResult::kPacket);
  EXPECT_EQ(packet.size, 1206u);
}

// A constructor that throws never runs the destructor: every failure after socket() must
// close the socket itself (a daemon retrying a bad config would otherwise run out of fds).
TEST(UdpSource, FailedConstructionClosesTheSocket) {
  const auto open_fds = [] {
    std::size_t n = 0;
    for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator("/proc/self/fd")) ++n;
    return n;
  };
  velodyne::PacketCounters counters;
  UdpSource taken(loopback_config(), counters);
  UdpSourceConfig bad_group = loopback_config();
  bad_group.multicast_group = "not-a-group";
  UdpSourceConfig bad_interface = loopback_config();
  bad_interface.multicast_group = "239.255.0.1";
  bad_interface.multicast_interface = "nowhere";
  UdpSourceConfig port_in_use = loopback_config();
  port_in_use.port = taken.local_endpoint().port;
  const std::size_t before = open_fds();
  for (int i = 0; i < 10; ++i) {
    for (const UdpSourceConfig* config : {&bad_group, &bad_interface, &port_in_use}) {
      EXPECT_THROW({ UdpSource source(*config, counters); }, SourceError);
    }
  }
  EXPECT_EQ(open_fds(), before);
}

}  // namespace
}  // namespace saloam::source
