#include "core/preprocess/filter.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace saloam::preprocess {

using semantic::semantic_id;

Filter::Filter(FilterConfig config, parallel::HelperThread* helper) : config_(config), helper_(helper) {
  for (std::size_t id = 0; id < kIdTableSize; ++id) {
    const auto class_id = static_cast<std::uint16_t>(id);
    IdEntry& e = ids_[id];
    e.group = semantic::label_group(class_id);
    e.movable = semantic::is_movable(class_id);
    if (class_id == semantic::kOutlier) e.action = LabelAction::kOutlier;
    else if (class_id == semantic::kUnlabeled) e.action = config_.drop_unlabeled ? LabelAction::kUnlabeled : LabelAction::kKeep;
    else if (!semantic::is_known(class_id)) e.action = LabelAction::kUnknown;
    else if (semantic::is_moving(class_id)) e.action = LabelAction::kMoving;  // whatever the label kind says
    else e.action = LabelAction::kKeep;
  }
}

bool Filter::keep_geometry(const LidarPoint& p, FilterCounters& counters) const {
  if (!std::isfinite(p.x_m) || !std::isfinite(p.y_m) || !std::isfinite(p.z_m)) {
    ++counters.non_finite;
    return false;
  }
  if ((p.flags & kPointDuplicateReturn) != 0 || (!config_.keep_second_returns && p.return_id == ReturnId::kLast)) {
    ++counters.duplicate_return;
    return false;
  }
  // The range is recomputed: a decoder's range_m is along the beam, but what the gate means
  // is distance from the sensor origin, and KITTI points carry no range of their own.
  const float range_sq = p.x_m * p.x_m + p.y_m * p.y_m + p.z_m * p.z_m;
  if (range_sq < config_.min_range_m * config_.min_range_m) {
    ++counters.too_close;
    return false;
  }
  if (range_sq > config_.max_range_m * config_.max_range_m) {
    ++counters.too_far;
    return false;
  }
  return true;
}

bool Filter::keep_label(std::uint16_t id, FilterCounters& counters) const {
  switch (entry(id).action) {
    case LabelAction::kKeep: return true;
    case LabelAction::kOutlier: ++counters.outlier; return false;
    case LabelAction::kUnlabeled: ++counters.unlabeled; return false;
    case LabelAction::kUnknown: ++counters.unknown_label; return false;
    case LabelAction::kMoving: ++counters.moving; return false;
  }
  return false;
}

FilterResult Filter::run(const Scan& scan, std::span<const std::uint32_t> labels, LabelKind kind,
                         std::vector<LabelledPoint>& out, FilterCounters& counters) {
  out.clear();
  counters = FilterCounters{};
  const std::size_t n = scan.points.size();
  counters.input = static_cast<std::uint32_t>(n);
  const bool labelled = kind != LabelKind::kNone;
  if (labelled && labels.size() != n) return FilterResult::kLabelMismatch;

  // The gates in two halves of the scan, the second on the helper into a vector of its own,
  // appended after: the kept points stay in scan order, as one thread would give them.
  out.reserve(n);
  const std::size_t mid = helper_ != nullptr ? n / 2 : n;
  parallel::fork_join(
      helper_, [&] { keep(scan, labels, labelled, 0, mid, out, counters); },
      [&] {
        helper_part_.clear();
        helper_counters_ = FilterCounters{};
        keep(scan, labels, labelled, mid, n, helper_part_, helper_counters_);
      });
  out.insert(out.end(), helper_part_.begin(), helper_part_.end());
  counters += helper_counters_;  // keep() counts only what it dropped

  if (kind == LabelKind::kWithoutMotion) cluster_movable(out, counters);
  counters.kept = static_cast<std::uint32_t>(out.size());
  return FilterResult::kOk;
}

void Filter::keep(const Scan& scan, std::span<const std::uint32_t> labels, bool labelled, std::size_t begin,
                  std::size_t end, std::vector<LabelledPoint>& out, FilterCounters& counters) const {
  const float per_ns = scan.duration_ns > 0 ? 1.0F / static_cast<float>(scan.duration_ns) : 0.0F;
  out.reserve(end - begin);
  for (std::size_t i = begin; i < end; ++i) {
    const LidarPoint& p = scan.points[i];
    if (!keep_geometry(p, counters)) continue;
    const std::uint32_t word = labelled ? labels[i] : 0U;
    if (labelled && !keep_label(semantic_id(word), counters)) continue;
    LabelledPoint& q = out.emplace_back();
    q.x_m = p.x_m;
    q.y_m = p.y_m;
    q.z_m = p.z_m;
    q.sweep_fraction = per_ns > 0.0F ? std::min(static_cast<float>(p.time_offset_ns) * per_ns, 1.0F) : 1.0F;
    q.label = word;
    q.source_index = static_cast<std::uint32_t>(i);
    q.ring = p.ring;
    q.group = labelled ? entry(semantic_id(word)).group : semantic::LabelGroup::kInvalid;
  }
}

// Labels without motion: a parked and a passing car are both "car". Movable points are
// clustered; clusters too small to be an object are noise and dropped, the others are kept
// and marked so that mapping (filter 2) can decide from scan-to-scan evidence.
void Filter::cluster_movable(std::vector<LabelledPoint>& points, FilterCounters& counters) {
  movable_index_.clear();
  movable_points_.clear();
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (entry(semantic_id(points[i].label)).movable) {
      movable_index_.push_back(static_cast<std::uint32_t>(i));
      movable_points_.push_back(points[i]);
    }
  }
  if (movable_index_.empty()) return;
  clusters_.run(movable_points_, config_.movable_cluster_tolerance_m);

  // Kept clusters are numbered 1.. in order of their first point; 0 marks a dropped one.
  cluster_number_.assign(clusters_.count(), 0);
  std::uint16_t next = 1;
  for (std::size_t c = 0; c < clusters_.count(); ++c) {
    if (clusters_.cluster_sizes()[c] < config_.min_movable_cluster_points) continue;
    cluster_number_[c] = next;
    if (next < std::numeric_limits<std::uint16_t>::max()) ++next;
    ++counters.movable_clusters;
  }
  constexpr std::uint32_t kDrop = std::numeric_limits<std::uint32_t>::max();
  for (std::size_t m = 0; m < movable_index_.size(); ++m) {
    const std::uint16_t number = cluster_number_[clusters_.cluster_of()[m]];
    LabelledPoint& p = points[movable_index_[m]];
    if (number == 0) {
      p.source_index = kDrop;
      ++counters.tiny_movable_cluster;
    } else {
      p.movable_cluster = number;
      p.flags |= kMovableUndecided;
      ++counters.movable_undecided;
    }
  }
  if (counters.tiny_movable_cluster > 0) {
    std::erase_if(points, [](const LabelledPoint& p) { return p.source_index == kDrop; });
  }
}

}  // namespace saloam::preprocess
