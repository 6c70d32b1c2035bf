#include "core/preprocess/euclidean_clusters.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>

namespace saloam::preprocess {
namespace {

constexpr int kBits = 21;
constexpr std::int64_t kOffset = std::int64_t{1} << (kBits - 1);
constexpr std::uint64_t kMask = (std::uint64_t{1} << kBits) - 1;

std::uint64_t pack(std::int64_t x, std::int64_t y, std::int64_t z) {
  return ((static_cast<std::uint64_t>(x + kOffset) & kMask) << (2 * kBits)) |
         ((static_cast<std::uint64_t>(y + kOffset) & kMask) << kBits) | (static_cast<std::uint64_t>(z + kOffset) & kMask);
}

// Voxels that can hold a point within the tolerance of a point of the centre voxel, for
// voxels of edge tolerance / sqrt(3): up to two voxels away, except the (2, 2, 2) corners; only
// the half with a positive first non-zero offset (the pair is symmetric). As columns: an (x, y)
// offset and its z offsets, which are consecutive keys (z is the key's lowest field), so that
// one search finds a column's voxels.
struct Column {
  int dx, dy, dz_min, dz_max;
};

std::vector<Column> neighbour_columns() {
  std::vector<Column> columns;
  for (int dx = 0; dx <= 2; ++dx) {
    for (int dy = -2; dy <= 2; ++dy) {
      if (dx == 0 && dy < 0) continue;
      if (dx == 0 && dy == 0) {
        columns.push_back({0, 0, 1, 2});
      } else {
        const int reach = std::abs(dx) == 2 && std::abs(dy) == 2 ? 1 : 2;  // no (2, 2, 2) corners
        columns.push_back({dx, dy, -reach, reach});
      }
    }
  }
  return columns;
}

}  // namespace

std::uint32_t EuclideanClusters::find(std::uint32_t voxel) {
  while (parent_[voxel] != voxel) {
    parent_[voxel] = parent_[parent_[voxel]];  // path halving
    voxel = parent_[voxel];
  }
  return voxel;
}

void EuclideanClusters::unite(std::uint32_t a, std::uint32_t b) {
  a = find(a);
  b = find(b);
  // The smaller root wins, so the result does not depend on the order of the unions.
  if (a < b) parent_[b] = a;
  else if (b < a) parent_[a] = b;
}

bool EuclideanClusters::touching(std::span<const LabelledPoint> points, std::uint32_t a, std::uint32_t b,
                                 float tolerance_sq) const {
  for (std::uint32_t i = voxel_begin_[a]; i < voxel_begin_[a + 1]; ++i) {
    const LabelledPoint& p = points[keyed_[i].second];
    for (std::uint32_t j = voxel_begin_[b]; j < voxel_begin_[b + 1]; ++j) {
      const LabelledPoint& q = points[keyed_[j].second];
      const float dx = p.x_m - q.x_m, dy = p.y_m - q.y_m, dz = p.z_m - q.z_m;
      if (dx * dx + dy * dy + dz * dz <= tolerance_sq) return true;
    }
  }
  return false;
}

// keyed_: (voxel key, point) for every point, sorted. The keys order the voxels' cells (x, y, z)
// lexicographically, and so do the cells' offsets from their minima packed into one word with
// the point's index (radix_sort.hpp): when the word has room, the sort is of those words
// (filter 1's movable clustering: 10-15 % faster than with the sort of the pairs; a radix sort
// of the words, not std::sort, then took 0.16-0.18 instead of 0.37-0.44 ms a scan in saloamd),
// and gives the pairs' order.
void EuclideanClusters::sort_by_voxel(std::span<const LabelledPoint> points, float inverse_edge) {
  const auto cell = [inverse_edge](float v) { return static_cast<std::int64_t>(std::floor(v * inverse_edge)); };
  const auto n = static_cast<std::uint32_t>(points.size());
  cells_.resize(n);
  for (std::uint32_t i = 0; i < n; ++i) cells_[i] = {cell(points[i].x_m), cell(points[i].y_m), cell(points[i].z_m)};
  keyed_.resize(n);
  const auto fields = [this](std::uint32_t i) {
    const auto& c = cells_[i];
    return std::array<std::uint64_t, 3>{order_preserving(c[0]), order_preserving(c[1]), order_preserving(c[2])};
  };
  if (sort_by_packed_fields<3>(n, fields, sort_buffers_, sorted_points_)) {
    for (std::uint32_t k = 0; k < n; ++k) {
      const std::uint32_t i = sorted_points_[k];
      keyed_[k] = {pack(cells_[i][0], cells_[i][1], cells_[i][2]), i};
    }
    return;
  }
  for (std::uint32_t i = 0; i < n; ++i) keyed_[i] = {pack(cells_[i][0], cells_[i][1], cells_[i][2]), i};
  std::sort(keyed_.begin(), keyed_.end());
}

// Points in one voxel of edge tolerance / sqrt(3) are within the tolerance of each other, so
// a voxel is connected by construction; voxels are then joined when any of their point pairs
// is within the tolerance: exact single linkage without a search per point.
void EuclideanClusters::run(std::span<const LabelledPoint> points, float tolerance_m) {
  static const std::vector<Column> kColumns = neighbour_columns();
  const auto n = static_cast<std::uint32_t>(points.size());
  sizes_.clear();
  cluster_of_.assign(n, 0);
  if (n == 0) return;

  const float edge = tolerance_m / std::sqrt(3.0F) * (1.0F - 1e-5F);
  const float inverse_edge = 1.0F / edge;
  sort_by_voxel(points, inverse_edge);
  voxel_key_.clear();
  voxel_begin_.clear();
  for (std::uint32_t i = 0; i < n; ++i) {
    if (i == 0 || keyed_[i].first != keyed_[i - 1].first) {
      voxel_key_.push_back(keyed_[i].first);
      voxel_begin_.push_back(i);
    }
  }
  voxel_begin_.push_back(n);
  const auto voxels = static_cast<std::uint32_t>(voxel_key_.size());
  parent_.resize(voxels);
  for (std::uint32_t v = 0; v < voxels; ++v) parent_[v] = v;

  const float tolerance_sq = tolerance_m * tolerance_m;
  // A column's first key grows with the voxel's (the keys order (x, y, z) lexicographically, and
  // a column is a fixed offset): one cursor per column walks forward where a binary search per
  // voxel and column found the same place.
  column_cursor_.assign(kColumns.size(), 0);
  for (std::uint32_t v = 0; v < voxels; ++v) {
    const auto& [x, y, z] = cells_[keyed_[voxel_begin_[v]].second];
    for (std::size_t c = 0; c < kColumns.size(); ++c) {
      const Column& column = kColumns[c];
      const std::uint64_t first = pack(x + column.dx, y + column.dy, z + column.dz_min);
      const std::uint64_t last = pack(x + column.dx, y + column.dy, z + column.dz_max);
      std::uint32_t& cursor = column_cursor_[c];
      while (cursor < voxels && voxel_key_[cursor] < first) ++cursor;
      for (std::uint32_t u = cursor; u < voxels && voxel_key_[u] <= last; ++u) {
        if (find(u) != find(v) && touching(points, v, u, tolerance_sq)) unite(u, v);
      }
    }
  }

  // Number clusters in order of their first point.
  root_of_point_.resize(n);
  for (std::uint32_t v = 0; v < voxels; ++v) {
    const std::uint32_t root = find(v);
    for (std::uint32_t k = voxel_begin_[v]; k < voxel_begin_[v + 1]; ++k) root_of_point_[keyed_[k].second] = root;
  }
  constexpr auto kUnassigned = std::numeric_limits<std::uint32_t>::max();
  id_of_root_.assign(voxels, kUnassigned);
  for (std::uint32_t i = 0; i < n; ++i) {
    std::uint32_t& id = id_of_root_[root_of_point_[i]];
    if (id == kUnassigned) {
      id = static_cast<std::uint32_t>(sizes_.size());
      sizes_.push_back(0);
    }
    cluster_of_[i] = id;
    ++sizes_[id];
  }
}

}  // namespace saloam::preprocess
