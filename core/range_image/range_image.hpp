#pragma once
// A range image of a scan: rows are rings (0 = lowest beam), columns are azimuth bins. Every
// point keeps its place: a cell may hold several points (KITTI's motion compensation and dual
// returns put two points in one bin) or none (no return). Points of a row are stored in
// column order, so a ring is also a sequence of points to walk along.

#include <algorithm>
#include <cstdint>
#include <numbers>
#include <span>
#include <vector>

#include "core/scan/scan.hpp"

namespace saloam::parallel {
class HelperThread;
}

namespace saloam::range_image {

struct RangeImageConfig {
  int columns = 2048;          ///< azimuth bins per revolution (HDL-64E: about 2083 firings)
  float min_range_m = 0.5F;    ///< closer returns (sensor housing, noise) are not placed
};

class RangeImage {
 public:
  /// Sentinel row of points that were not placed (non-finite, or closer than min_range_m).
  static constexpr std::uint16_t kNotPlaced = 0xFFFF;

  /// Builds the image of `scan`, reusing storage. Rows = largest ring + 1. With `place` (a
  /// permutation, such as the scan's points grouped by ring), scan.points[j] is the image's
  /// point place[j]; without, it is point j. With a helper, in two halves (the same image).
  void build(const Scan& scan, const RangeImageConfig& config = {}, std::span<const std::uint32_t> place = {},
             parallel::HelperThread* helper = nullptr);

  int rows() const { return rows_; }
  int columns() const { return columns_; }
  std::size_t point_count() const { return row_.size(); }
  std::size_t placed_count() const { return order_.size(); }

  // Per point, indexed like scan.points (or as `place` put them).
  bool placed(std::uint32_t i) const { return row_[i] != kNotPlaced; }
  std::uint16_t row(std::uint32_t i) const { return row_[i]; }
  std::uint16_t column(std::uint32_t i) const { return column_[i]; }
  /// Position of point i in order(): its place in its ring's sequence.
  std::uint32_t position(std::uint32_t i) const { return position_[i]; }
  float x(std::uint32_t i) const { return x_[i]; }
  float y(std::uint32_t i) const { return y_[i]; }
  float z(std::uint32_t i) const { return z_[i]; }
  float range(std::uint32_t i) const { return range_[i]; }        ///< 3-D range, m
  float range_xy(std::uint32_t i) const { return range_xy_[i]; }  ///< horizontal range, m
  float azimuth(std::uint32_t i) const { return azimuth_[i]; }    ///< clockwise from x, [0, 2 pi)
  float intensity(std::uint32_t i) const { return intensity_[i]; }

  /// Placed points, row by row, in column order within a row.
  std::span<const std::uint32_t> order() const { return order_; }
  /// Points of one row, in column order.
  std::span<const std::uint32_t> row_points(int r) const {
    return cells(r, 0, columns_);
  }
  /// Points of cell (r, c), c in [0, columns).
  std::span<const std::uint32_t> cell(int r, int c) const { return cells(r, c, c + 1); }
  /// Points of cells (r, c0) .. (r, c1 - 1), 0 <= c0 <= c1 <= columns (no wrap).
  std::span<const std::uint32_t> cells(int r, int c0, int c1) const {
    const std::size_t base = static_cast<std::size_t>(r) * static_cast<std::size_t>(columns_);
    const std::uint32_t b = cell_begin_[base + static_cast<std::size_t>(c0)];
    const std::uint32_t e = cell_begin_[base + static_cast<std::size_t>(c1)];
    return std::span<const std::uint32_t>(order_).subspan(b, e - b);
  }
  /// Index into order() of the first point of row r, and one past its last.
  std::uint32_t row_begin(int r) const { return cell_begin_[static_cast<std::size_t>(r) * columns_]; }
  std::uint32_t row_end(int r) const { return cell_begin_[static_cast<std::size_t>(r + 1) * columns_]; }

  /// The first row of the upper half of the placed points (rows below it hold at most half):
  /// where a stage whose work follows the returns splits its rows between two threads.
  int middle_row() const {
    int r = 0;
    while (r < rows_ && 2 * static_cast<std::size_t>(row_end(r)) <= order_.size()) ++r;
    return r;
  }

  /// Column of a clockwise azimuth in [0, 2 pi). Inline: the image's build calls it per point.
  int column_of(float azimuth_rad) const {
    const int c = static_cast<int>(azimuth_rad * (static_cast<float>(columns_) / (2.0F * std::numbers::pi_v<float>)));
    return std::clamp(c, 0, columns_ - 1);
  }
  /// A column index brought back into [0, columns) (for c within one revolution of it).
  int wrap_column(int c) const { return c < 0 ? c + columns_ : (c >= columns_ ? c - columns_ : c); }
  /// Position in order() of the return `offset` places along the ring from the one at
  /// `position` of row r, circularly (|offset| smaller than the ring's length).
  std::uint32_t along_ring(int r, std::uint32_t position, int offset) const {
    const std::int64_t begin = row_begin(r);
    const std::int64_t length = static_cast<std::int64_t>(row_end(r)) - begin;
    std::int64_t k = static_cast<std::int64_t>(position) - begin + offset;
    if (k < 0) k += length;
    if (k >= length) k -= length;
    return static_cast<std::uint32_t>(begin + k);
  }

 private:
  // The steps of build(), each run for one half (of the points, or of the rows).
  int fill_points(const Scan& scan, std::span<const std::uint32_t> place, std::size_t begin, std::size_t end,
                  float min_range2);
  std::uint32_t count_cells(std::size_t row_begin, std::size_t row_end);
  void place_points(std::size_t row_begin, std::size_t row_end, std::uint32_t offset);

  int rows_ = 0;
  int columns_ = 0;
  std::vector<float> x_, y_, z_, range_, range_xy_, azimuth_, intensity_;
  std::vector<std::uint16_t> row_, column_;
  std::vector<std::uint32_t> position_;
  std::vector<std::uint32_t> order_;
  std::vector<std::uint32_t> cell_begin_;  ///< rows * columns + 1 offsets into order_
};

}  // namespace saloam::range_image
