#pragma once
// TUM RGB-D trajectory files: `stamp tx ty tz qx qy qz qw` a line (stamp in seconds, position
// in metres, unit quaternion of T_world_sensor's rotation, Hamilton, x y z w); '#' starts a
// comment. Fields may be separated by spaces, tabs or commas.

#include <filesystem>
#include <string>

#include "core/trajectory/trajectory.hpp"

namespace saloam::trajectory {

/// Reads a TUM file; `frame` says which sensor the poses describe (TUM files do not say).
/// Stamps must increase strictly; quaternions are normalised after the ReadConfig check.
Trajectory read_tum(const std::filesystem::path& path, SensorFrame frame = SensorFrame::kLidar,
                    const ReadConfig& config = {});

/// One TUM line of `pose` with its newline: the stamp with 9 decimals, the other numbers as the
/// shortest text that reads back bit for bit, the quaternion with qw >= 0.
std::string tum_line(const StampedPose& pose);

/// Writes a TUM file: a '#' header line, then tum_line() of every pose. Needs has_stamps.
void write_tum(const Trajectory& trajectory, const std::filesystem::path& path);

}  // namespace saloam::trajectory
