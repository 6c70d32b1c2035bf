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

// Read in the scan's order, written in the image's: the scan is read once, sequentially. The
// arrays are written through local pointers: through the vectors, the compiler reloaded every
// data pointer after each store.
int RangeImage::fill_points(const Scan& scan, std::span<const std::uint32_t> place, std::size_t begin, std::size_t end,
                            float min_range2) {
  const LidarPoint* const points = scan.points.data();
  const std::uint32_t* const to = place.empty() ? nullptr : place.data();
  float* const x = x_.data();
  float* const y = y_.data();
  float* const z = z_.data();
  float* const range = range_.data();
  float* const range_xy = range_xy_.data();
  float* const azimuth = azimuth_.data();
  float* const intensity = intensity_.data();
  std::uint16_t* const row = row_.data();
  std::uint16_t* const column = column_.data();
  int max_ring = -1;
  for (std::size_t j = begin; j < end; ++j) {
    const LidarPoint& p = points[j];
    const std::size_t i = to == nullptr ? j : to[j];
    x[i] = p.x_m;
    y[i] = p.y_m;
    z[i] = p.z_m;
    const float rxy2 = p.x_m * p.x_m + p.y_m * p.y_m;
    const float r2 = rxy2 + p.z_m * p.z_m;
    range_xy[i] = std::sqrt(rxy2);
    range[i] = std::sqrt(r2);
    float az = -fast_atan2(p.y_m, p.x_m);  // clockwise, as the sensor turns
    if (az < 0.0F) az += kTwoPi;
    azimuth[i] = az;
    intensity[i] = p.intensity;
    const bool ok = std::isfinite(r2) && r2 >= min_range2;
    row[i] = ok ? p.ring : kNotPlaced;
    column[i] = ok ? static_cast<std::uint16_t>(column_of(az)) : 0;
    if (ok) max_ring = std::max<int>(max_ring, p.ring);
  }
  return max_ring;
}

// cell_begin_[c + 1] counts cell c's points, and position_ holds each point's rank in its
// cell (in scan order); then the counts become sums over the half's cells. (Both steps read
// and write through local pointers, as fill_points() does.)
std::uint32_t RangeImage::count_cells(std::size_t row_begin, std::size_t row_end) {
  const std::size_t n = row_.size();
  const std::size_t columns = static_cast<std::size_t>(columns_);
  const std::uint16_t* const row = row_.data();
  const std::uint16_t* const column = column_.data();
  std::uint32_t* const position = position_.data();
  std::uint32_t* const cell_begin = cell_begin_.data();
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t r = row[i];
    if (r < row_begin || r >= row_end) continue;  // also the points not placed
    position[i] = cell_begin[r * columns + column[i] + 1]++;
  }
  std::uint32_t sum = 0;
  for (std::size_t c = row_begin * columns; c < row_end * columns; ++c) {
    sum += cell_begin[c + 1];
    cell_begin[c + 1] = sum;
  }
  return sum;
}

// `offset`: the points of the rows below. The lower half (offset 0) leaves its sums alone, for
// the upper half reads the last of them.
void RangeImage::place_points(std::size_t row_begin, std::size_t row_end, std::uint32_t offset) {
  const std::size_t columns = static_cast<std::size_t>(columns_);
  const std::size_t first_cell = row_begin * columns, last_cell = row_end * columns;
  std::uint32_t* const cell_begin = cell_begin_.data();
  if (offset != 0) {
    for (std::size_t c = first_cell + 1; c <= last_cell; ++c) cell_begin[c] += offset;
  }
  const std::size_t n = row_.size();
  const std::uint16_t* const row = row_.data();
  const std::uint16_t* const column = column_.data();
  const float* const azimuth = azimuth_.data();
  std::uint32_t* const position = position_.data();
  std::uint32_t* const order = order_.data();
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t r = row[i];
    if (r == kNotPlaced) {
      if (row_begin == 0) position[i] = 0xFFFFFFFFu;
      continue;
    }
    if (r < row_begin || r >= row_end) continue;
    position[i] += cell_begin[r * columns + column[i]];
    order[position[i]] = static_cast<std::uint32_t>(i);
  }
  // Order the few shared cells by azimuth so that a row is a sequence along the ring (ties by
  // index: one order whatever the sort). Most hold two points: a compare and a swap.
  const auto before = [azimuth](std::uint32_t a, std::uint32_t q) {
    return azimuth[a] < azimuth[q] || (azimuth[a] == azimuth[q] && a < q);
  };
  for (std::size_t c = first_cell; c < last_cell; ++c) {
    const std::uint32_t b = cell_begin[c];
    const std::uint32_t e = cell_begin[c + 1];
    if (e - b < 2) continue;
    if (e - b == 2) {
      if (before(order[b + 1], order[b])) std::swap(order[b], order[b + 1]);
    } else {
      std::sort(order + b, order + e, before);
    }
    for (std::uint32_t k = b; k < e; ++k) position[order[k]] = k;
  }
}

}  // namespace saloam::range_image
