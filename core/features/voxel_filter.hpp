#pragma once
// Voxel down-sampling as PCL's VoxelGrid does it (one centroid per occupied voxel, voxels in
// key order), with a voxel size per label group so that ground can take a coarser one.

#include <array>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "core/preprocess/labelled_point.hpp"
#include "core/preprocess/radix_sort.hpp"
#include "core/semantic/semantic_class.hpp"

namespace saloam::features {

class VoxelFilter {
 public:
  /// Voxel edge per label group, m. With `by_group`, a point's voxel is keyed by its group as
  /// well, so that centroids never mix groups; without, groups are ignored (geometric mode) and
  /// every point takes the kInvalid entry.
  using GroupVoxels = std::array<float, semantic::kLabelGroupCount>;

  /// Appends one point per voxel of the points `selected` from `points` to `out`: the centroid
  /// of x, y, z and of the sweep fraction; label, ring, flags and indices of the voxel's first
  /// point (in `selected` order).
  void run(std::span<const preprocess::LabelledPoint> points, std::span<const std::uint32_t> selected,
           const GroupVoxels& voxel_m, bool by_group, std::vector<preprocess::LabelledPoint>& out);

 private:
  // Runs of consecutive points in one voxel (along a ring most neighbours share a voxel), so
  // that only runs are sorted, then merged by key in order of their first point.
  struct Run {
    std::uint64_t key = 0;
    std::uint32_t first = 0;  // position in `selected` of the run's first point
    std::uint32_t count = 0;
    double x = 0.0, y = 0.0, z = 0.0, s = 0.0;
  };
  /// sorted_: the runs' numbers in key order, a voxel's runs in order of their first point.
  void sort_runs();

  std::vector<Run> runs_;
  std::vector<std::uint32_t> sorted_;
  preprocess::PackedSortBuffers sort_buffers_;
  std::vector<std::pair<std::uint64_t, std::uint32_t>> pairs_;  // sort_runs() without room in a word
};

}  // namespace saloam::features
