#include "core/range_image/range_image.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "core/range_image/fast_atan2.hpp"

namespace saloam::range_image {
namespace {

constexpr float kTwoPi = 2.0F * std::numbers::pi_v<float>;

}  // namespace

int RangeImage::column_of(float azimuth_rad) const {
  const int c = static_cast<int>(azimuth_rad * (static_cast<float>(columns_) / kTwoPi));
  return std::clamp(c, 0, columns_ - 1);
}

void RangeImage::build(const Scan& scan, const RangeImageConfig& config, std::span<const std::uint32_t> place) {
  if (config.columns < 1 || config.columns > 0xFFFF) {
    throw std::invalid_argument("range image: columns must be 1..65535, not " + std::to_string(config.columns));
  }
  const std::size_t n = scan.points.size();
  if (!place.empty() && place.size() != n) {
    throw std::invalid_argument("range image: the permutation has " + std::to_string(place.size()) + " entries for " +
                                std::to_string(n) + " points");
  }
  if (n > 0xFFFFFFFEu) throw std::invalid_argument("range image: too many points");
  columns_ = config.columns;
  x_.resize(n);
  y_.resize(n);
  z_.resize(n);
  range_.resize(n);
  range_xy_.resize(n);
  azimuth_.resize(n);
  intensity_.resize(n);
  row_.resize(n);
  column_.resize(n);
  position_.resize(n);

  const float min_range2 = config.min_range_m * config.min_range_m;
  int max_ring = -1;
  // Read in the scan's order, written in the image's: the scan is read once, sequentially.
  for (std::size_t j = 0; j < n; ++j) {
    const LidarPoint& p = scan.points[j];
    const std::size_t i = place.empty() ? j : place[j];
    x_[i] = p.x_m;
    y_[i] = p.y_m;
    z_[i] = p.z_m;
    const float rxy2 = p.x_m * p.x_m + p.y_m * p.y_m;
    const float r2 = rxy2 + p.z_m * p.z_m;
    range_xy_[i] = std::sqrt(rxy2);
    range_[i] = std::sqrt(r2);
    float az = -fast_atan2(p.y_m, p.x_m);  // clockwise, as the sensor turns
    if (az < 0.0F) az += kTwoPi;
    azimuth_[i] = az;
    intensity_[i] = p.intensity;
    const bool ok = std::isfinite(r2) && r2 >= min_range2;
    row_[i] = ok ? p.ring : kNotPlaced;
    if (ok) max_ring = std::max<int>(max_ring, p.ring);
  }
  rows_ = max_ring + 1;

  // Counting sort of the placed points by cell; stable, so equal cells keep scan order.
  const std::size_t cell_count = static_cast<std::size_t>(rows_) * static_cast<std::size_t>(columns_);
  cell_begin_.assign(cell_count + 1, 0);
  std::size_t placed = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (row_[i] == kNotPlaced) continue;
    column_[i] = static_cast<std::uint16_t>(column_of(azimuth_[i]));
    ++cell_begin_[static_cast<std::size_t>(row_[i]) * columns_ + column_[i] + 1];
    ++placed;
  }
  for (std::size_t c = 0; c < cell_count; ++c) cell_begin_[c + 1] += cell_begin_[c];
  order_.resize(placed);
  // position_ doubles as the scatter cursor per cell: start from each cell's begin.
  for (std::size_t i = 0; i < n; ++i) {
    if (row_[i] == kNotPlaced) {
      position_[i] = 0xFFFFFFFFu;
      continue;
    }
    const std::size_t cell = static_cast<std::size_t>(row_[i]) * columns_ + column_[i];
    position_[i] = cell_begin_[cell];
    ++cell_begin_[cell];
  }
  // cell_begin_[c] now holds the end of cell c: shift back to begins.
  for (std::size_t c = cell_count; c > 0; --c) cell_begin_[c] = cell_begin_[c - 1];
  cell_begin_[0] = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (row_[i] != kNotPlaced) order_[position_[i]] = static_cast<std::uint32_t>(i);
  }
  // Order the few shared cells by azimuth so that a row is a sequence along the ring.
  for (std::size_t c = 0; c < cell_count; ++c) {
    const std::uint32_t b = cell_begin_[c];
    const std::uint32_t e = cell_begin_[c + 1];
    if (e - b < 2) continue;
    std::sort(order_.begin() + b, order_.begin() + e,
              [this](std::uint32_t a, std::uint32_t q) { return azimuth_[a] < azimuth_[q] || (azimuth_[a] == azimuth_[q] && a < q); });
    for (std::uint32_t k = b; k < e; ++k) position_[order_[k]] = k;
  }
}

}  // namespace saloam::range_image
