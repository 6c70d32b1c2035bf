#pragma once
// Smooth-versus-rough vote around each point: counts of smooth and rough returns in a window
// of the range image, from two cell-count tables (constant time per query). Splits segments
// where a hedge grows against a wall: per point, the majority texture nearby decides.

#include <cstdint>
#include <span>
#include <vector>

#include "core/range_image/cell_counts.hpp"
#include "core/range_image/range_image.hpp"

namespace saloam::labeller {

class TextureVote {
 public:
  /// Builds the tables from per-point textures (kSmooth / kRough, see segment_features.hpp).
  void build(const range_image::RangeImage& image, std::span<const std::uint8_t> texture);
  /// (smooth - rough) count in rows r +- half_rows, columns c +- half_columns (wrapping).
  int vote(int row, int column, int half_rows, int half_columns) const;

 private:
  int rows_ = 0;
  range_image::CellCounts smooth_, rough_;
};

}  // namespace saloam::labeller
