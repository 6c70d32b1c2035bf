#include "core/trajectory/kitti_io.hpp"

#include <optional>
#include <string>

#include <fmt/format.h>

#include "core/trajectory/text_file.hpp"

namespace saloam::trajectory {

namespace {

Eigen::Isometry3d to_isometry(const Eigen::Matrix<double, 3, 4>& matrix) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.matrix().topRows<3>() = matrix;
  return T;
}

std::string format_pose(const Eigen::Isometry3d& T) {
  std::string line;
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 4; ++col) {
      if (!line.empty()) line += ' ';
      line += fmt::format("{}", T.matrix()(row, col));
    }
  }
  line += '\n';
  return line;
}

}  // namespace

std::vector<std::int64_t> read_kitti_times(const std::filesystem::path& path) {
  detail::TextFile file(path);
  std::vector<std::int64_t> stamps_ns;
  std::vector<std::string_view> fields;
  while (file.next_record(fields, false)) {
    if (fields.size() != 1)
      throw FileError(fmt::format("{}: expected 1 stamp, found {} fields", file.where(), fields.size()));
    const auto stamp_ns = detail::parse_stamp_ns(fields[0]);
    if (!stamp_ns) throw FileError(fmt::format("{}: '{}' is not a stamp in seconds", file.where(), fields[0]));
    if (!stamps_ns.empty() && *stamp_ns <= stamps_ns.back()) {
      throw FileError(fmt::format("{}: stamp {} s is not after the previous stamp {} s", file.where(),
                                  detail::format_stamp(*stamp_ns), detail::format_stamp(stamps_ns.back())));
    }
    stamps_ns.push_back(*stamp_ns);
  }
  return stamps_ns;
}

Trajectory read_kitti_poses(const std::filesystem::path& poses_path, const std::filesystem::path& times_path,
                            const ReadConfig& config) {
  detail::TextFile file(poses_path);
  Trajectory trajectory;
  trajectory.frame = SensorFrame::kCamera;
  std::vector<std::string_view> fields;
  while (file.next_record(fields, false)) {
    if (fields.size() != 12) {
      throw FileError(
          fmt::format("{}: expected 12 numbers (3x4 row-major pose), found {}", file.where(), fields.size()));
    }
    const Eigen::Isometry3d T = to_isometry(detail::parse_3x4(fields, 0, file.where()));
    detail::check_rotation(T.linear(), config.max_rotation_error, file.where());
    trajectory.poses.push_back({0, T});
  }
  if (trajectory.empty()) throw FileError(fmt::format("{}: no poses", poses_path.string()));
  if (!times_path.empty()) {
    const auto stamps_ns = read_kitti_times(times_path);
    if (stamps_ns.size() != trajectory.size()) {
      throw FileError(fmt::format("{}: {} stamps for the {} poses of {}", times_path.string(), stamps_ns.size(),
                                  trajectory.size(), poses_path.string()));
    }
    for (std::size_t i = 0; i < stamps_ns.size(); ++i) trajectory.poses[i].stamp_ns = stamps_ns[i];
    trajectory.has_stamps = true;
  }
  return trajectory;
}

void write_kitti_poses(const Trajectory& trajectory, const std::filesystem::path& path) {
  detail::OutputFile file(path);
  for (const auto& pose : trajectory.poses) file.write(format_pose(pose.T_world_sensor));
  file.close();
}

void write_kitti_times(const Trajectory& trajectory, const std::filesystem::path& path) {
  if (!trajectory.has_stamps) throw FileError(fmt::format("{}: the trajectory has no stamps to write", path.string()));
  detail::OutputFile file(path);
  for (const auto& pose : trajectory.poses) file.write(detail::format_stamp(pose.stamp_ns) + "\n");
  file.close();
}

Eigen::Isometry3d read_kitti_calib(const std::filesystem::path& path, const ReadConfig& config) {
  detail::TextFile file(path);
  std::optional<Eigen::Isometry3d> tr;
  std::optional<Eigen::Matrix3d> raw_R;
  std::optional<Eigen::Vector3d> raw_T;
  std::string tr_where;
  std::string_view line;
  while (file.next(line)) {
    const std::size_t colon = line.find(':');
    if (colon == std::string_view::npos) continue;
    const std::string_view key = line.substr(0, colon);
    const auto fields = detail::split_fields(line.substr(colon + 1));
    const auto expect = [&](std::size_t count) {
      if (fields.size() != count) {
        throw FileError(fmt::format("{}: '{}' needs {} numbers, found {}", file.where(), key, count, fields.size()));
      }
    };
    if (key == "Tr" || key == "Tr_velo_to_cam" || key == "Tr_velo_cam") {
      expect(12);
      tr = to_isometry(detail::parse_3x4(fields, 0, file.where()));
      tr_where = file.where();
    } else if (key == "R") {
      expect(9);
      Eigen::Matrix3d R;
      for (std::size_t k = 0; k < 9; ++k) {
        const auto value = detail::parse_number(fields[k]);
        if (!value)
          throw FileError(fmt::format("{}: R number {} ('{}') is not a finite number", file.where(), k + 1, fields[k]));
        R(static_cast<Eigen::Index>(k / 3), static_cast<Eigen::Index>(k % 3)) = *value;
      }
      raw_R = R;
      tr_where = file.where();
    } else if (key == "T") {
      expect(3);
      Eigen::Vector3d T;
      for (std::size_t k = 0; k < 3; ++k) {
        const auto value = detail::parse_number(fields[k]);
        if (!value)
          throw FileError(fmt::format("{}: T number {} ('{}') is not a finite number", file.where(), k + 1, fields[k]));
        T(static_cast<Eigen::Index>(k)) = *value;
      }
      raw_T = T;
    }
  }
  if (!tr && raw_R && raw_T) {
    tr = Eigen::Isometry3d::Identity();
    tr->linear() = *raw_R;
    tr->translation() = *raw_T;
  }
  if (!tr) {
    throw FileError(
        fmt::format("{}: no LiDAR-to-camera transform: expected a 'Tr:' or 'Tr_velo_to_cam:' line "
                    "(12 numbers) or 'R:' (9) and 'T:' (3) lines",
                    path.string()));
  }
  detail::check_rotation(tr->linear(), config.max_rotation_error, tr_where);
  return *tr;
}

}  // namespace saloam::trajectory
