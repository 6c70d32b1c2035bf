#include "core/labeller/texture_vote.hpp"

#include <algorithm>

#include "core/labeller/segment_features.hpp"

namespace saloam::labeller {

void TextureVote::build(const range_image::RangeImage& image, std::span<const std::uint8_t> texture) {
  rows_ = image.rows();
  smooth_.build(image, [&](std::uint32_t i) { return texture[i] == kSmooth; });
  rough_.build(image, [&](std::uint32_t i) { return texture[i] == kRough; });
}

int TextureVote::vote(int row, int column, int half_rows, int half_columns) const {
  const int r0 = std::max(0, row - half_rows);
  const int r1 = std::min(rows_ - 1, row + half_rows);
  return smooth_.window(r0, r1, column, half_columns) - rough_.window(r0, r1, column, half_columns);
}

}  // namespace saloam::labeller
