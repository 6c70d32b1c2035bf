#include "core/mapping/dynamic_filter.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace saloam::mapping {

std::uint64_t cluster_key(std::uint64_t scan_index, std::uint32_t label, std::uint16_t movable_cluster,
                          std::uint32_t point_index) {
  // scan index (32 bits) | source (2 bits) | id (30 bits): keys of later scans sort after.
  std::uint64_t source = 3;
  std::uint64_t id = point_index;
  if (semantic::instance_id(label) != 0) {
    source = 1;
    id = semantic::instance_id(label);
  } else if (movable_cluster != 0) {
    source = 2;
    id = movable_cluster;
  }
  return ((scan_index & 0xFFFFFFFFu) << 32) | (source << 30) | (id & 0x3FFFFFFFu);
}

DynamicFilter::DynamicFilter(DynamicFilterConfig config) : config_(config) {}

DynamicFilter::Evidence DynamicFilter::evidence(const map::MapPoint& p, const Eigen::Isometry3f& T_lidar_world,
                                                const VisibilityImage& image) const {
  const Eigen::Vector3f p_lidar = T_lidar_world * Eigen::Vector3f(p.x_m, p.y_m, p.z_m);
  VisibilitySample sample;
  if (!image.lookup(p_lidar, sample) || !std::isfinite(sample.center_range_m)) return Evidence::kNone;
  const float margin = config_.range_margin_m + config_.range_margin_fraction * sample.point_range_m;
  if (sample.neighbourhood_range_m > sample.point_range_m + margin) return Evidence::kSeenThrough;
  if (std::fabs(sample.center_range_m - sample.point_range_m) > margin) return Evidence::kNone;  // occluded, or between
  // Labels are compared only for points that have a label group (semantic mode) in a scan with labels.
  if (image.has_labels() && p.group != semantic::LabelGroup::kInvalid && sample.center_group != p.group) {
    return Evidence::kOtherLabel;
  }
  return Evidence::kSeenAgain;
}

void DynamicFilter::update_map(map::CubeMap& map, std::span<const std::uint32_t> slots,
                               const Eigen::Isometry3d& T_world_lidar, const VisibilityImage& image,
                               DynamicFilterCounters& counters) const {
  if (!config_.enabled || image.empty()) return;
  const Eigen::Isometry3f T_lidar_world = T_world_lidar.inverse().cast<float>();
  const Eigen::Vector3f sensor = T_world_lidar.translation().cast<float>();
  const float max2 = config_.max_check_range_m * config_.max_check_range_m;
  const auto score = [&](map::MapPoint& p) {
    const float dx = p.x_m - sensor.x(), dy = p.y_m - sensor.y(), dz = p.z_m - sensor.z();
    if (dx * dx + dy * dy + dz * dz > max2) return false;
    ++counters.checked;
    switch (evidence(p, T_lidar_world, image)) {
      case Evidence::kNone:
        return false;
      case Evidence::kSeenAgain:
        ++counters.seen_again;
        p.stability = std::min(p.stability + config_.hit_log_odds, (p.flags & map::kMapPointMovable) != 0
                                                                        ? config_.movable_max_log_odds
                                                                        : config_.max_log_odds);
        return false;
      case Evidence::kSeenThrough:
        ++counters.seen_through;
        p.stability -= config_.see_through_log_odds;
        break;
      case Evidence::kOtherLabel:
        ++counters.label_conflicts;
        p.stability -= (p.flags & map::kMapPointMovable) != 0 ? config_.movable_label_penalty
                                                               : config_.static_label_penalty;
        break;
    }
    const bool remove = p.stability < config_.delete_below_log_odds;
    if (remove) ++counters.deleted;
    return remove;
  };
  for (const std::uint32_t slot : slots) {
    for (const auto kind : {map::FeatureKind::kEdge, map::FeatureKind::kPlane}) map.update_and_erase(slot, kind, score);
  }
}

