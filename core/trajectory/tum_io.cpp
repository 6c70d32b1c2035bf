#include "core/trajectory/tum_io.hpp"

#include <cmath>

#include <fmt/format.h>

#include "core/trajectory/text_file.hpp"

namespace saloam::trajectory {

Trajectory read_tum(const std::filesystem::path& path, SensorFrame frame, const ReadConfig& config) {
  detail::TextFile file(path);
  Trajectory trajectory;
  trajectory.frame = frame;
  trajectory.has_stamps = true;
  std::vector<std::string_view> fields;
  while (file.next_record(fields, true)) {
    if (fields.size() != 8) {
      throw FileError(
          fmt::format("{}: expected 8 numbers (stamp tx ty tz qx qy qz qw), found {}", file.where(), fields.size()));
    }
    const auto stamp_ns = detail::parse_stamp_ns(fields[0]);
    if (!stamp_ns) throw FileError(fmt::format("{}: '{}' is not a stamp in seconds", file.where(), fields[0]));
    if (!trajectory.empty() && *stamp_ns <= trajectory.poses.back().stamp_ns) {
      throw FileError(fmt::format("{}: stamp {} s is not after the previous stamp {} s", file.where(),
                                  detail::format_stamp(*stamp_ns),
                                  detail::format_stamp(trajectory.poses.back().stamp_ns)));
    }
    static constexpr const char* kNames[] = {"stamp", "tx", "ty", "tz", "qx", "qy", "qz", "qw"};
    double values[8] = {};
    for (std::size_t k = 1; k < 8; ++k) {
      const auto value = detail::parse_number(fields[k]);
      if (!value)
        throw FileError(fmt::format("{}: {} ('{}') is not a finite number", file.where(), kNames[k], fields[k]));
      values[k] = *value;
    }
    Eigen::Quaterniond q(values[7], values[4], values[5], values[6]);
    const double norm = q.norm();
    if (!(std::abs(norm - 1.0) <= config.max_rotation_error)) {
      throw FileError(fmt::format("{}: quaternion norm {:.6g} is not 1 (tolerance {:.3g})", file.where(), norm,
                                  config.max_rotation_error));
    }
    q.normalize();
    StampedPose pose;
    pose.stamp_ns = *stamp_ns;
    pose.T_world_sensor.linear() = q.toRotationMatrix();
    pose.T_world_sensor.translation() = Eigen::Vector3d(values[1], values[2], values[3]);
    trajectory.poses.push_back(pose);
  }
  if (trajectory.empty()) throw FileError(fmt::format("{}: no poses", path.string()));
  return trajectory;
}

void write_tum(const Trajectory& trajectory, const std::filesystem::path& path) {
  if (!trajectory.has_stamps)
    throw FileError(fmt::format("{}: a TUM file needs stamps; the trajectory has none", path.string()));
  detail::OutputFile file(path);
  file.write("# stamp_s tx_m ty_m tz_m qx qy qz qw\n");
  for (const auto& pose : trajectory.poses) file.write(tum_line(pose));
  file.close();
}

std::string tum_line(const StampedPose& pose) {
  Eigen::Quaterniond q(pose.T_world_sensor.linear());
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  const Eigen::Vector3d t = pose.T_world_sensor.translation();
  return fmt::format("{} {} {} {} {} {} {} {}\n", detail::format_stamp(pose.stamp_ns), t.x(), t.y(), t.z(), q.x(),
                     q.y(), q.z(), q.w());
}

}  // namespace saloam::trajectory
