// Pose -> frames, decoded back through the DBC (drivers/can/dbc.hpp reading config/saloam.dbc,
// not the packer's constants): values within one resolution step, E2E fields right,
// saturation instead of wrap-around.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "drivers/can/dbc.hpp"
#include "drivers/can/e2e.hpp"
#include "drivers/can/pose_frames.hpp"
#include "tests/can/scripted_poses.hpp"

namespace saloam::can {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

const Dbc& dbc() {
  static const Dbc parsed = parse_dbc(builtin_dbc(), "builtin saloam.dbc");
  return parsed;
}

double value(const CanFrame& frame, const char* name) {
  const DbcMessage* message = dbc().message(frame.id);
  EXPECT_NE(message, nullptr) << "id 0x" << std::hex << frame.id;
  const DbcSignal* signal = message ? message->signal(name) : nullptr;
  EXPECT_NE(signal, nullptr) << name;
  return signal ? signal->physical(std::span(frame.data).first(frame.length)) : NAN;
}

double angle_diff_deg(double a, double b) { return std::abs(std::remainder(a - b, 360.0)); }

TEST(PoseFrames, RollPitchYawInvertsZyx) {
  for (int i = 0; i < 20; ++i) {
    const auto s = test::scripted_pose(i);
    const Eigen::Vector3d rpy = roll_pitch_yaw(s.pose.T_world_lidar.rotation()) * kRadToDeg;
    EXPECT_NEAR(rpy[0], s.roll_deg, 1e-9);
    EXPECT_NEAR(rpy[1], s.pitch_deg, 1e-9);
    EXPECT_LT(angle_diff_deg(rpy[2], s.yaw_deg), 1e-9);
  }
}

TEST(PoseFrames, ClassicDecodesThroughTheDbc) {
  FrameIds ids;
  for (int i = 0; i < 30; ++i) {
    const auto s = test::scripted_pose(i);
    const auto& p = s.pose;
    std::array<CanFrame, kClassicMessageCount> frames;
    const auto counter = static_cast<std::uint8_t>(i % kP01CounterModulo);
    pack_classic(p, ids, counter, frames);
    for (std::size_t m = 0; m < frames.size(); ++m) {
      const auto& f = frames[m];
      ASSERT_EQ(f.id, 0x300u + m);
      ASSERT_EQ(f.length, 8);
      ASSERT_FALSE(f.fd);
      const DbcMessage* message = dbc().message(f.id);
      ASSERT_NE(message, nullptr);
      ASSERT_EQ(message->e2e_profile, "P01");
      ASSERT_TRUE(message->e2e_data_id.has_value());
      EXPECT_EQ(*message->e2e_data_id, ids.data_id_base + m);
      const auto payload = std::span<const std::uint8_t>(f.data).first(8);
      EXPECT_EQ(f.data[0], e2e_p01_crc(payload, *message->e2e_data_id)) << message->name;
      EXPECT_EQ(e2e_p01_counter(payload), counter) << "every frame of a pose carries the same counter";
    }
    const auto& t = p.T_world_lidar.translation();
    EXPECT_EQ(value(frames[0], "PoseSeq"), static_cast<double>(p.scan_sequence & 0xFFFF));
    EXPECT_EQ(value(frames[0], "LabelSource"), static_cast<double>(p.label_source));
    EXPECT_EQ(value(frames[0], "PoseValid"), (p.status & kPoseValid) ? 1.0 : 0.0);
    EXPECT_EQ(value(frames[0], "MappingLagging"), (p.status & kPoseMappingLagging) ? 1.0 : 0.0);
    EXPECT_EQ(value(frames[0], "DegenYaw"), (p.degenerate_axes >> 5) & 1);
    EXPECT_EQ(value(frames[0], "DegenX"), p.degenerate_axes & 1);
    EXPECT_NEAR(value(frames[0], "YawStdDev"), std::min(5.1, std::sqrt(p.covariance_diag[5]) * kRadToDeg), 0.02);
    EXPECT_EQ(value(frames[1], "SensorTime"), std::round(p.sensor_stamp_ns / 1000.0));
    const char* pos[] = {"PosX", "PosY", "PosZ"};
    const char* vel[] = {"VelX", "VelY", "VelZ"};
    const char* rate[] = {"RateX", "RateY", "RateZ"};
    for (int axis = 0; axis < 3; ++axis) {
      EXPECT_NEAR(value(frames[2 + axis], pos[axis]), t[axis], 0.0005 + 1e-9);
      EXPECT_NEAR(value(frames[2 + axis], vel[axis]), p.v_world_mps[axis], 0.005 + 1e-9);
      EXPECT_NEAR(value(frames[6], rate[axis]), p.w_lidar_radps[axis] * kRadToDeg, 0.005 + 1e-9);
    }
    EXPECT_NEAR(value(frames[5], "Roll"), s.roll_deg, 0.005 + 1e-9);
    EXPECT_NEAR(value(frames[5], "Pitch"), s.pitch_deg, 0.005 + 1e-9);
    EXPECT_LT(angle_diff_deg(value(frames[5], "Yaw"), s.yaw_deg), 0.005 + 1e-9);
  }
}

TEST(PoseFrames, FdDecodesThroughTheDbc) {
  FrameIds ids;
  for (int i = 0; i < 30; ++i) {
    const auto s = test::scripted_pose(i);
    const auto& p = s.pose;
    const CanFrame f = pack_fd(p, ids, static_cast<std::uint8_t>(250 + i));
    ASSERT_TRUE(f.fd);
    ASSERT_TRUE(f.bit_rate_switch);
    ASSERT_EQ(f.length, 64);
    const DbcMessage* message = dbc().message(f.id);
    ASSERT_NE(message, nullptr);
    ASSERT_TRUE(message->fd);
    ASSERT_EQ(message->e2e_profile, "P05");
    const auto payload = std::span<const std::uint8_t>(f.data);
    const std::uint16_t crc = static_cast<std::uint16_t>(f.data[0] | f.data[1] << 8);
    EXPECT_EQ(crc, e2e_p05_crc(payload, *message->e2e_data_id));
    EXPECT_EQ(e2e_p05_counter(payload), static_cast<std::uint8_t>(250 + i)) << "wraps at 256";
    EXPECT_EQ(value(f, "PoseSeq"), static_cast<double>(p.scan_sequence));
    EXPECT_EQ(value(f, "SensorTime"), std::round(p.sensor_stamp_ns / 1000.0));
    EXPECT_NEAR(value(f, "Roll"), s.roll_deg, 0.00005 + 1e-9);
    EXPECT_LT(angle_diff_deg(value(f, "Yaw"), s.yaw_deg), 0.00005 + 1e-9);
    EXPECT_NEAR(value(f, "PosStdDevY"), std::sqrt(p.covariance_diag[1]), 0.0005 + 1e-9);
    EXPECT_NEAR(value(f, "PosZ"), p.T_world_lidar.translation().z(), 0.0005 + 1e-9);
    EXPECT_EQ(value(f, "SensorLost"), (p.status & kPoseSensorLost) ? 1.0 : 0.0);
  }
}

TEST(PoseFrames, SaturatesInsteadOfWrapping) {
  PoseEstimate p;
  p.T_world_lidar.translation() = Eigen::Vector3d(3e6, -3e6, std::nan(""));
  p.v_world_mps = Eigen::Vector3d(1000.0, -1000.0, 0.0);
  p.covariance_diag = {100.0F, 0, 0, 0, 0, std::nanf("")};
  std::array<CanFrame, kClassicMessageCount> frames;
  pack_classic(p, FrameIds{}, 0, frames);
  EXPECT_NEAR(value(frames[2], "PosX"), 2147483.647, 1e-6);
  EXPECT_NEAR(value(frames[3], "PosY"), -2147483.648, 1e-6);
  EXPECT_EQ(value(frames[4], "PosZ"), 0.0) << "NaN is sent as 0";
  EXPECT_NEAR(value(frames[2], "VelX"), 327.67, 1e-9);
  EXPECT_NEAR(value(frames[3], "VelY"), -327.68, 1e-9);
  EXPECT_NEAR(value(frames[0], "PosStdDev"), 2.55, 1e-9);
  EXPECT_NEAR(value(frames[0], "YawStdDev"), 5.1, 1e-9) << "unknown (NaN) uncertainty reads as the largest";
}

TEST(PoseFrames, ConfiguredIdsAndDataIds) {
  FrameIds ids;
  ids.classic_base_id = 0x123;
  ids.data_id_base = 0x0042;
  std::array<CanFrame, kClassicMessageCount> frames;
  pack_classic(test::scripted_pose(3).pose, ids, 5, frames);
  for (std::size_t m = 0; m < frames.size(); ++m) {
    EXPECT_EQ(frames[m].id, 0x123u + m);
    EXPECT_EQ(frames[m].data[0], e2e_p01_crc(std::span<const std::uint8_t>(frames[m].data).first(8),
                                             static_cast<std::uint16_t>(0x42 + m)));
  }
}

TEST(Dbc, BuiltInDbcHasEveryMessage) {
  EXPECT_EQ(dbc().messages.size(), kClassicMessageCount + 1);
  const DbcMessage* time = dbc().message(0x301);
  ASSERT_NE(time, nullptr);
  const DbcSignal* stamp = time->signal("SensorTime");
  ASSERT_NE(stamp, nullptr);
  EXPECT_EQ(stamp->start_bit, 12u);
  EXPECT_EQ(stamp->length, 52u);
  EXPECT_EQ(stamp->unit, "us");
  EXPECT_FALSE(time->fd);
  const DbcSignal* pos = dbc().message(0x302)->signal("PosX");
  ASSERT_NE(pos, nullptr);
  EXPECT_TRUE(pos->is_signed);
  EXPECT_DOUBLE_EQ(pos->factor, 0.001);
}

TEST(Dbc, RefusesBadInputNamingTheLine) {
  const std::pair<const char*, const char*> cases[] = {
      {"", "no BO_"},
      {"BO_ 768 X: 99 ECU\n", "size 99"},
      {"BO_ 2147484416 X: 8 ECU\n", "extended"},
      {"BO_ 768 X: 8 ECU\n SG_ A : 0|8@0+ (1,0) [0|1] \"\" ECU\n", "Motorola"},
      {"BO_ 768 X: 8 ECU\n SG_ A : 60|8@1+ (1,0) [0|1] \"\" ECU\n", "outside"},
      {"BO_ 768 X: 8 ECU\n SG_ A : 0|8@1+ (one,0) [0|1] \"\" ECU\n", "malformed"},
      {"BO_ 768 X: 8 ECU\n\nBA_ \"E2E_DataID\" BO_ 769 5;\n", "unknown message id 769"},
      {"BO_ 768 X: 8 ECU\n\nBA_ \"E2E_DataID\" BO_ 768 70000;\n", "E2E_DataID"},
      {"BO_ 768 X: 8 ECU\nBO_ 768 Y: 8 ECU\n", "defined twice"},
      // A start bit near 2^32 wrapped the bounds check and read ~512 MB past the payload.
      {"BO_ 768 X: 8 ECU\n SG_ A : 4294967295|2@1+ (1,0) [0|1] \"\" ECU\n", "outside"},
      {"BO_ 768 X: 8 ECU\n SG_ A : 4294967290|8@1+ (1,0) [0|1] \"\" ECU\n", "outside"},
      {"BO_ 4000 X: 8 ECU\n", "standard"},
      // The E2E header must fit the message: CRC + counter (P01: 2 bytes, P05: 3 bytes).
      {"BO_ 768 X: 1 ECU\n\nBA_ \"E2E_Profile\" BO_ 768 \"P01\";\n", "P01"},
      {"BO_ 768 X: 2 ECU\n\nBA_ \"E2E_Profile\" BO_ 768 \"P05\";\n", "P05"},
      {"BO_ 768 X: 8 ECU\n\nBA_ \"E2E_Profile\" BO_ 768 \"P07\";\n", "P07"},
  };
  for (const auto& [text, expected] : cases) {
    try {
      parse_dbc(text, "bad.dbc");
      ADD_FAILURE() << "accepted: " << text;
    } catch (const std::runtime_error& error) {
      EXPECT_NE(std::string(error.what()).find(expected), std::string::npos) << error.what();
      EXPECT_NE(std::string(error.what()).find("bad.dbc:"), std::string::npos) << error.what();
    }
  }
}

}  // namespace
}  // namespace saloam::can