void DynamicFilter::tally(std::span<const std::uint64_t> keys, std::vector<ClusterTally>& clusters) {
  clusters.clear();
  for (std::size_t i = 0; i < keys.size(); ++i) {
    if (clusters.empty() || clusters.back().cluster != keys[i]) {
      clusters.push_back({keys[i], static_cast<std::uint32_t>(i), 0, 0, 0});
    }
    ++clusters.back().count;
  }
}

void DynamicFilter::decide_pending(const Eigen::Isometry3d& T_world_lidar, const VisibilityImage& image,
                                   std::array<std::vector<map::MapPoint>, map::kFeatureKinds>& insert,
                                   DynamicFilterCounters& counters) {
  if (pending_.empty()) return;
  const Eigen::Isometry3f T_lidar_world = T_world_lidar.inverse().cast<float>();
  keys_.clear();
  for (const auto& p : pending_) keys_.push_back(p.cluster);
  tally(keys_, clusters_);
  for (auto& cluster : clusters_) {
    for (std::uint32_t i = cluster.first; i < cluster.first + cluster.count; ++i) {
      const Evidence e = image.empty() ? Evidence::kNone : evidence(pending_[i].point, T_lidar_world, image);
      if (e == Evidence::kSeenAgain) ++cluster.positive;
      if (e == Evidence::kSeenThrough || e == Evidence::kOtherLabel) ++cluster.negative;
    }
  }
  kept_.clear();
  for (const auto& cluster : clusters_) {
    const auto points = std::span<PendingPoint>(pending_).subspan(cluster.first, cluster.count);
    if (cluster.negative > 0 && cluster.negative >= cluster.positive) {
      counters.pending_rejected += cluster.count;
    } else if (cluster.positive > 0) {
      counters.pending_confirmed += cluster.count;
      for (const auto& p : points) {
        map::MapPoint confirmed = p.point;
        confirmed.stability = config_.initial_log_odds + config_.hit_log_odds;
        insert[static_cast<std::size_t>(p.kind)].push_back(confirmed);
      }
    } else if (points[0].age + 1 > config_.pending_max_scans) {
      counters.pending_expired += cluster.count;
    } else {
      for (auto p : points) {
        ++p.age;
        kept_.push_back(p);
      }
    }
  }
  pending_.swap(kept_);
}

void DynamicFilter::gate(std::span<const MapCandidate> candidates,
                         std::array<std::vector<map::MapPoint>, map::kFeatureKinds>& insert,
                         DynamicFilterCounters& counters) {
  order_.clear();
  for (std::uint32_t i = 0; i < candidates.size(); ++i) {
    const MapCandidate& c = candidates[i];
    if (!config_.enabled || (c.point.flags & map::kMapPointMovable) == 0) {
      insert[static_cast<std::size_t>(c.kind)].push_back(c.point);
    } else {
      order_.push_back(i);
    }
  }
  counters.movable_features += static_cast<std::uint32_t>(order_.size());
  if (order_.empty()) return;
  std::stable_sort(order_.begin(), order_.end(),
                   [&](std::uint32_t a, std::uint32_t b) { return candidates[a].cluster < candidates[b].cluster; });
  keys_.clear();
  for (const std::uint32_t i : order_) keys_.push_back(candidates[i].cluster);
  tally(keys_, clusters_);
  for (auto& cluster : clusters_) {
    for (std::uint32_t k = cluster.first; k < cluster.first + cluster.count; ++k) {
      if (candidates[order_[k]].supported) ++cluster.positive;
    }
    const bool inserted = cluster.positive > 0 &&
                          static_cast<float>(cluster.positive) >= config_.min_supported_fraction * static_cast<float>(cluster.count);
    for (std::uint32_t k = cluster.first; k < cluster.first + cluster.count; ++k) {
      const MapCandidate& c = candidates[order_[k]];
      if (inserted) {
        insert[static_cast<std::size_t>(c.kind)].push_back(c.point);
      } else {
        pending_.push_back({c.point, c.kind, c.cluster, 0});
      }
    }
    (inserted ? counters.movable_inserted : counters.movable_held) += cluster.count;
  }
}

}  // namespace saloam::mapping
