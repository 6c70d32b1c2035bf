#pragma once
// The reference features of one label group and one kind (edges or planes) and A-LOAM's
// correspondence rules on them: the nearest point, then the nearest point on its ring and the
// nearest on a neighbouring ring. One k-nearest query over all points usually contains all
// three (the nearest point of a category is the first of that category among the k nearest);
// only when a category is missing is it searched in per-ring trees, built on first use.
// Searches are const and may run on several threads at once (the lazy per-ring builds happen
// once, under std::call_once).

#include <cstdint>
#include <memory>
#include <mutex>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "core/features/feature_set.hpp"
#include "core/preprocess/kd_tree.hpp"

namespace saloam::odometry {

struct SearchGates {
  float max_squared_distance_m2 = 25.0F;  ///< every chosen point closer than this (A-LOAM)
  int nearby_rings = 2;                   ///< other points within +-this many rings (A-LOAM: 2.5)
};

class FeatureIndex {
 public:
  /// Copies and indexes `points`, which must be sorted by ring (FeatureSet invariant).
  void build(std::span<const features::FeaturePoint> points);
  std::size_t size() const { return points_.size(); }
  const std::vector<features::FeaturePoint>& points() const { return points_; }

  /// A line for an edge point: a = the nearest point, b = the nearest point on another ring
  /// within the nearby rings of a's ring (A-LOAM: never two points of one ring).
  bool find_line(const Eigen::Vector3f& query, const SearchGates& gates, Eigen::Vector3d& a, Eigen::Vector3d& b) const;
  /// A plane for a planar point: j = the nearest point, l = the nearest other point on j's
  /// ring, m = the nearest point on another ring within the nearby rings (A-LOAM).
  bool find_plane(const Eigen::Vector3f& query, const SearchGates& gates, Eigen::Vector3d& j, Eigen::Vector3d& l,
                  Eigen::Vector3d& m) const;

 private:
  struct Hit {
    std::uint32_t index = 0;  // into points_
    float squared_distance_m2 = 0.0F;
  };
  static constexpr std::size_t kCandidates = 8;
  struct Candidates {
    std::uint32_t index[kCandidates];
    float squared_distance_m2[kCandidates];
    std::size_t count = 0;
    // Every point of the index within the gate is among them: a category (same ring, other
    // ring) missing from them is absent, and needs no per-ring search.
    bool complete = false;
  };
  /// The k nearest points within the gate; false when there is none.
  bool nearest(const Eigen::Vector3f& query, float gate_m2, Candidates& candidates) const;
  struct Neighbourhood {
    Candidates candidates;
    std::uint32_t first = 0;  // the nearest point
    std::size_t ring = 0;     // its ring
  };
  bool neighbourhood(const Eigen::Vector3f& query, const SearchGates& gates, Neighbourhood& near) const;
  /// The nearest point on the nearest point's ring (itself excluded) / on another nearby ring.
  bool on_same_ring(const Eigen::Vector3f& query, const SearchGates& gates, const Neighbourhood& near, Hit& hit) const;
  bool on_other_ring(const Eigen::Vector3f& query, const SearchGates& gates, const Neighbourhood& near, Hit& hit) const;
  /// The first candidate after the nearest on `ring` (same) or on another nearby ring.
  bool pick(const Candidates& candidates, std::size_t ring, bool same_ring, const SearchGates& gates, Hit& hit) const;
  const preprocess::KdTree<features::FeaturePoint>& ring_tree(std::size_t ring) const;
  /// Nearest point of `ring` other than `exclude`, closer than the current `best`.
  void nearest_in_ring(const Eigen::Vector3f& query, std::size_t ring, std::uint32_t exclude, Hit& best,
                       bool& found) const;
  void nearest_on_other_rings(const Eigen::Vector3f& query, std::size_t ring, const SearchGates& gates, Hit& best,
                              bool& found) const;
  Eigen::Vector3d position(std::uint32_t index) const;

  std::vector<features::FeaturePoint> points_;
  std::vector<std::uint32_t> ring_begin_;  // points_ of ring r: [ring_begin_[r], ring_begin_[r + 1])
  preprocess::KdTree<features::FeaturePoint> all_;
  // Per-ring trees for the rare searches the k nearest do not settle; built on first use, by
  // whichever searching thread needs one first.
  mutable std::vector<preprocess::KdTree<features::FeaturePoint>> by_ring_;
  std::unique_ptr<std::once_flag[]> ring_built_;  // per ring; renewed by build()
};

}  // namespace saloam::odometry
