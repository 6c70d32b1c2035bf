#pragma once
// From (laser, encoder azimuth, raw distance) to a point in the sensor frame, and back.
//
// The equations are those of the ROS driver (velodyne_pointcloud rawdata.cc), in the ROS frame
// (x forward, y left, z up). With A = azimuth - rot_correction, V = vert_correction,
// d = raw * distance_resolution + dist_correction, vo/ho the vertical/horizontal offsets:
//   r_xy = d cos V - vo sin V
//   x = r_xy(d_y) cos A + ho sin A,   y = -(r_xy(d_x) sin A - ho cos A),   z = d_y sin V + vo cos V
// where d_x = d + c_x, d_y = d + c_y are the two-point corrections (interpolated linearly in
// |x|, |y| of the uncorrected point between 2.4 m / 1.93 m and 25.04 m), or d when unavailable.
// Without the two-point terms this is a ray: p = origin(A) + d * direction(A), with
//   direction = (cos V cos A, -cos V sin A, sin V),
//   origin    = (-vo sin V cos A + ho sin A, vo sin V sin A + ho cos A, vo cos V).
// Intensity: i = raw + focal_slope * |256 (1 - f / 13100)^2 - 256 (1 - raw_distance / 65535)^2|,
// clamped to [min, max], f = focal distance in centimetres (the manual's unit; ROS feeds metres
// into the same formula, its issue #499: IntensityConvention::kRosDriver reproduces that).

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "drivers/velodyne/calibration.hpp"

namespace saloam::velodyne {

enum class IntensityConvention : std::uint8_t {
  kVelodyneManual,  ///< focal distance in centimetres in the focal-offset formula
  kRosDriver,       ///< focal distance in metres, as rawdata.cc does (issue #499)
};

/// A calibrated beam in the sensor frame at one encoder azimuth.
struct Beam {
  Eigen::Vector3d origin_m;   ///< where range 0 along the beam is
  Eigen::Vector3d direction;  ///< unit vector
};

/// Per-laser constants of the equations above, as the decoder's inner loop reads them.
struct LaserTable {
  static constexpr int kMaxLasers = kMaxCalibrationLasers;
  using Row = std::array<float, kMaxLasers>;
  Row cos_vert{}, sin_vert{}, cos_rot{}, sin_rot{};
  Row vert_offset_m{}, horiz_offset_m{}, dist_correction_m{};
  Row two_pt_x_slope{}, two_pt_x_bias_m{}, two_pt_y_slope{}, two_pt_y_bias_m{};  ///< c = slope * |.| + bias
  Row focal_offset{}, focal_slope{}, min_intensity{}, max_intensity{};
  std::array<std::uint8_t, kMaxLasers> ring{};
  std::array<bool, kMaxLasers> enabled{};
};

/// `table` with row c taken from laser lasers[c] (c < count): the decoder's per-channel view
/// of one bank, so that a block's 32 channels read contiguous rows.
LaserTable reorder_rows(const LaserTable& table, const std::uint8_t* lasers, int count);

struct PointXyz {
  float x_m = 0.0F;
  float y_m = 0.0F;
  float z_m = 0.0F;
  float range_m = 0.0F;  ///< d, along the beam, before the two-point terms
};

/// The float equations for laser row `k` at encoder azimuth cos/sin (the decoder's inner loop).
inline PointXyz compute_point(const LaserTable& t, std::size_t k, float cos_az, float sin_az, float resolution_m,
                              std::uint16_t raw_distance) {
  // cos/sin(azimuth - rot) by the angle-difference identities.
  const float cos_a = cos_az * t.cos_rot[k] + sin_az * t.sin_rot[k];
  const float sin_a = sin_az * t.cos_rot[k] - cos_az * t.sin_rot[k];
  const float d = static_cast<float>(raw_distance) * resolution_m + t.dist_correction_m[k];
  const float vo_sin = t.vert_offset_m[k] * t.sin_vert[k];
  const float ho = t.horiz_offset_m[k];
  const float r_xy = d * t.cos_vert[k] - vo_sin;
  const float x_vel = r_xy * sin_a - ho * cos_a;
  const float y_vel = r_xy * cos_a + ho * sin_a;
  const float d_x = d + t.two_pt_x_slope[k] * (x_vel < 0.0F ? -x_vel : x_vel) + t.two_pt_x_bias_m[k];
  const float d_y = d + t.two_pt_y_slope[k] * (y_vel < 0.0F ? -y_vel : y_vel) + t.two_pt_y_bias_m[k];
  PointXyz p;
  p.x_m = (d_y * t.cos_vert[k] - vo_sin) * cos_a + ho * sin_a;
  p.y_m = ho * cos_a - (d_x * t.cos_vert[k] - vo_sin) * sin_a;
  p.z_m = d_y * t.sin_vert[k] + t.vert_offset_m[k] * t.cos_vert[k];
  p.range_m = d;
  return p;
}

/// Focal-distance intensity correction, clamped to the laser's [min, max].
inline float compute_intensity(const LaserTable& t, std::size_t k, std::uint8_t raw_intensity,
                               std::uint16_t raw_distance) {
  const float near = 1.0F - static_cast<float>(raw_distance) * (1.0F / 65535.0F);
  const float offset = t.focal_offset[k] - 256.0F * near * near;
  float value = static_cast<float>(raw_intensity) + t.focal_slope[k] * (offset < 0.0F ? -offset : offset);
  value = value < t.min_intensity[k] ? t.min_intensity[k] : value;
  return value > t.max_intensity[k] ? t.max_intensity[k] : value;
}

class SensorGeometry {
 public:
  explicit SensorGeometry(const Calibration& calibration,
                          IntensityConvention convention = IntensityConvention::kVelodyneManual);

  const Calibration& calibration() const { return calibration_; }
  const LaserTable& table() const { return table_; }
  int laser_count() const { return calibration_.laser_count(); }
  float distance_resolution_m() const { return resolution_m_; }
  /// cos/sin of azimuth_cdeg * 0.01 deg, azimuth_cdeg in 0..35999.
  float cos_azimuth(std::uint16_t azimuth_cdeg) const { return cos_azimuth_[azimuth_cdeg]; }
  float sin_azimuth(std::uint16_t azimuth_cdeg) const { return sin_azimuth_[azimuth_cdeg]; }

  /// The decoder's float computation for one return (raw_distance > 0, azimuth < 36000).
  PointXyz point(int laser, std::uint16_t azimuth_cdeg, std::uint16_t raw_distance) const;
  float intensity(int laser, std::uint8_t raw_intensity, std::uint16_t raw_distance) const;

  /// Double-precision point of the same equations (what a simulator inverts).
  Eigen::Vector3d point_double(int laser, std::uint16_t azimuth_cdeg, std::uint16_t raw_distance) const;
  /// The calibrated beam of `laser` at `azimuth_cdeg` (double precision).
  Beam beam(int laser, std::uint16_t azimuth_cdeg) const;
  /// The raw distance (1..65535) whose decoded point is nearest origin + range_m * direction,
  /// or nullopt when range_m is outside what a raw distance can express.
  std::optional<std::uint16_t> raw_distance_for_range(int laser, std::uint16_t azimuth_cdeg, double range_m) const;

 private:
  Calibration calibration_;
  float resolution_m_;
  LaserTable table_;
  std::vector<float> cos_azimuth_, sin_azimuth_;
};

}  // namespace saloam::velodyne
