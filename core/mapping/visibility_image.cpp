#include "core/mapping/visibility_image.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <utility>

#include "core/odometry/se3.hpp"
#include "core/range_image/fast_atan2.hpp"

namespace saloam::mapping {

using range_image::fast_atan2;

void VisibilityImage::clear() {
  returns_ = 0;
  has_labels_ = false;
  ring_elevation_rad_.clear();
  ring_row_.clear();
}

int VisibilityImage::row_of(float elevation_rad) const {
  const auto& e = ring_elevation_rad_;
  if (e.empty()) return -1;
  if (e.size() == 1) return ring_row_[0];
  const auto it = std::lower_bound(e.begin(), e.end(), elevation_rad);
  const auto upper = static_cast<std::size_t>(it - e.begin());
  if (upper == 0) return elevation_rad >= e[0] - 0.5F * (e[1] - e[0]) ? ring_row_[0] : -1;
  if (upper == e.size()) {
    const std::size_t last = e.size() - 1;
    return elevation_rad <= e[last] + 0.5F * (e[last] - e[last - 1]) ? ring_row_[last] : -1;
  }
  return elevation_rad - e[upper - 1] < e[upper] - elevation_rad ? ring_row_[upper - 1] : ring_row_[upper];
}

void VisibilityImage::build(const Scan& scan, std::span<const std::uint32_t> labels,
                            const Eigen::Isometry3d& T_start_end, bool use_time, const VisibilityConfig& config) {
  clear();
  int max_ring = 0;
  for (const auto& p : scan.points) max_ring = std::max<int>(max_ring, p.ring);
  rows_ = max_ring + 1;
  columns_ = std::max(1, static_cast<int>(std::ceil(360.0F / config.azimuth_bin_deg)));
  columns_per_rad_ = static_cast<float>(columns_) / (2.0F * std::numbers::pi_v<float>);
  has_labels_ = !labels.empty() && labels.size() == scan.points.size();
  use_time_ = use_time;
  pixels_.assign(static_cast<std::size_t>(rows_) * columns_, Pixel{});
  column_time_sum_.assign(columns_, 0.0);
  column_count_.assign(columns_, 0);
  ring_elevation_sum_.assign(rows_, 0.0);
  ring_samples_.assign(rows_, 0);

  const float per_ns = scan.duration_ns > 0 ? 1.0F / static_cast<float>(scan.duration_ns) : 0.0F;
  const float min2 = config.min_range_m * config.min_range_m;
  const float max2 = config.max_range_m * config.max_range_m;
  const std::uint32_t stride = std::max<std::uint32_t>(1, config.elevation_sample_stride);
  // Every return's azimuth column first, in a loop of its own (no dependent stores and table
  // updates between the atan2s: 3.5 -> 3.0 ms a scan), then the binning. Both read and write
  // through local pointers: the compiler cannot tell the vectors' storage from the vectors, and
  // would reload every data pointer after each store.
  const std::size_t n = scan.points.size();
  const LidarPoint* const points = scan.points.data();
  point_column_.resize(n);
  int* const point_column = point_column_.data();
  for (std::size_t i = 0; i < n; ++i) point_column[i] = column_of(points[i].x_m, points[i].y_m);
  Pixel* const pixels = pixels_.data();
  double* const column_time_sum = column_time_sum_.data();
  std::uint32_t* const column_count = column_count_.data();
  double* const ring_elevation_sum = ring_elevation_sum_.data();
  std::uint32_t* const ring_samples = ring_samples_.data();
  const std::size_t columns = static_cast<std::size_t>(columns_);
  std::size_t returns = 0;
  std::size_t next_sample = 0;  // every stride-th return, counted over all of them
  for (std::size_t i = 0; i < n; ++i) {
    const bool sample = i == next_sample;
    if (sample) next_sample += stride;
    const LidarPoint& p = points[i];
    const float r2 = p.x_m * p.x_m + p.y_m * p.y_m + p.z_m * p.z_m;
    if (!(r2 >= min2 && r2 <= max2)) continue;  // also drops NaN
    const int column = point_column[i];
    Pixel& px = pixels[static_cast<std::size_t>(p.ring) * columns + static_cast<std::size_t>(column)];
    const float range = std::sqrt(r2);
    if (range < px.range_m) {
      px.range_m = range;
      px.group = has_labels_ ? semantic::label_group(semantic::semantic_id(labels[i])) : semantic::LabelGroup::kInvalid;
    }
    column_time_sum[column] += per_ns > 0.0F ? std::min(static_cast<float>(p.time_offset_ns) * per_ns, 1.0F) : 1.0F;
    ++column_count[column];
    if (sample) {
      ring_elevation_sum[p.ring] += fast_atan2(p.z_m, std::sqrt(p.x_m * p.x_m + p.y_m * p.y_m));
      ++ring_samples[p.ring];
    }
    ++returns;
  }
  returns_ = returns;

  std::vector<std::pair<float, int>> rings;
  for (int r = 0; r < rows_; ++r) {
    if (ring_samples_[r] > 0) rings.emplace_back(static_cast<float>(ring_elevation_sum_[r] / ring_samples_[r]), r);
  }
  std::sort(rings.begin(), rings.end());
  for (const auto& [elevation, row] : rings) {
    ring_elevation_rad_.push_back(elevation);
    ring_row_.push_back(row);
  }

  T_fire_end_.assign(use_time_ ? columns_ : 0, Eigen::Isometry3f::Identity());
  if (use_time_) {
    for (int c = 0; c < columns_; ++c) {
      const double s = column_count_[c] > 0 ? column_time_sum_[c] / column_count_[c] : 1.0;
      const Eigen::Isometry3d T_start_fire = odometry::interpolate_in_sweep(T_start_end, s);
      T_fire_end_[c] = (T_start_fire.inverse() * T_start_end).cast<float>();
    }
  }
}

bool VisibilityImage::lookup(const Eigen::Vector3f& p_end, VisibilitySample& sample) const {
  if (returns_ == 0) return false;
  Eigen::Vector3f p = p_end;
  if (use_time_) p = T_fire_end_[column_of(p_end.x(), p_end.y())] * p_end;
  const float horizontal = std::sqrt(p.x() * p.x() + p.y() * p.y());
  const int row = row_of(fast_atan2(p.z(), horizontal));
  if (row < 0) return false;
  const int column = column_of(p.x(), p.y());
  sample.point_range_m = p.norm();
  const Pixel& center = pixel(row, column);
  sample.center_range_m = center.range_m;
  sample.center_group = center.group;
  float nearest = center.range_m;
  // The neighbour columns, wrapped once here rather than by a division per pixel.
  const std::array<int, 3> neighbours{column == 0 ? columns_ - 1 : column - 1, column,
                                      column + 1 == columns_ ? 0 : column + 1};
  for (int r = std::max(0, row - 1); r <= std::min(rows_ - 1, row + 1); ++r) {
    for (const int c : neighbours) nearest = std::min(nearest, pixel(r, c).range_m);
  }
  sample.neighbourhood_range_m = nearest;
  return true;
}

}  // namespace saloam::mapping
