// PcapWriter: the bytes it writes (file and record headers, link headers, IPv4/UDP headers and
// checksums), its errors, and an independent check of its files by tshark when installed.

#include <gtest/gtest.h>

#include <pcap/pcap.h>

#include <cstdio>
#include <sstream>

#include "drivers/source/pcap_writer.hpp"
#include "tests/source/source_fixtures.hpp"

namespace saloam::source {
namespace {

using test::numbered_payload;
using test::read_bytes;
using test::ScratchDir;

std::uint32_t le32(const std::vector<std::uint8_t>& b, std::size_t at) {
  return std::uint32_t{b[at]} | std::uint32_t{b[at + 1]} << 8 | std::uint32_t{b[at + 2]} << 16 | std::uint32_t{b[at + 3]} << 24;
}
std::uint16_t be16(const std::vector<std::uint8_t>& b, std::size_t at) {
  return static_cast<std::uint16_t>(b[at] << 8 | b[at + 1]);
}
std::uint32_t be32(const std::vector<std::uint8_t>& b, std::size_t at) {
  return std::uint32_t{be16(b, at)} << 16 | be16(b, at + 2);
}

constexpr std::size_t kFileHeader = 24;
constexpr std::size_t kRecordHeader = 16;
const UdpEndpoint kSensor{0xC0A801C9, 2368};  // 192.168.1.201
const UdpEndpoint kHost{0xFFFFFFFF, 2368};

TEST(InternetChecksum, MatchesTheTextbookExample) {
  // IPv4 header with a zero checksum field; its checksum is 0xB861.
  const std::vector<std::uint8_t> header = {0x45, 0x00, 0x00, 0x73, 0x00, 0x00, 0x40, 0x00, 0x40, 0x11,
                                            0x00, 0x00, 0xC0, 0xA8, 0x00, 0x01, 0xC0, 0xA8, 0x00, 0xC7};
  EXPECT_EQ(internet_checksum_finish(internet_checksum_add(0, header)), 0xB861);
  // Odd length: the last byte is padded with zero.
  const std::vector<std::uint8_t> odd = {0x01, 0x02, 0x03};
  EXPECT_EQ(internet_checksum_finish(internet_checksum_add(0, odd)), static_cast<std::uint16_t>(~(0x0102 + 0x0300)));
}

TEST(PcapWriter, WritesAClassicMicrosecondPcapOfEthernetUdpFrames) {
  ScratchDir dir;
  const auto path = dir / "eth.pcap";
  const auto payload = numbered_payload(7);
  {
    PcapWriter writer(path);
    EXPECT_EQ(writer.link_type(), DLT_EN10MB);
    writer.write_udp(1'355'263'594'123'456'789, kSensor, kHost, payload);
    writer.close();
    EXPECT_EQ(writer.frames_written(), 1u);
  }
  const auto b = read_bytes(path);
  ASSERT_EQ(b.size(), kFileHeader + kRecordHeader + 14 + 20 + 8 + payload.size());
  EXPECT_EQ(le32(b, 0), 0xA1B2C3D4u);  // microsecond magic
  EXPECT_EQ(le32(b, 16), 65535u);      // snaplen
  EXPECT_EQ(le32(b, 20), 1u);          // LINKTYPE_ETHERNET
  EXPECT_EQ(le32(b, 24), 1'355'263'594u);
  EXPECT_EQ(le32(b, 28), 123'456u) << "ns truncated to us";
  EXPECT_EQ(le32(b, 32), 14u + 20 + 8 + 1206);  // caplen
  EXPECT_EQ(le32(b, 36), 14u + 20 + 8 + 1206);  // len

  const std::size_t eth = kFileHeader + kRecordHeader;
  EXPECT_EQ(std::vector<std::uint8_t>(b.begin() + eth, b.begin() + eth + 6), std::vector<std::uint8_t>(6, 0xFF));
  EXPECT_EQ(be16(b, eth + 12), 0x0800);
  const std::size_t ip = eth + 14;
  EXPECT_EQ(b[ip], 0x45);
  EXPECT_EQ(be16(b, ip + 2), 20 + 8 + 1206);
  EXPECT_EQ(b[ip + 9], 17);
  EXPECT_EQ(be32(b, ip + 12), kSensor.ipv4);
  EXPECT_EQ(be32(b, ip + 16), kHost.ipv4);
  // A header with a correct checksum sums to 0xFFFF, i.e. finishes to 0.
  EXPECT_EQ(internet_checksum_finish(internet_checksum_add(0, std::span(b).subspan(ip, 20))), 0);
  const std::size_t udp = ip + 20;
  EXPECT_EQ(be16(b, udp), 2368);
  EXPECT_EQ(be16(b, udp + 2), 2368);
  EXPECT_EQ(be16(b, udp + 4), 8 + 1206);
  std::uint32_t sum = internet_checksum_add(0, std::span(b).subspan(ip + 12, 8));
  sum += 17u + 8 + 1206;
  EXPECT_EQ(internet_checksum_finish(internet_checksum_add(sum, std::span(b).subspan(udp, 8 + 1206))), 0);
  EXPECT_TRUE(std::equal(payload.begin(), payload.end(), b.begin() + udp + 8));
}

TEST(PcapWriter, NanosecondFilesKeepNanoseconds) {
  ScratchDir dir;
  const auto path = dir / "ns.pcap";
  PcapWriter writer(path, {.nanosecond_stamps = true});
  writer.write_udp(5'000'000'123, kSensor, kHost, numbered_payload(1, 10));
  writer.close();
  const auto b = read_bytes(path);
  EXPECT_EQ(le32(b, 0), 0xA1B23C4Du);
  EXPECT_EQ(le32(b, 24), 5u);
  EXPECT_EQ(le32(b, 28), 123u);
}

TEST(PcapWriter, PadsShortEthernetFramesAndTagsVlans) {
  ScratchDir dir;
  const auto path = dir / "vlan.pcap";
  PcapWriter writer(path, {.vlan_tags = {{0x88A8, 100, 0}, {0x8100, 42, 5}}});
  writer.write_udp(0, kSensor, kHost, numbered_payload(1, 2));
  writer.close();
  const auto b = read_bytes(path);
  // 14 + 2 tags + 20 + 8 + 2 = 52 bytes, padded to the Ethernet minimum of 60.
  ASSERT_EQ(le32(b, 32), 60u);
  ASSERT_EQ(b.size(), kFileHeader + kRecordHeader + 60);
  const std::size_t eth = kFileHeader + kRecordHeader;
  EXPECT_EQ(be16(b, eth + 12), 0x88A8);
  EXPECT_EQ(be16(b, eth + 14), 100);
  EXPECT_EQ(be16(b, eth + 16), 0x8100);
  EXPECT_EQ(be16(b, eth + 18), (5 << 13) | 42);
  EXPECT_EQ(be16(b, eth + 20), 0x0800);
  EXPECT_EQ(be16(b, eth + 22 + 2), 20 + 8 + 2) << "IPv4 total length excludes the padding";
  for (std::size_t i = eth + 52; i < eth + 60; ++i) EXPECT_EQ(b[i], 0) << i;
}

TEST(PcapWriter, WritesCookedAndRawLinkHeaders) {
  ScratchDir dir;
  const auto payload = numbered_payload(3, 100);
  struct Case {
    LinkLayer link;
    std::uint32_t linktype;  // LINKTYPE_ value in the file
    std::size_t link_bytes;
    std::size_t protocol_at;  // ethertype offset, or SIZE_MAX
  };
  for (const Case& c : {Case{LinkLayer::kLinuxSll, 113, 16, 14}, Case{LinkLayer::kLinuxSll2, 276, 20, 0},
                        Case{LinkLayer::kRawIp, 101, 0, SIZE_MAX}, Case{LinkLayer::kIpv4, 228, 0, SIZE_MAX}}) {
    const auto path = dir / ("link" + std::to_string(c.linktype) + ".pcap");
    PcapWriter writer(path, {.link = c.link});
    writer.write_udp(0, kSensor, kHost, payload);
    writer.close();
    const auto b = read_bytes(path);
    EXPECT_EQ(le32(b, 20), c.linktype);
    const std::size_t frame = kFileHeader + kRecordHeader;
    EXPECT_EQ(le32(b, 32), c.link_bytes + 20 + 8 + 100) << c.linktype;
    if (c.protocol_at != SIZE_MAX) {
      EXPECT_EQ(be16(b, frame + c.protocol_at), 0x0800) << c.linktype;
    }
    EXPECT_EQ(b[frame + c.link_bytes], 0x45) << c.linktype;
  }
}

TEST(PcapWriter, RefusesBadConfigurationsAndUnwritablePaths) {
  ScratchDir dir;
  try {
    PcapWriter writer(dir / "missing-dir" / "x.pcap");
    FAIL() << "expected PcapWriteError";
  } catch (const PcapWriteError& e) {
    EXPECT_NE(std::string(e.what()).find("missing-dir/x.pcap"), std::string::npos) << e.what();
  }
  EXPECT_THROW(PcapWriter(dir / "a.pcap", {.vlan_tags = {{}, {}, {}}}), PcapWriteError);
  EXPECT_THROW(PcapWriter(dir / "b.pcap", {.link = LinkLayer::kLinuxSll, .vlan_tags = {{}}}), PcapWriteError);
  PcapWriter writer(dir / "c.pcap");
  EXPECT_THROW(writer.write_udp(0, kSensor, kHost, std::vector<std::uint8_t>(65508)), PcapWriteError);
  EXPECT_THROW(writer.write_udp(-1, kSensor, kHost, numbered_payload(1)), PcapWriteError);
  writer.close();
  EXPECT_THROW(writer.write_udp(0, kSensor, kHost, numbered_payload(1)), PcapWriteError);
}

// A full disk shows when the buffered frames are flushed: close() must say so, naming the file
// and the frame count, not leave a silently short capture. /dev/full fails every write.
TEST(PcapWriter, AFullDiskIsAnErrorOnClose) {
  if (!std::filesystem::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  PcapWriter writer("/dev/full");
  for (std::uint32_t i = 0; i < 10; ++i) writer.write_udp(i * 1000, kSensor, kHost, numbered_payload(i));
  try {
    writer.close();
    ADD_FAILURE() << "a full disk went unnoticed";
  } catch (const PcapWriteError& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/full: write failed after 10 frames"), std::string::npos) << e.what();
  }
}

// ---- independent check: tshark must decode our files with valid checksums ----

std::string run(const std::string& command) {
  std::string out;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) return out;
  char buffer[4096];
  std::size_t n = 0;
  while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) out.append(buffer, n);
  ::pclose(pipe);
  return out;
}

bool have_tshark() { return run("command -v tshark").find("tshark") != std::string::npos; }

std::vector<std::string> tshark_lines(const std::filesystem::path& path) {
  const std::string out = run("tshark -r '" + path.string() +
                              "' -o ip.check_checksum:TRUE -o udp.check_checksum:TRUE -T fields -E separator=, "
                              "-e ip.src -e udp.srcport -e ip.dst -e udp.dstport -e udp.length -e ip.checksum.status "
                              "-e udp.checksum.status -e vlan.id -e ieee8021ad.id 2>/dev/null");
  std::vector<std::string> lines;
  std::istringstream in(out);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

TEST(PcapWriter, TsharkDecodesEveryLinkLayerWithGoodChecksums) {
  if (!have_tshark()) GTEST_SKIP() << "tshark not installed (tools/install-deps.sh installs it)";
  ScratchDir dir;
  struct Case {
    std::string name;
    LinkLayer link;
    std::vector<VlanTag> tags;
    std::string tag_ids;  // tshark's vlan.id (802.1Q), ieee8021ad.id (802.1ad S-tag)
  };
  // Filled one by one: GCC 12 warns falsely (maybe-uninitialized) on an initializer list here.
  std::vector<Case> cases;
  cases.push_back({"ethernet", LinkLayer::kEthernet, {}, ","});
  cases.push_back({"vlan", LinkLayer::kEthernet, {{0x8100, 42, 0}}, "42,"});
  cases.push_back({"qinq", LinkLayer::kEthernet, {{0x88A8, 100, 0}, {0x8100, 42, 3}}, "42,100"});
  cases.push_back({"sll", LinkLayer::kLinuxSll, {}, ","});
  cases.push_back({"sll2", LinkLayer::kLinuxSll2, {}, ","});
  cases.push_back({"raw", LinkLayer::kRawIp, {}, ","});
  cases.push_back({"ipv4", LinkLayer::kIpv4, {}, ","});
  for (const Case& c : cases) {
    const auto path = dir / (c.name + ".pcap");
    PcapWriterConfig config;
    config.link = c.link;
    config.vlan_tags = c.tags;
    PcapWriter writer(path, config);
    for (std::uint32_t i = 0; i < 3; ++i) {
      writer.write_udp(1'000'000'000 + i * 1'000'000, kSensor, {0x7F000001, 2368}, numbered_payload(i, 1206 + i));
    }
    writer.write_udp(2'000'000'000, {0x0A000001, 8308}, {0x7F000001, 8308}, numbered_payload(9, 1));
    writer.close();
    const auto lines = tshark_lines(path);
    ASSERT_EQ(lines.size(), 4u) << c.name;
    for (std::uint32_t i = 0; i < 3; ++i) {
      // Checksum status 1 = good.
      EXPECT_EQ(lines[i], "192.168.1.201,2368,127.0.0.1,2368," + std::to_string(8 + 1206 + i) + ",1,1," + c.tag_ids)
          << c.name << " frame " << i + 1;
    }
    EXPECT_EQ(lines[3], "10.0.0.1,8308,127.0.0.1,8308,9,1,1," + c.tag_ids) << c.name;
  }
}

}  // namespace
}  // namespace saloam::source
