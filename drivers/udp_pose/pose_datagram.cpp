#include "drivers/udp_pose/pose_datagram.hpp"

#include <fmt/format.h>

#include <cmath>

#include "drivers/udp_pose/le_bytes.hpp"

namespace saloam::udp_pose {

namespace {

// Field offsets of version 1 (docs/pose-datagram.md).
enum Offset : std::size_t {
  kSequence = 8, kStatus = 12, kScanSequence = 16,
  kSensorStamp = 24, kHostStamp = 32, kSendStamp = 40, kPosition = 48, kQuaternion = 72,
  kVelocity = 104, kAngularRate = 116, kCovariance = 128, kDegenerate = 152, kLabelSource = 153,
  kReserved = 154,  // CRC-32 at 156
};

// Accepted |norm - 1| of the quaternion: doubles written from a float rotation are off by
// ~1e-7; a real error is orders of magnitude larger.
constexpr double kMaxQuaternionNormError = 1e-3;

}  // namespace

void encode_pose(const PoseEstimate& pose, std::uint32_t sequence, std::int64_t send_stamp_ns, PoseDatagram& out) {
  const std::span<std::uint8_t> d(out);
  write_header(d, kPoseMagic, kPoseVersion);
  put_le<std::uint32_t>(d, kSequence, sequence);
  put_le<std::uint32_t>(d, kStatus, pose.status);
  put_le<std::uint64_t>(d, kScanSequence, pose.scan_sequence);
  put_le<std::int64_t>(d, kSensorStamp, pose.sensor_stamp_ns);
  put_le<std::int64_t>(d, kHostStamp, pose.host_stamp_ns);
  put_le<std::int64_t>(d, kSendStamp, send_stamp_ns);
  const Eigen::Vector3d p = pose.T_world_lidar.translation();
  Eigen::Quaterniond q(pose.T_world_lidar.rotation());
  q.normalize();
  if (q.w() < 0) q.coeffs() = -q.coeffs();  // one of the two signs: w >= 0
  const double q_wxyz[4] = {q.w(), q.x(), q.y(), q.z()};
  for (int i = 0; i < 3; ++i) {
    put_le<double>(d, kPosition + 8 * i, p[i]);
    put_le<float>(d, kVelocity + 4 * i, static_cast<float>(pose.v_world_mps[i]));
    put_le<float>(d, kAngularRate + 4 * i, static_cast<float>(pose.w_lidar_radps[i]));
  }
  for (int i = 0; i < 4; ++i) put_le<double>(d, kQuaternion + 8 * i, q_wxyz[i]);
  for (int i = 0; i < 6; ++i) put_le<float>(d, kCovariance + 4 * i, pose.covariance_diag[i]);
  put_le<std::uint8_t>(d, kDegenerate, pose.degenerate_axes);
  put_le<std::uint8_t>(d, kLabelSource, static_cast<std::uint8_t>(pose.label_source));
  put_le<std::uint16_t>(d, kReserved, 0);
  seal_datagram(d);
}

std::optional<PoseMessage> decode_pose(std::span<const std::uint8_t> d, std::string& error) {
  if (!check_datagram(d, kPoseMagic, kPoseVersion, kPoseDatagramSize, "pose datagram", error)) return std::nullopt;
  PoseMessage m;
  m.sequence = get_le<std::uint32_t>(d, kSequence);
  m.send_stamp_ns = get_le<std::int64_t>(d, kSendStamp);
  auto& pose = m.pose;
  pose.status = get_le<std::uint32_t>(d, kStatus);
  pose.scan_sequence = get_le<std::uint64_t>(d, kScanSequence);
  pose.sensor_stamp_ns = get_le<std::int64_t>(d, kSensorStamp);
  pose.host_stamp_ns = get_le<std::int64_t>(d, kHostStamp);
  Eigen::Vector3d p;
  for (int i = 0; i < 3; ++i) {
    p[i] = get_le<double>(d, kPosition + 8 * i);
    pose.v_world_mps[i] = get_le<float>(d, kVelocity + 4 * i);
    pose.w_lidar_radps[i] = get_le<float>(d, kAngularRate + 4 * i);
  }
  const Eigen::Quaterniond q(get_le<double>(d, kQuaternion), get_le<double>(d, kQuaternion + 8),
                             get_le<double>(d, kQuaternion + 16), get_le<double>(d, kQuaternion + 24));
  // Our encoder writes a normalised quaternion; a norm far from 1 (or NaN) is a broken sender,
  // and normalising a zero would make every element of the pose NaN.
  const double norm = q.norm();
  if (!(std::abs(norm - 1.0) <= kMaxQuaternionNormError)) {
    error = fmt::format("pose datagram: quaternion (w {}, x {}, y {}, z {}) has norm {}, not 1", q.w(), q.x(), q.y(),
                        q.z(), norm);
    return std::nullopt;
  }
  pose.T_world_lidar = Eigen::Isometry3d::Identity();
  pose.T_world_lidar.linear() = q.normalized().toRotationMatrix();
  pose.T_world_lidar.translation() = p;
  for (int i = 0; i < 6; ++i) pose.covariance_diag[i] = get_le<float>(d, kCovariance + 4 * i);
  pose.degenerate_axes = get_le<std::uint8_t>(d, kDegenerate);
  const auto label = get_le<std::uint8_t>(d, kLabelSource);
  if (label > static_cast<std::uint8_t>(LabelSource::kSidecar)) {
    error = fmt::format("pose datagram: label source {} unknown", label);
    return std::nullopt;
  }
  pose.label_source = static_cast<LabelSource>(label);
  return m;
}

}  // namespace saloam::udp_pose
