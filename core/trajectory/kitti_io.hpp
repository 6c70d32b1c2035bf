#pragma once
// KITTI odometry files: poses/NN.txt (one pose a line, 12 numbers: the 3x4 row-major [R|t] of
// T_world_cam0), times.txt (one stamp in seconds a line) and calib.txt (Tr: velo -> cam0).

#include <cstdint>
#include <filesystem>
#include <vector>

#include "core/trajectory/trajectory.hpp"

namespace saloam::trajectory {

/// Reads a KITTI pose file (frame kCamera). With `times_path`, stamps come from a KITTI
/// times.txt that must have one line per pose and strictly increasing stamps; without it the
/// trajectory has no stamps. Blank lines are refused except at the end.
Trajectory read_kitti_poses(const std::filesystem::path& poses_path, const std::filesystem::path& times_path = {},
                            const ReadConfig& config = {});

/// Reads a KITTI times.txt: one stamp in seconds a line, strictly increasing (an error names
/// the file and line). Blank lines are refused except at the end.
std::vector<std::int64_t> read_kitti_times(const std::filesystem::path& path);

/// Writes the poses, 12 numbers a line, each the shortest text that reads back bit for bit.
void write_kitti_poses(const Trajectory& trajectory, const std::filesystem::path& path);
/// Writes the stamps as a KITTI times.txt (seconds, 9 decimals); needs has_stamps.
void write_kitti_times(const Trajectory& trajectory, const std::filesystem::path& path);

/// Tr = T_cam0_velo from a KITTI calibration file, whichever form it has: `Tr:` (odometry
/// calib.txt), `Tr_velo_to_cam:` (object calib), or `R:` + `T:` (raw calib_velo_to_cam.txt).
Eigen::Isometry3d read_kitti_calib(const std::filesystem::path& path, const ReadConfig& config = {});

}  // namespace saloam::trajectory
