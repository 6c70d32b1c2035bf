// Decoder: the real HDL-32E fixture packet, bad input with exact counters, dual-return flags,
// return mode from the packet, range limits, VLP-16 azimuth interpolation.

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>

#include "drivers/velodyne/decoder.hpp"
#include "drivers/velodyne/encoder.hpp"
#include "tests/velodyne/velodyne_test_util.hpp"

namespace saloam::velodyne {
namespace {

RawPacket read_packet_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  RawPacket packet;
  packet.size = static_cast<std::uint32_t>(bytes.size());
  std::copy_n(bytes.begin(), std::min(bytes.size(), kPacketBytes), packet.payload.begin());
  return packet;
}

// Values asserted by foxglove/velodyne-cloud's own test and re-checked in ../shared/data/README.md.
TEST(Decoder, FoxgloveHdl32ePacket) {
  SALOAM_REQUIRE_DATA(packet_path, "packet_hdl32e_foxglove/HDL32E_PACKET1.bin");
  SALOAM_REQUIRE_DATA(calibration_path, "calib_ros_velodyne/32db.yaml");
  const RawPacket packet = read_packet_file(packet_path);
  ASSERT_EQ(packet.size, kPacketBytes);
  PacketFields fields;
  read_packet_fields(packet.payload, fields);
  EXPECT_EQ(fields.stamp_us, 757034951U);
  EXPECT_EQ(fields.factory_1204, 0x37);
  EXPECT_EQ(fields.factory_1205, 0x21);
  for (const BlockFields& block : fields.blocks) EXPECT_EQ(block.bank_id, 0xEEFF);
  EXPECT_EQ(fields.blocks[0].azimuth_cdeg, 22288);
  EXPECT_EQ(fields.blocks[0].distance[0], 1230);
  EXPECT_EQ(fields.blocks[0].intensity[0], 9);
  EXPECT_EQ(fields.blocks[0].distance[1], 2537);
  EXPECT_EQ(fields.blocks[0].intensity[1], 4);

  const Calibration calibration = load_calibration(calibration_path);
  Decoder decoder(Model::kHdl32e, ReturnMode::kLast, calibration);  // the packet's 0x37 wins
  PacketCounters counters;
  DecodedPacket decoded;
  ASSERT_EQ(decoder.decode(packet, decoded, counters), PacketStatus::kAccepted);
  EXPECT_EQ(decoded.return_mode, ReturnMode::kStrongest);
  EXPECT_EQ(decoded.device_stamp_us, 757034951U);
  EXPECT_EQ(decoded.first_firing_offset_ns, 0);
  EXPECT_EQ(decoded.firing_count, 12);
  int expected_points = 0;
  for (const BlockFields& block : fields.blocks) {
    for (const std::uint16_t d : block.distance) expected_points += (d != 0 && d * 0.002 >= 0.9) ? 1 : 0;
  }
  EXPECT_EQ(decoded.point_count, expected_points);
  // 32db.yaml has no corrections for laser 0/1 but the vertical angle: range = raw x 2 mm.
  const LidarPoint& p0 = decoded.points[0];
  EXPECT_EQ(p0.block, 0);
  EXPECT_EQ(p0.channel, 0);
  EXPECT_EQ(p0.laser_id, 0);
  EXPECT_EQ(p0.azimuth_cdeg, 22288);
  EXPECT_FLOAT_EQ(p0.range_m, 2.46F);
  EXPECT_FLOAT_EQ(p0.intensity, 9.0F);
  EXPECT_EQ(p0.time_offset_ns, 0U);
  EXPECT_EQ(p0.ring, calibration.ring[0]);
  const LidarPoint& p1 = decoded.points[1];
  EXPECT_EQ(p1.channel, 1);
  EXPECT_FLOAT_EQ(p1.range_m, 5.074F);
  EXPECT_FLOAT_EQ(p1.intensity, 4.0F);
  EXPECT_EQ(p1.time_offset_ns, 1152U);  // HDL-32E: 1.152 us per laser
  EXPECT_EQ(counters.accepted.load(), 1U);
}

struct Hdl64eFixture : ::testing::Test {
  Calibration calibration = test_util::nominal_calibration();
  PacketEncoder encoder{Model::kHdl64eS2, ReturnMode::kStrongest, calibration};
  Decoder decoder{Model::kHdl64eS2, ReturnMode::kStrongest, calibration};
  PacketCounters counters;
  DecodedPacket decoded;

