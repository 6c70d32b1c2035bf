#include "drivers/velodyne/calibration.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numeric>
#include <sstream>

namespace saloam::velodyne {

namespace {

std::string where(const Calibration& cal, const LaserCalibration& laser) {
  if (laser.source_line > 0) return fmt::format("{}: laser {} (line {})", cal.source, laser.laser_id, laser.source_line);
  return fmt::format("{}: laser {}", cal.source, laser.laser_id);
}

void check_range(const Calibration& cal, const LaserCalibration& laser, std::string_view field, double value,
                 double lo, double hi, std::string_view hint) {
  if (!std::isfinite(value)) {
    throw CalibrationError(fmt::format("{}: {} is {} (must be a finite number)", where(cal, laser), field, value));
  }
  if (value < lo || value > hi) {
    throw CalibrationError(fmt::format("{}: {} = {} is outside the plausible range [{}, {}]{}", where(cal, laser),
                                       field, value, lo, hi, hint));
  }
}

void check_laser(const Calibration& cal, const LaserCalibration& l) {
  constexpr std::string_view kDegrees = ": degrees where radians belong?";
  constexpr std::string_view kCentimetres = ": centimetres where metres belong?";
  check_range(cal, l, "rot_correction", l.rot_correction_rad, -kMaxAngleRad, kMaxAngleRad, kDegrees);
  check_range(cal, l, "vert_correction", l.vert_correction_rad, -kMaxAngleRad, kMaxAngleRad, kDegrees);
  check_range(cal, l, "dist_correction", l.dist_correction_m, -5.0, 5.0, kCentimetres);
  check_range(cal, l, "dist_correction_x", l.dist_correction_x_m, -5.0, 5.0, kCentimetres);
  check_range(cal, l, "dist_correction_y", l.dist_correction_y_m, -5.0, 5.0, kCentimetres);
  check_range(cal, l, "vert_offset_correction", l.vert_offset_m, -0.5, 0.5, kCentimetres);
  check_range(cal, l, "horiz_offset_correction", l.horiz_offset_m, -0.5, 0.5, kCentimetres);
  check_range(cal, l, "focal_distance", l.focal_distance_m, 0.0, 150.0, kCentimetres);
  check_range(cal, l, "focal_slope", l.focal_slope, -10.0, 10.0, "");
  check_range(cal, l, "min_intensity", l.min_intensity, 0.0, 255.0, "");
  check_range(cal, l, "max_intensity", l.max_intensity, 0.0, 255.0, "");
  if (l.min_intensity > l.max_intensity) {
    throw CalibrationError(fmt::format("{}: min_intensity {} is above max_intensity {}", where(cal, l),
                                       l.min_intensity, l.max_intensity));
  }
}

}  // namespace

void finalize_calibration(Calibration& cal, int expected_lasers) {
  if (!std::isfinite(cal.distance_resolution_m) || cal.distance_resolution_m <= 0.0 ||
      cal.distance_resolution_m > 0.01) {
    throw CalibrationError(fmt::format("{}: distance_resolution = {} m is not in (0, 0.01] (metres expected)",
                                       cal.source, cal.distance_resolution_m));
  }
  if (cal.lasers.empty()) throw CalibrationError(fmt::format("{}: no lasers", cal.source));
  const int n = cal.laser_count();
  if (n > kMaxCalibrationLasers) {
    throw CalibrationError(
        fmt::format("{}: {} lasers; at most {} are supported", cal.source, n, kMaxCalibrationLasers));
  }

  // The ids must be exactly 0..N-1, N = the model's laser count when known. Ids are range
  // checked before anything is sized by them: a stray id of 2e9 must not allocate 8 GB.
  const int id_limit = expected_lasers > 0 ? expected_lasers : kMaxCalibrationLasers;
  int max_id = 0;
  for (const LaserCalibration& l : cal.lasers) {
    if (l.laser_id < 0 || l.laser_id >= id_limit) {
      throw CalibrationError(fmt::format("{}: laser_id {} is outside 0..{}", where(cal, l), l.laser_id, id_limit - 1));
    }
    max_id = std::max(max_id, l.laser_id);
  }
  const int expected = expected_lasers > 0 ? expected_lasers : std::max(n, max_id + 1);
  std::vector<int> line_of_id(static_cast<std::size_t>(expected), -1);
  for (const LaserCalibration& l : cal.lasers) {
    int& seen = line_of_id[static_cast<std::size_t>(l.laser_id)];
    if (seen >= 0) {
      const std::string lines = l.source_line > 0 ? fmt::format(" (lines {} and {})", seen, l.source_line) : "";
      throw CalibrationError(fmt::format("{}: laser_id {} appears twice{}", cal.source, l.laser_id, lines));
    }
    seen = l.source_line;
    check_laser(cal, l);
  }
  std::string missing;
  for (int id = 0; id < expected; ++id) {
    if (line_of_id[static_cast<std::size_t>(id)] < 0) missing += (missing.empty() ? "" : ", ") + std::to_string(id);
  }
  if (!missing.empty()) {
    throw CalibrationError(fmt::format("{}: missing lasers {} ({} lasers expected, {} found)", cal.source, missing,
                                       expected, n));
  }

  std::sort(cal.lasers.begin(), cal.lasers.end(),
            [](const LaserCalibration& a, const LaserCalibration& b) { return a.laser_id < b.laser_id; });
  // Rings: rank by vertical angle (ties by id), as the ROS driver numbers scan lines.
  std::vector<int> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return cal.lasers[static_cast<std::size_t>(a)].vert_correction_rad <
           cal.lasers[static_cast<std::size_t>(b)].vert_correction_rad;
  });
  cal.ring.assign(static_cast<std::size_t>(n), 0);
  for (int r = 0; r < n; ++r) cal.ring[static_cast<std::size_t>(order[static_cast<std::size_t>(r)])] = static_cast<std::uint8_t>(r);
}

Calibration load_calibration(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CalibrationError(fmt::format("{}: cannot open calibration file", path.string()));
  std::ostringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  const auto first = text.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) throw CalibrationError(fmt::format("{}: empty calibration file", path.string()));
  if (text[first] == '<') return parse_calibration_xml(text, path.string());
  return parse_calibration_yaml(text, path.string());
}

std::string to_ros_yaml(const Calibration& cal) {
  std::string out = fmt::format("distance_resolution: {}\nnum_lasers: {}\nlasers:\n", cal.distance_resolution_m,
                                cal.laser_count());
  for (const LaserCalibration& l : cal.lasers) {
    out += fmt::format(
        "- {{laser_id: {}, rot_correction: {}, vert_correction: {}, dist_correction: {}, dist_correction_x: {}, "
        "dist_correction_y: {}, two_pt_correction_available: {}, vert_offset_correction: {}, "
        "horiz_offset_correction: {}, focal_distance: {}, focal_slope: {}, min_intensity: {}, max_intensity: {}}}\n",
        l.laser_id, l.rot_correction_rad, l.vert_correction_rad, l.dist_correction_m, l.dist_correction_x_m,
        l.dist_correction_y_m, l.two_pt_correction_available, l.vert_offset_m, l.horiz_offset_m, l.focal_distance_m,
        l.focal_slope, l.min_intensity, l.max_intensity);
  }
  return out;
}

}  // namespace saloam::velodyne
