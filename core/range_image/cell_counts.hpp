#pragma once
// How many of a range image's returns pass a test, in any window of rows and (wrapping)
// columns, in constant time: a summed-area table over the image's cells. The labeller's
// terrain test (rough ground around a return) and its texture vote (smooth against rough
// returns around a point) both count this way.

#include <cstdint>
#include <vector>

#include "core/range_image/range_image.hpp"

namespace saloam::range_image {

class CellCounts {
 public:
  /// Counts the placed points i of `image` with counted(i); reuses its storage.
  template <typename Counted>
  void build(const RangeImage& image, Counted&& counted) {
    start(image);
    const std::size_t stride = static_cast<std::size_t>(columns_) + 1;
    for (std::uint32_t i : image.order()) {
      if (counted(i)) ++table_[static_cast<std::size_t>(image.row(i) + 1) * stride + image.column(i) + 1];
    }
    sum();
  }

  /// Count in rows [r0, r1] (within the image) and columns c - h .. c + h, wrapping past
  /// column 0 (h smaller than the image's width).
  int window(int r0, int r1, int c, int h) const {
    int c0 = c - h, c1 = c + h, count = 0;
    if (c0 < 0) {
      count += box(r0, r1, c0 + columns_, columns_ - 1);
      c0 = 0;
    }
    if (c1 >= columns_) {
      count += box(r0, r1, 0, c1 - columns_);
      c1 = columns_ - 1;
    }
    return count + box(r0, r1, c0, c1);
  }

 private:
  void start(const RangeImage& image);  ///< zero counts, (rows + 1) x (columns + 1)
  void sum();                           ///< per-cell counts -> summed-area table
  /// Rows [r0, r1] x columns [c0, c1], inclusive, no wrap.
  int box(int r0, int r1, int c0, int c1) const {
    const std::size_t stride = static_cast<std::size_t>(columns_) + 1;
    const auto at = [&](int r, int c) { return table_[static_cast<std::size_t>(r) * stride + static_cast<std::size_t>(c)]; };
    return at(r1 + 1, c1 + 1) - at(r0, c1 + 1) - at(r1 + 1, c0) + at(r0, c0);
  }

  int rows_ = 0;
  int columns_ = 0;
  std::vector<std::int32_t> table_;  ///< entry (r + 1, c + 1): the count in rows 0..r, columns 0..c
};

}  // namespace saloam::range_image