  RawPacket good_packet() {
    RawPacket packet;
    encoder.encode(test_util::random_firings(6, 1000, 17, 9), 1000, packet);
    return packet;
  }
};

TEST_F(Hdl64eFixture, WrongSizesAreCountedAndSkipped) {
  RawPacket packet = good_packet();
  for (const std::uint32_t size : {0U, 1U, 512U, 1205U, 1207U, 1248U, 65507U}) {
    packet.size = size;
    EXPECT_EQ(decoder.decode(packet, decoded, counters), PacketStatus::kWrongSize) << size;
    EXPECT_EQ(decoded.point_count, 0);
  }
  EXPECT_EQ(counters.wrong_size.load(), 7U);
  EXPECT_EQ(counters.accepted.load(), 0U);
  packet.size = kPacketBytes;
  EXPECT_EQ(decoder.decode(packet, decoded, counters), PacketStatus::kAccepted);
  EXPECT_GT(decoded.point_count, 300);
  EXPECT_EQ(counters.accepted.load(), 1U);
}

TEST_F(Hdl64eFixture, BankIdsAndAzimuthsAreValidated) {
  const RawPacket good = good_packet();
  // Block 3 must be a lower block (FF DD): an upper id there is refused, as is a 32E-style
  // all-upper packet, a zero id and a random one.
  for (const std::array<std::uint8_t, 2> id : {std::array<std::uint8_t, 2>{0xFF, 0xEE}, {0x00, 0x00}, {0x12, 0x34}}) {
    RawPacket packet = good;
    packet.payload[3 * kBlockBytes] = id[0];
    packet.payload[3 * kBlockBytes + 1] = id[1];
    EXPECT_EQ(decoder.decode(packet, decoded, counters), PacketStatus::kBadBankId);
    EXPECT_EQ(decoded.point_count, 0);
  }
  RawPacket azimuth = good;
  azimuth.payload[5 * kBlockBytes + 2] = 0xA1;  // 36001 = 0x8CA1
  azimuth.payload[5 * kBlockBytes + 3] = 0x8C;
  EXPECT_EQ(decoder.decode(azimuth, decoded, counters), PacketStatus::kBadAzimuth);
  // 36000 is how real sensors sometimes write 0 deg: accepted, read as 0.
  RawPacket full_turn = good;
  full_turn.payload[4 * kBlockBytes + 2] = 0xA0;  // 36000 = 0x8CA0
  full_turn.payload[4 * kBlockBytes + 3] = 0x8C;
  full_turn.payload[5 * kBlockBytes + 2] = 0xA0;
  full_turn.payload[5 * kBlockBytes + 3] = 0x8C;
  EXPECT_EQ(decoder.decode(full_turn, decoded, counters), PacketStatus::kAccepted);
  EXPECT_EQ(decoded.firings[2].azimuth_cdeg, 0);
  counters.accepted.store(0);
  EXPECT_EQ(counters.bad_bank_id.load(), 3U);
  EXPECT_EQ(counters.bad_azimuth.load(), 1U);
  EXPECT_EQ(counters.accepted.load(), 0U);
}

TEST_F(Hdl64eFixture, GarbagePayloadsNeverCrash) {
  std::uint32_t x = 7;
  RawPacket packet;
  packet.size = kPacketBytes;
  int accepted = 0;
  for (int trial = 0; trial < 200; ++trial) {
    for (auto& byte : packet.payload) {
      x = x * 1664525U + 1013904223U;
      byte = static_cast<std::uint8_t>(x >> 24);
    }
    if (trial % 2 == 0) {  // half of them with valid ids and azimuths, garbage returns
      for (int b = 0; b < kBlocksPerPacket; ++b) {
        packet.payload[static_cast<std::size_t>(b * kBlockBytes)] = 0xFF;
        packet.payload[static_cast<std::size_t>(b * kBlockBytes + 1)] = b % 2 ? 0xDD : 0xEE;
        packet.payload[static_cast<std::size_t>(b * kBlockBytes + 3)] &= 0x7F;  // < 32768
        if (packet.payload[static_cast<std::size_t>(b * kBlockBytes + 3)] >= 0x8C) packet.payload[static_cast<std::size_t>(b * kBlockBytes + 3)] = 0x10;
      }
    }
    if (decoder.decode(packet, decoded, counters) == PacketStatus::kAccepted) ++accepted;
    EXPECT_LE(decoded.point_count, kMaxPointsPerPacket);
  }
  EXPECT_EQ(accepted, 100);
  EXPECT_EQ(counters.accepted.load() + counters.bad_bank_id.load() + counters.bad_azimuth.load(), 200U);
}

TEST(DecoderConstruction, RefusesMismatchedCalibrationAndModes) {
  const Calibration cal64 = test_util::nominal_calibration();
  EXPECT_THROW(Decoder(Model::kHdl32e, ReturnMode::kStrongest, cal64), CalibrationError);
  EXPECT_THROW(Decoder(Model::kHdl64eS2, ReturnMode::kDual, cal64), std::invalid_argument);
  EXPECT_THROW((void)parse_model("hdl64e"), std::invalid_argument);
  try {
    (void)parse_model("vlp-16");
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("\"vlp16\""), std::string::npos) << e.what();
  }
  EXPECT_EQ(parse_model("hdl64e-s2.1"), Model::kHdl64eS21);
  EXPECT_EQ(parse_return_mode("dual"), ReturnMode::kDual);
  EXPECT_THROW((void)parse_return_mode("both"), std::invalid_argument);
}

