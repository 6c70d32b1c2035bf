#include "core/range_image/range_image.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "core/parallel/helper_thread.hpp"
#include "core/range_image/fast_atan2.hpp"

namespace saloam::range_image {
namespace {

constexpr float kTwoPi = 2.0F * std::numbers::pi_v<float>;

}  // namespace

int RangeImage::column_of(float azimuth_rad) const {
  const int c = static_cast<int>(azimuth_rad * (static_cast<float>(columns_) / kTwoPi));
  return std::clamp(c, 0, columns_ - 1);
}

// In three steps, each in two halves on the helper (the same image as with one thread): the
// points' values, written where the image keeps them; then the cells' counts and the points'
// ranks within their cells, for the lower and the upper half of the rows; then the cells'
// offsets and the points' places in order(). Counting per row half, not per point half,
// keeps every cell's points in the scan's order without merging two sets of counts.
void RangeImage::build(const Scan& scan, const RangeImageConfig& config, std::span<const std::uint32_t> place,
                       parallel::HelperThread* helper) {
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
  const std::size_t mid = n / 2;
  int max_ring[2] = {-1, -1};
  parallel::fork_join(
      helper, [&] { max_ring[0] = fill_points(scan, place, 0, mid, min_range2); },
      [&] { max_ring[1] = fill_points(scan, place, mid, n, min_range2); });
  rows_ = std::max(max_ring[0], max_ring[1]) + 1;

  // Stable counting sort of the placed points by cell, the lower rows on this thread and the
  // upper rows on the helper: each half counts its cells and sums the counts from 0, then the
  // upper half adds the lower half's total.
  const std::size_t cell_count = static_cast<std::size_t>(rows_) * static_cast<std::size_t>(columns_);
  const std::size_t mid_row = static_cast<std::size_t>(rows_ / 2);
  cell_begin_.assign(cell_count + 1, 0);
  std::uint32_t placed_below = 0, placed_above = 0;
  parallel::fork_join(
      helper, [&] { placed_below = count_cells(0, mid_row); },
      [&] { placed_above = count_cells(mid_row, static_cast<std::size_t>(rows_)); });
  order_.resize(static_cast<std::size_t>(placed_below) + placed_above);
  parallel::fork_join(
      helper, [&] { place_points(0, mid_row, 0); },
      [&] { place_points(mid_row, static_cast<std::size_t>(rows_), placed_below); });
}

// Read in the scan's order, written in the image's: the scan is read once, sequentially.
int RangeImage::fill_points(const Scan& scan, std::span<const std::uint32_t> place, std::size_t begin, std::size_t end,
                            float min_range2) {
  int max_ring = -1;
  for (std::size_t j = begin; j < end; ++j) {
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
    column_[i] = ok ? static_cast<std::uint16_t>(column_of(az)) : 0;
    if (ok) max_ring = std::max<int>(max_ring, p.ring);
  }
  return max_ring;
}

// cell_begin_[c + 1] counts cell c's points, and position_ holds each point's rank in its
// cell (in scan order); then the counts become sums over the half's cells.
std::uint32_t RangeImage::count_cells(std::size_t row_begin, std::size_t row_end) {
  const std::size_t n = row_.size();
  const std::size_t columns = static_cast<std::size_t>(columns_);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t r = row_[i];
    if (r < row_begin || r >= row_end) continue;  // also the points not placed
    position_[i] = cell_begin_[r * columns + column_[i] + 1]++;
  }
  std::uint32_t sum = 0;
  for (std::size_t c = row_begin * columns; c < row_end * columns; ++c) {
    sum += cell_begin_[c + 1];
    cell_begin_[c + 1] = sum;
  }
  return sum;
}

// `offset`: the points of the rows below. The lower half (offset 0) leaves its sums alone, for
// the upper half reads the last of them.
void RangeImage::place_points(std::size_t row_begin, std::size_t row_end, std::uint32_t offset) {
  const std::size_t columns = static_cast<std::size_t>(columns_);
  const std::size_t first_cell = row_begin * columns, last_cell = row_end * columns;
  if (offset != 0) {
    for (std::size_t c = first_cell + 1; c <= last_cell; ++c) cell_begin_[c] += offset;
  }
  const std::size_t n = row_.size();
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t r = row_[i];
    if (r == kNotPlaced) {
      if (row_begin == 0) position_[i] = 0xFFFFFFFFu;
      continue;
    }
    if (r < row_begin || r >= row_end) continue;
    position_[i] += cell_begin_[r * columns + column_[i]];
    order_[position_[i]] = static_cast<std::uint32_t>(i);
  }
  // Order the few shared cells by azimuth so that a row is a sequence along the ring.
  for (std::size_t c = first_cell; c < last_cell; ++c) {
    const std::uint32_t b = cell_begin_[c];
    const std::uint32_t e = cell_begin_[c + 1];
    if (e - b < 2) continue;
    std::sort(order_.begin() + b, order_.begin() + e,
              [this](std::uint32_t a, std::uint32_t q) { return azimuth_[a] < azimuth_[q] || (azimuth_[a] == azimuth_[q] && a < q); });
    for (std::uint32_t k = b; k < e; ++k) position_[order_[k]] = k;
  }
}

}  // namespace saloam::range_image
