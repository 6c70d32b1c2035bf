#pragma once
// Smooth-versus-rough vote around each point: counts of smooth and rough returns in a window
// of the range image, from two summed-area tables (constant time per query). Splits segments
// where a hedge grows against a wall: per point, the majority texture nearby decides.

#include <cstdint>
#include <span>
#include <vector>

#include "core/range_image/range_image.hpp"

namespace saloam::labeller {

class TextureVote {
 public:
  /// Builds the tables from per-point textures (kSmooth / kRough, see segment_features.hpp).
  void build(const range_image::RangeImage& image, std::span<const std::uint8_t> texture);
  /// (smooth - rough) count in rows r +- half_rows, columns c +- half_columns (wrapping).
  int vote(int row, int column, int half_rows, int half_columns) const;

 private:
  int count(const std::vector<std::int32_t>& table, int r0, int r1, int c0, int c1) const;
  int rows_ = 0;
  int columns_ = 0;
  std::vector<std::int32_t> smooth_, rough_;  ///< (rows + 1) x (columns + 1) summed-area tables
};

}  // namespace saloam::labeller