TEST(DecoderDual, DuplicateReturnsAreFlaggedOnTheStrongestCopy) {
  const Calibration cal = test_util::nominal_calibration("hdl64e_s3_nominal.yaml");
  auto firings = test_util::random_firings(3, 500, 18, 11, 30000);
  // Firing 1: lasers 0-9 (upper) and 32-41 (lower) report the same last and strongest return.
  for (int c = 0; c < 10; ++c) {
    firings[1].blocks[2][static_cast<std::size_t>(c)] = firings[1].blocks[0][static_cast<std::size_t>(c)];
    firings[1].blocks[3][static_cast<std::size_t>(c)] = firings[1].blocks[1][static_cast<std::size_t>(c)];
  }
  const DecodedPacket decoded = test_util::encode_and_decode(Model::kHdl64eS3, ReturnMode::kDual, cal, firings, 5000);
  int flagged = 0;
  for (int i = 0; i < decoded.point_count; ++i) {
    const LidarPoint& p = decoded.points[static_cast<std::size_t>(i)];
    const bool second = p.block % 4 >= 2;
    EXPECT_EQ(p.return_id, second ? ReturnId::kStrongest : ReturnId::kLast);
    const bool duplicate = (p.flags & kPointDuplicateReturn) != 0;
    if (duplicate) ++flagged;
    const bool expected = second && p.block / 4 == 1 && p.channel < 10 &&
                          firings[1].blocks[p.block % 2][p.channel].distance * 0.002 + 1.4 > 0.9;
    EXPECT_EQ(duplicate, expected) << "block " << int(p.block) << " channel " << int(p.channel);
  }
  EXPECT_GT(flagged, 10);
  EXPECT_EQ(decoded.firing_count, 3);
  EXPECT_EQ(decoded.firings[1].time_offset_ns, 57600U);
}

