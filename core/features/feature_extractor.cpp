#include "core/features/feature_extractor.hpp"

#include <algorithm>
#include <cstring>
#include <functional>

#include "core/parallel/counting_sort.hpp"

namespace saloam::features {
namespace {

// Calls visit(index) for the sort keys in `order` (index in the low 32 bits) until it returns
// false. A sector picks a few points, so only a head of `head` keys is selected and sorted
// first, the rest only when suppression used the head up: the visits are exactly those of a
// full sort (keys are unique).
template <typename Order, typename Visit>
void visit_in_order(std::vector<std::uint64_t>& keys, std::size_t head_size, Order order, Visit visit) {
  const auto head = static_cast<std::ptrdiff_t>(std::min(head_size, keys.size()));
  std::nth_element(keys.begin(), keys.begin() + head, keys.end(), order);
  std::sort(keys.begin(), keys.begin() + head, order);
  for (std::size_t k = 0; k < keys.size(); ++k) {
    if (k == static_cast<std::size_t>(head)) std::sort(keys.begin() + head, keys.end(), order);
    if (!visit(static_cast<std::size_t>(static_cast<std::uint32_t>(keys[k])))) return;
  }
}

}  // namespace

FeatureExtractor::FeatureExtractor(FeatureConfig config, parallel::HelperThread* helper)
    : config_(config), helper_(helper) {
  voxel_m_.fill(config_.plane_voxel_m);
  voxel_m_[static_cast<std::size_t>(semantic::LabelGroup::kGround)] = config_.ground_voxel_m;
}

void FeatureExtractor::extract(std::span<const preprocess::LabelledPoint> points, std::uint64_t scan_sequence,
                               FeatureSet& out) {
  extract_all_but_planes(points, scan_sequence, out);
  extract_planes(out);
}

void FeatureExtractor::extract_all_but_planes(std::span<const preprocess::LabelledPoint> points,
                                              std::uint64_t scan_sequence, FeatureSet& out) {
  out.clear();
  out.scan_sequence = scan_sequence;
  out.mode = config_.mode;
  const std::size_t n = points.size();
  ring_begin_.assign(1, 0);  // no rings until grouped: extract_planes() then adds nothing
  split_ = 0;
  if (n == 0) return;

  // Group by ring, keeping each ring's order (a stable counting sort, in two halves of the
  // points): a decoder interleaves the lasers, KITTI stores them top line first.
  ordered_.resize(n);
  parallel::counting_sort_in_halves(
      helper_, n, kMaxRings, ring_slot_, ring_begin_,
      [&](std::size_t begin, std::size_t end, std::vector<std::uint32_t>& counts) {
        for (std::size_t i = begin; i < end; ++i) ++counts[points[i].ring];
      },
      [&](std::size_t begin, std::size_t end, std::vector<std::uint32_t>& cursor) {
        for (std::size_t i = begin; i < end; ++i) ordered_[cursor[points[i].ring]++] = points[i];
      });
  std::size_t rings = kMaxRings;  // up to the last ring with points
  while (rings > 0 && ring_begin_[rings - 1] == ring_begin_[rings]) --rings;
  ring_begin_.resize(rings + 1);

  curvature_.assign(n, 0.0F);
  candidate_.assign(n, 0);
  picked_.assign(n, 0);
  kind_.assign(n, 0);
  // The lower rings here, the upper ones (half of the points) on the helper into a set of their
  // own, appended after: every vector stays ring-sorted, in the order one thread gives.
  split_ = rings;
  if (helper_ != nullptr) {
    split_ = 0;
    while (split_ < rings && ring_begin_[split_ + 1] <= n / 2) ++split_;
  }
  parallel::fork_join(
      helper_, [&] { extract_rings(0, split_, here_, out); },
      [&] {
        helper_part_.clear();
        extract_rings(split_, rings, helper_scratch_, helper_part_);
      });
  if (split_ == rings) return;
  append(helper_part_.sharp_edges, out.sharp_edges);
  append(helper_part_.edges, out.edges);
  append(helper_part_.flat_planes, out.flat_planes);
}

void FeatureExtractor::extract_planes(FeatureSet& out) {
  out.planes.clear();
  const std::size_t rings = ring_begin_.size() - 1;
  parallel::fork_join(
      helper_, [&] { planes_of_rings(0, split_, here_, out); },
      [&] {
        helper_part_.planes.clear();
        planes_of_rings(split_, rings, helper_scratch_, helper_part_);
      });
  append(helper_part_.planes, out.planes);
}

void FeatureExtractor::append(const std::vector<FeaturePoint>& from, std::vector<FeaturePoint>& to) {
  to.insert(to.end(), from.begin(), from.end());
}

// Down-sampled less-flat planes: the points that cull_sector() left (neither edges nor flat)
// among the plane candidates of the sectors, [first, last - 1] of each ring (A-LOAM's range).
void FeatureExtractor::planes_of_rings(std::size_t first_ring, std::size_t end_ring, RingScratch& scratch,
                                       FeatureSet& out) {
  for (std::size_t r = first_ring; r < end_ring; ++r) {
    const std::size_t begin = ring_begin_[r], end = ring_begin_[r + 1];
    if (end - begin < kMinRingPoints) continue;
    scratch.ring_planes.clear();
    for (std::size_t i = begin + kCurvatureHalfWindow; i + 1 < end - kCurvatureHalfWindow; ++i) {
      if (kind_[i] <= 0 && (candidate_[i] & kPlaneCandidate) != 0) scratch.ring_planes.push_back(static_cast<std::uint32_t>(i));
    }
    scratch.voxel_filter.run(ordered_, scratch.ring_planes, voxel_m_, config_.mode == FeatureMode::kSemantic, out.planes);
  }
}

void FeatureExtractor::extract_rings(std::size_t first_ring, std::size_t end_ring, RingScratch& scratch,
                                     FeatureSet& out) {
  for (std::size_t r = first_ring; r < end_ring; ++r) extract_ring(ring_begin_[r], ring_begin_[r + 1], scratch, out);
}

void FeatureExtractor::extract_ring(std::size_t begin, std::size_t end, RingScratch& scratch, FeatureSet& out) {
  constexpr std::size_t h = kCurvatureHalfWindow;
  if (end - begin < kMinRingPoints) return;
  const std::size_t first = begin + h;  // A-LOAM scanStartInd
  const std::size_t last = end - h - 1;  // A-LOAM scanEndInd
  // c_i = |sum_{k=-h..h} p_{i+k} - (2h + 1) p_i|^2 with a sliding window sum (in double,
  // so that sliding adds no rounding the direct float sum would not have).
  double wx = 0.0, wy = 0.0, wz = 0.0;
  for (std::size_t k = first - h; k <= first + h; ++k) {
    wx += ordered_[k].x_m;
    wy += ordered_[k].y_m;
    wz += ordered_[k].z_m;
  }
  constexpr double kWindow = 2.0 * h + 1.0;
  for (std::size_t i = first;; ++i) {
    const double dx = wx - kWindow * ordered_[i].x_m;
    const double dy = wy - kWindow * ordered_[i].y_m;
    const double dz = wz - kWindow * ordered_[i].z_m;
    curvature_[i] = static_cast<float>(dx * dx + dy * dy + dz * dz);
    if (i == last) break;
    wx += static_cast<double>(ordered_[i + h + 1].x_m) - ordered_[i - h].x_m;
    wy += static_cast<double>(ordered_[i + h + 1].y_m) - ordered_[i - h].y_m;
    wz += static_cast<double>(ordered_[i + h + 1].z_m) - ordered_[i - h].z_m;
  }
  if (config_.mode == FeatureMode::kSemantic) {
    semantic_candidates(std::span(ordered_).subspan(begin, end - begin), config_.candidates,
                        std::span(candidate_).subspan(begin, end - begin));
  } else {
    std::fill(candidate_.begin() + static_cast<std::ptrdiff_t>(begin),
              candidate_.begin() + static_cast<std::ptrdiff_t>(end), kEdgeCandidate | kPlaneCandidate);
  }

  const std::size_t sectors = config_.sectors_per_ring;
  const std::size_t span = last - first;
  for (std::size_t j = 0; j < sectors; ++j) {
    const std::size_t sp = first + span * j / sectors;
    const std::size_t ep_plus_1 = first + span * (j + 1) / sectors;  // A-LOAM ep = this - 1
    if (ep_plus_1 > sp) cull_sector(sp, ep_plus_1 - 1, scratch, out);
  }
}

bool FeatureExtractor::edge_ok(std::size_t i) const {
  if ((candidate_[i] & kEdgeCandidate) == 0) return false;
  const bool gate = config_.mode == FeatureMode::kGeometric || config_.semantic_curvature_gate;
  return !gate || curvature_[i] > config_.curvature_threshold_m2;
}

bool FeatureExtractor::plane_ok(std::size_t i) const {
  if ((candidate_[i] & kPlaneCandidate) == 0) return false;
  const bool gate = config_.mode == FeatureMode::kGeometric || config_.semantic_curvature_gate;
  return !gate || curvature_[i] < config_.curvature_threshold_m2;
}

// Marks the +-5 ring neighbours of a picked point, stopping at a gap: points across a depth
// jump belong to another surface and stay available.
void FeatureExtractor::suppress_neighbours(std::size_t index) {
  const auto gap_sq = [this](std::size_t a, std::size_t b) {
    const float dx = ordered_[a].x_m - ordered_[b].x_m;
    const float dy = ordered_[a].y_m - ordered_[b].y_m;
    const float dz = ordered_[a].z_m - ordered_[b].z_m;
    return dx * dx + dy * dy + dz * dz;
  };
  picked_[index] = 1;
  for (std::size_t l = 1; l <= kCurvatureHalfWindow; ++l) {
    if (gap_sq(index + l, index + l - 1) > config_.suppression_gap_m2) break;
    picked_[index + l] = 1;
  }
  for (std::size_t l = 1; l <= kCurvatureHalfWindow; ++l) {
    if (gap_sq(index - l, index - l + 1) > config_.suppression_gap_m2) break;
    picked_[index - l] = 1;
  }
}

// Curvature (>= 0, so its float bits sort like its value) above, index below: one integer
// sort gives A-LOAM's order with ties broken by index, independent of the sort implementation.
std::uint64_t FeatureExtractor::sort_key(std::size_t i) const {
  std::uint32_t bits = 0;
  std::memcpy(&bits, &curvature_[i], sizeof(bits));
  return (static_cast<std::uint64_t>(bits) << 32) | static_cast<std::uint32_t>(i);
}

void FeatureExtractor::cull_sector(std::size_t sp, std::size_t ep, RingScratch& scratch, FeatureSet& out) {
  // Only candidates that pass their test can be picked, so only they are ordered.
  std::vector<std::uint64_t>& edge_order = scratch.edge_order;
  std::vector<std::uint64_t>& plane_order = scratch.plane_order;
  edge_order.clear();
  plane_order.clear();
  for (std::size_t k = sp; k <= ep; ++k) {
    if (edge_ok(k)) edge_order.push_back(sort_key(k));
    if (plane_ok(k)) plane_order.push_back(sort_key(k));
  }

  std::uint32_t edges = 0;
  visit_in_order(edge_order, 2 * config_.max_edges_per_sector, std::greater<>(), [&](std::size_t i) {
    if (picked_[i] != 0) return true;
    ++edges;
    if (edges <= config_.max_sharp_per_sector) {
      kind_[i] = 2;
      out.sharp_edges.push_back(ordered_[i]);
      out.edges.push_back(ordered_[i]);
    } else if (edges <= config_.max_edges_per_sector) {
      kind_[i] = 1;
      out.edges.push_back(ordered_[i]);
    } else {
      return false;
    }
    suppress_neighbours(i);
    return true;
  });

  std::uint32_t flats = 0;
  if (config_.max_flat_per_sector > 0) {
    visit_in_order(plane_order, 4 * config_.max_flat_per_sector, std::less<>(), [&](std::size_t i) {
      if (picked_[i] != 0) return true;
      kind_[i] = -1;
      out.flat_planes.push_back(ordered_[i]);
      // A-LOAM stops at the last flat point before marking it and its neighbours.
      if (++flats >= config_.max_flat_per_sector) return false;
      suppress_neighbours(i);
      return true;
    });
  }
}

}  // namespace saloam::features
