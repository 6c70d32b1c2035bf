#include "core/range_image/cell_counts.hpp"

namespace saloam::range_image {

void CellCounts::start(const RangeImage& image) {
  rows_ = image.rows();
  columns_ = image.columns();
  table_.assign(static_cast<std::size_t>(rows_ + 1) * (static_cast<std::size_t>(columns_) + 1), 0);
}

// Each row's running sum stays in a register: summed through the cell to the left, each cell
// waited for the store of the one before it. (Integer sums: the same table either way.)
void CellCounts::sum() {
  const std::size_t stride = static_cast<std::size_t>(columns_) + 1;
  std::int32_t* const table = table_.data();
  for (int r = 1; r <= rows_; ++r) {
    std::int32_t* const row = table + static_cast<std::size_t>(r) * stride;
    const std::int32_t* const above = row - stride;
    std::int32_t row_sum = 0;
    for (int c = 1; c <= columns_; ++c) {
      row_sum += row[c];
      row[c] = above[c] + row_sum;
    }
  }
}

}  // namespace saloam::range_image
