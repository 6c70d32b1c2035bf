// The pose and status datagrams: round trips, the documented offsets, and every kind of bad
// datagram refused with a message.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <limits>

#include "drivers/udp_pose/json_lines.hpp"
#include "drivers/udp_pose/le_bytes.hpp"
#include "drivers/udp_pose/pose_datagram.hpp"
#include "drivers/udp_pose/status_report.hpp"
#include "tests/can/scripted_poses.hpp"

namespace saloam::udp_pose {
namespace {

TEST(PoseDatagram, RoundTripIsExactForDoublesAndFloats) {
  for (int i = 0; i < 20; ++i) {
    const PoseEstimate pose = test::scripted_pose(i).pose;
    PoseDatagram d;
    encode_pose(pose, 4000000000u + static_cast<std::uint32_t>(i), 42 + i, d);
    std::string error;
    const auto m = decode_pose(d, error);
    ASSERT_TRUE(m) << error;
    EXPECT_EQ(m->sequence, 4000000000u + static_cast<std::uint32_t>(i));
    EXPECT_EQ(m->send_stamp_ns, 42 + i);
    EXPECT_EQ(m->pose.scan_sequence, pose.scan_sequence);
    EXPECT_EQ(m->pose.sensor_stamp_ns, pose.sensor_stamp_ns);
    EXPECT_EQ(m->pose.host_stamp_ns, pose.host_stamp_ns);
    EXPECT_EQ(m->pose.T_world_lidar.translation(), pose.T_world_lidar.translation());
    EXPECT_TRUE(m->pose.T_world_lidar.rotation().isApprox(pose.T_world_lidar.rotation(), 1e-12));
    EXPECT_EQ(m->pose.v_world_mps, pose.v_world_mps.cast<float>().cast<double>());
    EXPECT_EQ(m->pose.covariance_diag, pose.covariance_diag);
    EXPECT_EQ(m->pose.status, pose.status);
    EXPECT_EQ(m->pose.degenerate_axes, pose.degenerate_axes);
    EXPECT_EQ(m->pose.label_source, pose.label_source);
  }
}

TEST(PoseDatagram, Crc32IsIeee) {
  constexpr std::string_view text = "123456789";
  EXPECT_EQ(crc32_ieee({reinterpret_cast<const std::uint8_t*>(text.data()), text.size()}), 0xCBF43926u);
}

TEST(PoseDatagram, DocumentedOffsets) {
  PoseEstimate pose;
  pose.scan_sequence = 0x0102030405060708ull;
  pose.T_world_lidar.translation() = Eigen::Vector3d(1.5, -2.0, 3.25);
  pose.status = kPoseValid | kPoseDegenerate;
  pose.label_source = LabelSource::kSidecar;
  PoseDatagram d;
  encode_pose(pose, 7, 0, d);
  EXPECT_EQ(std::string(d.begin(), d.begin() + 4), "SLPD");
  EXPECT_EQ(get_le<std::uint16_t>(d, 4), 1);
  EXPECT_EQ(get_le<std::uint16_t>(d, 6), 160);
  EXPECT_EQ(get_le<std::uint32_t>(d, 8), 7u);
  EXPECT_EQ(get_le<std::uint32_t>(d, 12), 5u);
  EXPECT_EQ(d[16], 0x08);  // little-endian
  EXPECT_EQ(get_le<double>(d, 48), 1.5);
  EXPECT_EQ(get_le<double>(d, 64), 3.25);
  EXPECT_EQ(get_le<double>(d, 72), 1.0);  // qw of the identity
  EXPECT_EQ(d[153], 2);
  EXPECT_EQ(get_le<std::uint32_t>(d, 156), crc32_ieee(std::span(d).first(156)));
}

TEST(PoseDatagram, EveryBitFlipIsRefused) {
  PoseDatagram d;
  encode_pose(test::scripted_pose(3).pose, 1, 2, d);
  for (std::size_t byte = 0; byte < d.size(); ++byte) {
    auto bad = d;
    bad[byte] ^= 0x40;
    std::string error;
    EXPECT_FALSE(decode_pose(bad, error)) << "byte " << byte;
    EXPECT_FALSE(error.empty());
  }
}

TEST(PoseDatagram, BadSizesAndHeadersNameTheProblem) {
  PoseDatagram d;
  encode_pose(PoseEstimate{}, 1, 2, d);
  std::string error;
  EXPECT_FALSE(decode_pose(std::span(d).first(5), error));
  EXPECT_NE(error.find("too short"), std::string::npos) << error;
  EXPECT_FALSE(decode_pose(std::span(d).first(159), error));
  EXPECT_NE(error.find("159 bytes"), std::string::npos) << error;
  auto wrong_version = d;
  put_le<std::uint16_t>(wrong_version, 4, 2);
  EXPECT_FALSE(decode_pose(wrong_version, error));
  EXPECT_NE(error.find("version 2"), std::string::npos) << error;
  StatusDatagram status;
  encode_status(StatusReport{}, 0, status);
  EXPECT_FALSE(decode_pose(status, error)) << "a status datagram is not a pose";
  EXPECT_NE(error.find("magic"), std::string::npos) << error;
  auto bad_label = d;
  bad_label[153] = 9;
  seal_datagram(bad_label);
  EXPECT_FALSE(decode_pose(bad_label, error));
  EXPECT_NE(error.find("label source 9"), std::string::npos) << error;
}

// A datagram with a valid CRC can still carry a quaternion that is no rotation (a zero or NaN
// from a broken sender): normalising it gives NaN everywhere, so it is refused by name.
TEST(PoseDatagram, NonUnitQuaternionIsRefused) {
  PoseDatagram d;
  encode_pose(PoseEstimate{}, 1, 2, d);
  for (const double w : {0.0, 0.5, 2.0, std::numeric_limits<double>::quiet_NaN()}) {
    auto bad = d;
    put_le<double>(bad, 72, w);  // qw; x, y, z are 0 for the identity
    seal_datagram(bad);
    std::string error;
    EXPECT_FALSE(decode_pose(bad, error)) << w;
    EXPECT_NE(error.find("quaternion"), std::string::npos) << w << ": " << error;
  }
  auto slightly_off = d;
  put_le<double>(slightly_off, 72, 1.0 + 1e-7);  // rounding of a sender in float: accepted
  seal_datagram(slightly_off);
  std::string error;
  EXPECT_TRUE(decode_pose(slightly_off, error)) << error;
}

StatusReport sample_report() {
  StatusReport r;
  r.host_stamp_ns = 1'700'000'000'000'000'000;
  r.packets_per_s = 5790.5F;
  r.scans_per_s = 10.0F;
  r.latency_p50_ms = 12.25F;
  r.latency_p99_ms = 27.5F;
  r.drops = {1, 2, 3, 4, 5, 6};
  r.packets_total = 123456;
  r.scans_total = 213;
  r.poses_total = 212;
  r.pose_status = kPoseValid | kPoseMapCorrected;
  r.degenerate_axes = 0x21;
  r.label_source = LabelSource::kRules;
  r.sensor_present = true;
  r.can_open = false;
  r.can_frames_sent = 1484;
  r.can_frames_dropped = 7;
  r.udp_datagrams_sent = 424;
  r.udp_datagrams_dropped = 1;
  return r;
}

TEST(StatusDatagram, RoundTripAndRefusals) {
  const StatusReport r = sample_report();
  StatusDatagram d;
  encode_status(r, 99, d);
  EXPECT_EQ(std::string(d.begin(), d.begin() + 4), "SLST");
  std::string error;
  const auto m = decode_status(d, error);
  ASSERT_TRUE(m) << error;
  EXPECT_EQ(m->sequence, 99u);
  EXPECT_EQ(m->report.host_stamp_ns, r.host_stamp_ns);
  EXPECT_EQ(m->report.packets_per_s, r.packets_per_s);
  EXPECT_EQ(m->report.latency_p99_ms, r.latency_p99_ms);
  EXPECT_EQ(m->report.drops, r.drops);
  EXPECT_EQ(m->report.poses_total, r.poses_total);
  EXPECT_EQ(m->report.degenerate_axes, r.degenerate_axes);
  EXPECT_EQ(m->report.label_source, r.label_source);
  EXPECT_TRUE(m->report.sensor_present);
  EXPECT_FALSE(m->report.can_open);
  EXPECT_EQ(m->report.can_frames_dropped, 7u);
  EXPECT_EQ(m->report.udp_datagrams_dropped, 1u);
  for (std::size_t byte = 0; byte < d.size(); ++byte) {
    auto bad = d;
    bad[byte] ^= 0x01;
    EXPECT_FALSE(decode_status(bad, error)) << "byte " << byte;
  }
}

TEST(JsonLines, ParseAsJsonWithTheSameValues) {
  const PoseEstimate pose = test::scripted_pose(5).pose;
  JsonLineBuffer buffer;
  const auto line = format_pose_json(pose, 17, 99, buffer);
  ASSERT_EQ(line.back(), '\n');
  const auto j = nlohmann::json::parse(line);
  EXPECT_EQ(j["type"], "pose");
  EXPECT_EQ(j["seq"], 17);
  EXPECT_EQ(j["scan"], pose.scan_sequence);
  EXPECT_EQ(j["sensor_stamp_ns"], pose.sensor_stamp_ns);
  EXPECT_EQ(j["p_m"][0].get<double>(), pose.T_world_lidar.translation().x()) << "shortest round-trip formatting";
  EXPECT_EQ(j["label_source"], "sidecar");
  EXPECT_EQ(j["cov_diag"].size(), 6u);

  const auto status_line = format_status_json(sample_report(), 3, buffer);
  const auto s = nlohmann::json::parse(status_line);
  EXPECT_EQ(s["type"], "status");
  EXPECT_EQ(s["drops"]["mapping"], 5);
  EXPECT_EQ(s["latency_p99_ms"].get<double>(), 27.5);
  EXPECT_EQ(s["sensor_present"], true);
  EXPECT_EQ(s["label_source"], "rules");
}

// JSON has no NaN: an unknown covariance (NaN, as the CAN packer also expects) or an undefined
// latency must still give a line that parses, with null in its place.
TEST(JsonLines, NonFiniteNumbersAreNull) {
  PoseEstimate pose = test::scripted_pose(2).pose;
  pose.covariance_diag[0] = std::numeric_limits<float>::quiet_NaN();
  pose.covariance_diag[5] = std::numeric_limits<float>::infinity();
  pose.v_world_mps.y() = -std::numeric_limits<double>::infinity();
  JsonLineBuffer buffer;
  const auto j = nlohmann::json::parse(format_pose_json(pose, 1, 2, buffer));
  EXPECT_TRUE(j["cov_diag"][0].is_null());
  EXPECT_TRUE(j["cov_diag"][5].is_null());
  EXPECT_EQ(j["cov_diag"][1].get<float>(), pose.covariance_diag[1]);
  EXPECT_TRUE(j["v_mps"][1].is_null());
  EXPECT_EQ(j["v_mps"][0].get<double>(), pose.v_world_mps.x());

  StatusReport report = sample_report();
  report.latency_p50_ms = std::numeric_limits<float>::quiet_NaN();
  const auto s = nlohmann::json::parse(format_status_json(report, 4, buffer));
  EXPECT_TRUE(s["latency_p50_ms"].is_null());
  EXPECT_EQ(s["latency_p99_ms"].get<double>(), 27.5);
}

}  // namespace
}  // namespace saloam::udp_pose
