#pragma once
// Euclidean clustering: points closer than a tolerance share a cluster (single linkage),
// deterministic: cluster ids follow the smallest point index in each cluster.

#include <array>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "core/preprocess/labelled_point.hpp"
#include "core/preprocess/radix_sort.hpp"

namespace saloam::preprocess {

class EuclideanClusters {
 public:
  /// Clusters `points`; afterwards cluster_of()[i] is the cluster of point i, 0..count()-1,
  /// numbered in the order of each cluster's first point.
  void run(std::span<const LabelledPoint> points, float tolerance_m);
  const std::vector<std::uint32_t>& cluster_of() const { return cluster_of_; }
  const std::vector<std::uint32_t>& cluster_sizes() const { return sizes_; }
  std::size_t count() const { return sizes_.size(); }

 private:
  std::uint32_t find(std::uint32_t voxel);
  void unite(std::uint32_t a, std::uint32_t b);
  bool touching(std::span<const LabelledPoint> points, std::uint32_t a, std::uint32_t b, float tolerance_sq) const;
  /// keyed_ for points in voxels of edge 1 / inverse_edge, and cells_.
  void sort_by_voxel(std::span<const LabelledPoint> points, float inverse_edge);

  std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed_;  // (voxel key, point), sorted
  std::vector<std::array<std::int64_t, 3>> cells_;             // per point: its voxel's cell
  PackedSortBuffers sort_buffers_;                             // sort_by_voxel()
  std::vector<std::uint32_t> sorted_points_;                   // sort_by_voxel(): points in voxel order
  std::vector<std::uint64_t> voxel_key_;                       // per voxel, ascending
  std::vector<std::uint32_t> voxel_begin_;                     // per voxel + 1: range in keyed_
  std::vector<std::uint32_t> parent_;                          // union-find over voxels
  std::vector<std::uint32_t> column_cursor_;                   // per neighbour column: where its keys begin
  std::vector<std::uint32_t> root_of_point_;
  std::vector<std::uint32_t> id_of_root_;
  std::vector<std::uint32_t> cluster_of_;
  std::vector<std::uint32_t> sizes_;
};

}  // namespace saloam::preprocess