TEST(DecoderModes, PacketReturnByteAndRangeLimits) {
  SALOAM_REQUIRE_DATA(path, "calib_ros_velodyne/32db.yaml");
  const Calibration cal = load_calibration(path);
  PacketEncoder dual_encoder(Model::kHdl32e, ReturnMode::kDual, cal);
  RawPacket packet;
  auto firings = test_util::random_firings(6, 0, 30, 2);
  firings[0].blocks[0][0].distance = 449;  // 0.898 m: below the 0.9 m default minimum
  firings[0].blocks[0][1].distance = 450;  // 0.900 m: kept
  dual_encoder.encode(firings, 0, packet);
  PacketCounters counters;
  DecodedPacket decoded;
  Decoder follows(Model::kHdl32e, ReturnMode::kStrongest, cal);
  ASSERT_EQ(follows.decode(packet, decoded, counters), PacketStatus::kAccepted);
  EXPECT_EQ(decoded.return_mode, ReturnMode::kDual);
  EXPECT_EQ(decoded.firing_count, 6);
  EXPECT_EQ(decoded.points[0].channel, 1);
  EXPECT_EQ(decoded.points[0].return_id, ReturnId::kLast);
  DecoderConfig config;
  config.follow_packet_return_mode = false;
  config.min_range_m = 0.0F;
  config.max_range_m = 50.0F;
  Decoder fixed(Model::kHdl32e, ReturnMode::kStrongest, cal, config);
  ASSERT_EQ(fixed.decode(packet, decoded, counters), PacketStatus::kAccepted);
  EXPECT_EQ(decoded.return_mode, ReturnMode::kStrongest);
  EXPECT_EQ(decoded.firing_count, 12);
  EXPECT_EQ(decoded.points[0].channel, 0);
  for (int i = 0; i < decoded.point_count; ++i) EXPECT_LE(decoded.points[static_cast<std::size_t>(i)].range_m, 50.0F);
}

// VLP-16 (ROS unpack_vlp16): laser azimuths advance within a block in proportion to firing
// time: channel 16 + l fires 55.296 + 2.304 l us into the 110.592 us block.
TEST(DecoderModes, Vlp16AzimuthInterpolation) {
  SALOAM_REQUIRE_DATA(path, "calib_ros_velodyne/VLP16db.yaml");
  const Calibration cal = load_calibration(path);
  std::vector<FiringData> firings(12);
  for (int f = 0; f < 12; ++f) {
    firings[static_cast<std::size_t>(f)].azimuth_cdeg = static_cast<std::uint16_t>((35900 + 40 * f) % 36000);
    for (auto& r : firings[static_cast<std::size_t>(f)].blocks[0]) r = {2500, 10};
  }
  const DecodedPacket decoded = test_util::encode_and_decode(Model::kVlp16, ReturnMode::kStrongest, cal, firings);
  ASSERT_EQ(decoded.point_count, 12 * 32);
  const SensorGeometry g(cal);
  // Block 2 (azimuth 359.80 deg; the next block wraps to 0.20 deg, a step of 40), channel 20 =
  // laser 4 of the second sequence: 40 x (55.296 + 9.216) / 110.592 = 23.33 -> 23 cdeg, and
  // 35980 + 23 wraps to 3.
  const LidarPoint& p = decoded.points[2 * 32 + 20];
  EXPECT_EQ(p.azimuth_cdeg, 35980);
  EXPECT_EQ(p.laser_id, 4);
  const PointXyz expected = g.point(4, 3, 2500);
  EXPECT_FLOAT_EQ(p.x_m, expected.x_m);
  EXPECT_FLOAT_EQ(p.y_m, expected.y_m);
  // The last block reuses the previous step.
  const LidarPoint& last = decoded.points[11 * 32 + 31];
  const auto shift = static_cast<int>(std::lround(40.0 * (55296 + 15 * 2304) / 110592.0));
  const PointXyz expected_tail = g.point(15, static_cast<std::uint16_t>(firings[11].azimuth_cdeg + shift), 2500);
  EXPECT_FLOAT_EQ(last.x_m, expected_tail.x_m);
  EXPECT_FLOAT_EQ(last.y_m, expected_tail.y_m);
}

}  // namespace
}  // namespace saloam::velodyne
