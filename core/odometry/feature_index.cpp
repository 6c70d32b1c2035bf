#include "core/odometry/feature_index.hpp"

#include <algorithm>
#include <cassert>
#include <cstdlib>

namespace saloam::odometry {

void FeatureIndex::build(std::span<const features::FeaturePoint> points) {
  points_.assign(points.begin(), points.end());
  assert(std::is_sorted(points_.begin(), points_.end(),
                        [](const auto& a, const auto& b) { return a.ring < b.ring; }));
  const std::size_t rings = points_.empty() ? 0 : points_.back().ring + 1U;
  ring_begin_.assign(rings + 1, 0);
  for (const auto& p : points_) ++ring_begin_[p.ring + 1U];
  for (std::size_t r = 0; r < rings; ++r) ring_begin_[r + 1] += ring_begin_[r];
  all_.build(points_);
  if (by_ring_.size() < rings) by_ring_.resize(rings);
  ring_built_ = std::make_unique<std::once_flag[]>(rings);
}

const preprocess::KdTree<features::FeaturePoint>& FeatureIndex::ring_tree(std::size_t ring) const {
  std::call_once(ring_built_[ring], [this, ring] {
    by_ring_[ring].build(std::span(points_).subspan(ring_begin_[ring], ring_begin_[ring + 1] - ring_begin_[ring]));
  });
  return by_ring_[ring];
}

Eigen::Vector3d FeatureIndex::position(std::uint32_t index) const {
  const auto& p = points_[index];
  return {p.x_m, p.y_m, p.z_m};
}

// A category missing from the k nearest within the gate is either absent within it (fewer than
// k are that close, or the index has only k points: complete) or farther than the k-th: only
// then is it searched per ring.
bool FeatureIndex::nearest(const Eigen::Vector3f& query, float gate_m2, Candidates& candidates) const {
  candidates.count =
      all_.nearest_k(query.data(), kCandidates, candidates.index, candidates.squared_distance_m2, gate_m2);
  candidates.complete = candidates.count < kCandidates || candidates.count == points_.size();
  return candidates.count > 0;
}

bool FeatureIndex::pick(const Candidates& candidates, std::size_t ring, bool same_ring, const SearchGates& gates,
                        Hit& hit) const {
  for (std::size_t k = 1; k < candidates.count; ++k) {  // all within the gate
    const auto r = static_cast<std::ptrdiff_t>(points_[candidates.index[k]].ring);
    const auto offset = std::abs(r - static_cast<std::ptrdiff_t>(ring));
    if (same_ring ? offset == 0 : (offset != 0 && offset <= gates.nearby_rings)) {
      hit = {candidates.index[k], candidates.squared_distance_m2[k]};
      return true;
    }
  }
  return false;
}

void FeatureIndex::nearest_in_ring(const Eigen::Vector3f& query, std::size_t ring, std::uint32_t exclude, Hit& best,
                                   bool& found) const {
  if (ring + 1 >= ring_begin_.size()) return;
  std::uint32_t index[2];
  float squared[2];
  const std::size_t n = ring_tree(ring).nearest_k(query.data(), 2, index, squared, best.squared_distance_m2);
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint32_t global = ring_begin_[ring] + index[k];
    if (global == exclude) continue;
    if (squared[k] < best.squared_distance_m2) {
      best = {global, squared[k]};
      found = true;
    }
    break;  // the nearer of the two that is not excluded
  }
}

void FeatureIndex::nearest_on_other_rings(const Eigen::Vector3f& query, std::size_t ring, const SearchGates& gates,
                                          Hit& best, bool& found) const {
  const std::size_t lo = ring >= static_cast<std::size_t>(gates.nearby_rings) ? ring - gates.nearby_rings : 0;
  const std::size_t hi = ring + static_cast<std::size_t>(gates.nearby_rings);
  constexpr std::uint32_t kNone = ~std::uint32_t{0};
  for (std::size_t r = lo; r <= hi; ++r) {
    if (r != ring) nearest_in_ring(query, r, kNone, best, found);
  }
}

bool FeatureIndex::neighbourhood(const Eigen::Vector3f& query, const SearchGates& gates, Neighbourhood& near) const {
  if (!nearest(query, gates.max_squared_distance_m2, near.candidates)) return false;
  near.first = near.candidates.index[0];
  near.ring = points_[near.first].ring;
  return true;
}

bool FeatureIndex::on_same_ring(const Eigen::Vector3f& query, const SearchGates& gates, const Neighbourhood& near,
                                Hit& hit) const {
  hit = {0, gates.max_squared_distance_m2};
  bool found = pick(near.candidates, near.ring, true, gates, hit);
  if (!found && !near.candidates.complete) nearest_in_ring(query, near.ring, near.first, hit, found);
  return found;
}

bool FeatureIndex::on_other_ring(const Eigen::Vector3f& query, const SearchGates& gates, const Neighbourhood& near,
                                 Hit& hit) const {
  hit = {0, gates.max_squared_distance_m2};
  bool found = pick(near.candidates, near.ring, false, gates, hit);
  if (!found && !near.candidates.complete) nearest_on_other_rings(query, near.ring, gates, hit, found);
  return found;
}

bool FeatureIndex::find_line(const Eigen::Vector3f& query, const SearchGates& gates, Eigen::Vector3d& a,
                             Eigen::Vector3d& b) const {
  Neighbourhood near;
  Hit second;
  if (!neighbourhood(query, gates, near) || !on_other_ring(query, gates, near, second)) return false;
  a = position(near.first);
  b = position(second.index);
  return true;
}

bool FeatureIndex::find_plane(const Eigen::Vector3f& query, const SearchGates& gates, Eigen::Vector3d& j,
                              Eigen::Vector3d& l, Eigen::Vector3d& m) const {
  Neighbourhood near;
  Hit same, other;
  if (!neighbourhood(query, gates, near) || !on_same_ring(query, gates, near, same) ||
      !on_other_ring(query, gates, near, other)) {
    return false;
  }
  j = position(near.first);
  l = position(same.index);
  m = position(other.index);
  return true;
}

}  // namespace saloam::odometry
