#pragma once
// What a scan saw along each direction: a range image of every return of the scan (rows =
// rings, columns = azimuth bins), with the label group of the nearest return per pixel. The
// second dynamic filter asks it whether a map point was seen through (a ray passed it to a
// farther return), seen again, or seen with another label.
//
// Frames: returns are binned in the sensor frame at their firing time (where rows and columns
// are exact); a query point is given in the scan-end frame and moved to the firing time of its
// column with the sweep motion (A-LOAM's interpolation), so a distorted scan is handled without
// deskewing every return.

#include <algorithm>
#include <cstdint>
#include <limits>
#include <numbers>
#include <span>
#include <vector>

#include <Eigen/Geometry>

#include "core/range_image/fast_atan2.hpp"
#include "core/scan/scan.hpp"
#include "core/semantic/semantic_class.hpp"

namespace saloam::mapping {

struct VisibilityConfig {
  float azimuth_bin_deg = 0.4F;  ///< column width (HDL-64E fires every ~0.17 deg at 10 Hz), deg
  float min_range_m = 2.0F;      ///< closer returns (the ego vehicle) are ignored, m
  float max_range_m = 120.0F;    ///< farther returns are ignored, m
  /// Every n-th return of a ring is used to estimate the ring's elevation (rows of queries).
  std::uint32_t elevation_sample_stride = 8;
};

/// What the scan saw around a query point.
struct VisibilitySample {
  float point_range_m = 0.0F;  ///< range of the query point from the sensor at its column's firing time
  /// Nearest return in the query's pixel; +inf when the pixel has none.
  float center_range_m = std::numeric_limits<float>::infinity();
  semantic::LabelGroup center_group = semantic::LabelGroup::kInvalid;  ///< of that return
  /// Nearest return in the 3 x 3 pixels around the query (+inf if none): a ray of the
  /// neighbourhood stopped there, so the point is seen through only if this is beyond it.
  float neighbourhood_range_m = std::numeric_limits<float>::infinity();
};

class VisibilityImage {
 public:
  /// Bins the returns of `scan`; `labels` is empty or one SemanticKITTI word per point.
  /// `T_start_end` is the sweep's motion (OdometryOutput::T_prev_curr); with `use_time` false
  /// every return is taken as fired at the scan end (motion-compensated scans).
  void build(const Scan& scan, std::span<const std::uint32_t> labels, const Eigen::Isometry3d& T_start_end,
             bool use_time, const VisibilityConfig& config);
  void clear();

  /// Looks up a point given in the scan-end frame; false when it lies outside the scan's field
  /// of view (no ring at its elevation) or the image is empty.
  bool lookup(const Eigen::Vector3f& p_end, VisibilitySample& sample) const;

  bool empty() const { return returns_ == 0; }
  std::size_t returns() const { return returns_; }
  bool has_labels() const { return has_labels_; }
  int rows() const { return rows_; }
  int columns() const { return columns_; }


 private:
  struct Pixel {
    float range_m = std::numeric_limits<float>::infinity();
    semantic::LabelGroup group = semantic::LabelGroup::kInvalid;
  };
  // Inline: the build calls it for every return of the scan.
  int column_of(float x, float y) const {
    const float azimuth = range_image::fast_atan2(y, x) + std::numbers::pi_v<float>;  // [0, 2 pi]
    const int column = static_cast<int>(azimuth * columns_per_rad_);
    return std::clamp(column, 0, columns_ - 1);
  }
  int row_of(float elevation_rad) const;
  const Pixel& pixel(int row, int column) const { return pixels_[static_cast<std::size_t>(row) * columns_ + column]; }

  int rows_ = 0;
  int columns_ = 0;
  float columns_per_rad_ = 0.0F;
  std::size_t returns_ = 0;
  bool has_labels_ = false;
  bool use_time_ = false;
  std::vector<Pixel> pixels_;
  std::vector<int> point_column_;  // scratch: the column of each return
  // Rings that were seen, by ascending elevation: elevation (rad) and row.
  std::vector<float> ring_elevation_rad_;
  std::vector<int> ring_row_;
  // Per column: the mean sweep fraction of its returns, and the pose of the sensor at that time
  // relative to the scan end (T_fire_end), used to move a query to its column's firing time.
  std::vector<Eigen::Isometry3f> T_fire_end_;
  // Scratch.
  std::vector<double> column_time_sum_;
  std::vector<std::uint32_t> column_count_;
  std::vector<double> ring_elevation_sum_;
  std::vector<std::uint32_t> ring_samples_;
};

}  // namespace saloam::mapping
