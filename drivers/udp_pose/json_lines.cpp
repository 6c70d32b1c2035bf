#include "drivers/udp_pose/json_lines.hpp"

#include <fmt/format.h>

#include <cmath>

namespace saloam::udp_pose {
namespace {

// A floating-point field: JSON has no NaN or infinity (fmt would print "nan", which no JSON
// parser accepts), so a non-finite value, such as an unknown covariance, is written as null.
template <typename T>
struct JsonNumber {
  T value;
};
template <typename T>
JsonNumber<T> num(T value) {
  return {value};
}

}  // namespace
}  // namespace saloam::udp_pose

template <typename T>
struct fmt::formatter<saloam::udp_pose::JsonNumber<T>> {
  constexpr auto parse(format_parse_context& context) { return context.begin(); }
  template <typename Context>
  auto format(const saloam::udp_pose::JsonNumber<T>& number, Context& context) const {
    if (!std::isfinite(number.value)) return fmt::format_to(context.out(), "null");
    return fmt::format_to(context.out(), "{}", number.value);
  }
};

namespace saloam::udp_pose {
namespace {

template <typename... Args>
std::string_view format_into(JsonLineBuffer& buffer, fmt::format_string<Args...> format, Args&&... args) {
  const auto result = fmt::format_to_n(buffer.data(), buffer.size(), format, std::forward<Args>(args)...);
  return {buffer.data(), std::min(result.size, buffer.size())};
}

}  // namespace

std::string_view format_pose_json(const PoseEstimate& pose, std::uint32_t sequence, std::int64_t send_stamp_ns,
                                  JsonLineBuffer& buffer) {
  const Eigen::Vector3d p = pose.T_world_lidar.translation();
  Eigen::Quaterniond q(pose.T_world_lidar.rotation());
  q.normalize();
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  const auto& v = pose.v_world_mps;
  const auto& w = pose.w_lidar_radps;
  const auto& c = pose.covariance_diag;
  return format_into(
      buffer,
      "{{\"type\":\"pose\",\"seq\":{},\"scan\":{},\"sensor_stamp_ns\":{},\"host_stamp_ns\":{},\"send_stamp_ns\":{},"
      "\"p_m\":[{},{},{}],\"q_wxyz\":[{},{},{},{}],\"v_mps\":[{},{},{}],\"w_radps\":[{},{},{}],"
      "\"cov_diag\":[{},{},{},{},{},{}],\"status\":{},\"degenerate_axes\":{},\"label_source\":\"{}\"}}\n",
      sequence, pose.scan_sequence, pose.sensor_stamp_ns, pose.host_stamp_ns, send_stamp_ns, num(p.x()), num(p.y()),
      num(p.z()), num(q.w()), num(q.x()), num(q.y()), num(q.z()), num(v.x()), num(v.y()), num(v.z()), num(w.x()),
      num(w.y()), num(w.z()), num(c[0]), num(c[1]), num(c[2]), num(c[3]), num(c[4]), num(c[5]), pose.status,
      pose.degenerate_axes, to_string(pose.label_source));
}

std::string_view format_status_json(const StatusReport& r, std::uint32_t sequence, JsonLineBuffer& buffer) {
  const auto& d = r.drops;
  return format_into(
      buffer,
      "{{\"type\":\"status\",\"seq\":{},\"host_stamp_ns\":{},\"packets_per_s\":{},\"scans_per_s\":{},"
      "\"latency_p50_ms\":{},\"latency_p99_ms\":{},\"drops\":{{\"receiver\":{},\"ring\":{},\"labels\":{},"
      "\"odometry\":{},\"mapping\":{},\"publisher\":{}}},\"packets_total\":{},\"scans_total\":{},\"poses_total\":{},"
      "\"pose_status\":{},\"degenerate_axes\":{},\"label_source\":\"{}\",\"sensor_present\":{},\"can_open\":{},"
      "\"can_frames_sent\":{},\"can_frames_dropped\":{},\"udp_datagrams_sent\":{},\"udp_datagrams_dropped\":{}}}\n",
      sequence, r.host_stamp_ns, num(r.packets_per_s), num(r.scans_per_s), num(r.latency_p50_ms),
      num(r.latency_p99_ms), d[0], d[1], d[2],
      d[3], d[4], d[5], r.packets_total, r.scans_total, r.poses_total, r.pose_status, r.degenerate_axes,
      to_string(r.label_source), r.sensor_present, r.can_open, r.can_frames_sent, r.can_frames_dropped,
      r.udp_datagrams_sent, r.udp_datagrams_dropped);
}

}  // namespace saloam::udp_pose
