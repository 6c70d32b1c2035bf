#include "core/labeller/texture_vote.hpp"

#include <algorithm>

#include "core/labeller/segment_features.hpp"

namespace saloam::labeller {

void TextureVote::build(const range_image::RangeImage& image, std::span<const std::uint8_t> texture) {
  rows_ = image.rows();
  columns_ = image.columns();
  const std::size_t stride = static_cast<std::size_t>(columns_) + 1;
  smooth_.assign(static_cast<std::size_t>(rows_ + 1) * stride, 0);
  rough_.assign(static_cast<std::size_t>(rows_ + 1) * stride, 0);
  for (std::uint32_t i : image.order()) {
    const std::size_t cell = static_cast<std::size_t>(image.row(i) + 1) * stride + image.column(i) + 1;
    if (texture[i] == kSmooth) ++smooth_[cell];
    if (texture[i] == kRough) ++rough_[cell];
  }
  for (int r = 1; r <= rows_; ++r) {
    for (int c = 1; c <= columns_; ++c) {
      const std::size_t k = static_cast<std::size_t>(r) * stride + static_cast<std::size_t>(c);
      smooth_[k] += smooth_[k - 1] + smooth_[k - stride] - smooth_[k - stride - 1];
      rough_[k] += rough_[k - 1] + rough_[k - stride] - rough_[k - stride - 1];
    }
  }
}

int TextureVote::count(const std::vector<std::int32_t>& t, int r0, int r1, int c0, int c1) const {
  // Inclusive cell ranges [r0, r1] x [c0, c1], already clamped, c0 <= c1 without wrap.
  const std::size_t stride = static_cast<std::size_t>(columns_) + 1;
  const auto at = [&](int r, int c) { return t[static_cast<std::size_t>(r) * stride + static_cast<std::size_t>(c)]; };
  return at(r1 + 1, c1 + 1) - at(r0, c1 + 1) - at(r1 + 1, c0) + at(r0, c0);
}

int TextureVote::vote(int row, int column, int half_rows, int half_columns) const {
  const int r0 = std::max(0, row - half_rows);
  const int r1 = std::min(rows_ - 1, row + half_rows);
  int c0 = column - half_columns;
  int c1 = column + half_columns;
  int s = 0, r = 0;
  const auto add = [&](int a, int b) {
    s += count(smooth_, r0, r1, a, b);
    r += count(rough_, r0, r1, a, b);
  };
  if (c0 < 0) {
    add(c0 + columns_, columns_ - 1);
    c0 = 0;
  }
  if (c1 >= columns_) {
    add(0, c1 - columns_);
    c1 = columns_ - 1;
  }
  add(c0, c1);
  return s - r;
}

}  // namespace saloam::labeller
