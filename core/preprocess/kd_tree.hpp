#pragma once
// A nanoflann k-d tree over any vector of points with x_m, y_m, z_m members (LabelledPoint,
// LidarPoint). Single-threaded build and search: results depend only on the input order.

#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <utility>
#include <vector>

#include <nanoflann.hpp>

namespace saloam::preprocess {

template <typename Point>
class KdTree {
 public:
  /// Indexes `points`, which must outlive the tree and stay unchanged until the next build().
  /// Indices returned are positions in `points`.
  void build(std::span<const Point> points) {
    adaptor_->points = points;
    if (!index_) {
      index_ = std::make_unique<Index>(3, *adaptor_, nanoflann::KDTreeSingleIndexAdaptorParams(kLeafSize));
    } else {
      index_->buildIndex();
    }
  }
  std::size_t size() const { return adaptor_->points.size(); }

  /// The k nearest points closer than sqrt(below_m2), nearest first; returns how many were
  /// found (< k if fewer are that close). `indices` and `squared_distances_m2` hold at least k
  /// entries. The points found are those an unbounded search finds first, in the same order:
  /// the bound only spares the search the branches beyond it, which a caller that gates its
  /// matches would visit only to reject what they hold.
  std::size_t nearest_k(const float query[3], std::size_t k, std::uint32_t* indices, float* squared_distances_m2,
                        float below_m2 = std::numeric_limits<float>::max()) const {
    if (size() == 0 || k == 0) return 0;
    nanoflann::KNNResultSet<float, std::uint32_t> result(k);
    result.init(indices, squared_distances_m2);
    squared_distances_m2[k - 1] = below_m2;  // the result set's worst distance until it holds k
    index_->findNeighbors(result, query, nanoflann::SearchParams());
    return result.size();
  }

  /// Nearest point to (x, y, z): false when the tree is empty.
  bool nearest(const float query[3], std::uint32_t& index, float& squared_distance_m2) const {
    return nearest_k(query, 1, &index, &squared_distance_m2) == 1;
  }

  /// Every point within sqrt(squared_radius_m2) of the query, sorted by distance.
  void within(const float query[3], float squared_radius_m2,
              std::vector<std::pair<std::uint32_t, float>>& matches) const {
    matches.clear();
    if (size() == 0) return;
    index_->radiusSearch(query, squared_radius_m2, matches, nanoflann::SearchParams(32, 0.0F, true));
  }

 private:
  struct Adaptor {
    std::span<const Point> points;
    std::size_t kdtree_get_point_count() const { return points.size(); }
    float kdtree_get_pt(std::size_t i, std::size_t dim) const {
      const Point& p = points[i];
      return dim == 0 ? p.x_m : (dim == 1 ? p.y_m : p.z_m);
    }
    template <class BoundingBox>
    bool kdtree_get_bbox(BoundingBox& /*box*/) const { return false; }
  };
  using Index = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, Adaptor>, Adaptor, 3,
                                                    std::uint32_t>;
  // Larger leaves build faster; 24 costs the searches less than it saves (callgrind on KITTI).
  static constexpr std::size_t kLeafSize = 24;

  // On the heap: the index keeps a reference to it, and the tree stays movable.
  std::unique_ptr<Adaptor> adaptor_ = std::make_unique<Adaptor>();
  std::unique_ptr<Index> index_;
};

}  // namespace saloam::preprocess
