#include "core/labeller/range_clustering.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace saloam::labeller {

RangeClustering::RangeClustering(const ClusteringConfig& config, parallel::HelperThread* helper)
    : config_(config), helper_(helper) {
  if (!(config.min_beta_deg > 0.0F && config.min_beta_deg < 90.0F)) {
    throw std::invalid_argument("clustering: min_beta_deg must be in (0, 90)");
  }
  if (config.ring_lookahead < 1 || config.ring_reach < 1 || config.max_column_gap < 1) {
    throw std::invalid_argument("clustering: ring_lookahead, ring_reach and max_column_gap must be >= 1");
  }
  tan_beta_ = std::tan(config.min_beta_deg * std::numbers::pi_v<float> / 180.0F);
  max_gap2_ = config.max_gap_m * config.max_gap_m;
  cos_bend_ = std::cos(config.max_bend_deg * std::numbers::pi_v<float> / 180.0F);
}

// The tests and the union-find below are forced inline into link_row(), their one caller: as
// calls (GCC kept them out of line) they cost the loop its registers, 11 % of the clustering.
[[gnu::always_inline]] inline bool RangeClustering::continues(const range_image::RangeImage& image, std::uint32_t h,
                                                              std::uint32_t a, std::uint32_t b) const {
  const float ux = image.x(a) - image.x(h), uy = image.y(a) - image.y(h), uz = image.z(a) - image.z(h);
  const float vx = image.x(b) - image.x(a), vy = image.y(b) - image.y(a), vz = image.z(b) - image.z(a);
  const float uu = ux * ux + uy * uy + uz * uz, vv = vx * vx + vy * vy + vz * vz;
  if (uu <= 0.0F || vv > max_gap2_) return false;
  const float g = config_.max_spacing_growth;
  if (vv > g * g * uu) return false;
  const float uv = ux * vx + uy * vy + uz * vz;
  return uv > 0.0F && uv * uv > cos_bend_ * cos_bend_ * uu * vv;
}

// beta is the angle at the farther point p between its ray and the segment to the nearer q:
// tan(beta) = d_q sin(alpha) / (d_p - d_q cos(alpha)); multiplying both parts by d_p gives
// |p x q| / (|p|^2 - p . q), free of trigonometry.
[[gnu::always_inline]] inline bool RangeClustering::connected(const range_image::RangeImage& image, std::uint32_t a,
                                                              std::uint32_t b) const {
  std::uint32_t far = a, near = b;
  if (image.range(b) > image.range(a)) std::swap(far, near);
  const float px = image.x(far), py = image.y(far), pz = image.z(far);
  const float qx = image.x(near), qy = image.y(near), qz = image.z(near);
  const float dx = px - qx, dy = py - qy, dz = pz - qz;
  const float gap2 = dx * dx + dy * dy + dz * dz;
  if (gap2 > max_gap2_) return false;
  const float always = config_.near_gap_m + config_.near_gap_per_m * image.range(near);
  if (gap2 < always * always) return true;
  const float cx = py * qz - pz * qy, cy = pz * qx - px * qz, cz = px * qy - py * qx;
  const float cross2 = cx * cx + cy * cy + cz * cz;
  const float den = px * px + py * py + pz * pz - (px * qx + py * qy + pz * qz);
  return den <= 0.0F || cross2 > tan_beta_ * tan_beta_ * den * den;
}

[[gnu::always_inline]] inline std::uint32_t RangeClustering::find(std::uint32_t i) {
  while (parent_[i] != i) {
    parent_[i] = parent_[parent_[i]];
    i = parent_[i];
  }
  return i;
}

[[gnu::always_inline]] inline void RangeClustering::unite(std::uint32_t a, std::uint32_t b) {
  a = find(a);
  b = find(b);
  if (a == b) return;
  // The smaller index becomes the root: the result does not depend on the order of unions.
  if (a < b) parent_[b] = a; else parent_[a] = b;
}

void RangeClustering::link_row(const range_image::RangeImage& image, std::span<const std::uint8_t> mask, int r,
                               int row_end, std::vector<std::pair<std::uint32_t, std::uint32_t>>& crossing) {
  const auto order = image.order();
  const int columns = image.columns();
  const std::uint32_t begin = image.row_begin(r);
  const std::uint32_t end = image.row_end(r);
  const std::uint32_t length = end - begin;
  for (std::uint32_t k = begin; k < end; ++k) {
    const std::uint32_t i = order[k];
    if (!mask[i]) continue;
    const int ci = image.column(i);
    // Along the ring (circular): the next few returns, while they stay close in azimuth.
    const std::uint32_t h = order[image.along_ring(r, k, -1)];
    for (int step = 1; step <= config_.ring_lookahead && static_cast<std::uint32_t>(step) < length; ++step) {
      const std::uint32_t j = order[image.along_ring(r, k, step)];
      int gap = static_cast<int>(image.column(j)) - ci;
      if (gap < 0) gap += columns;
      if (gap > config_.max_column_gap) break;
      if (!mask[j]) continue;
      if (connected(image, i, j) || (step == 1 && mask[h] && h != j && continues(image, h, i, j))) unite(i, j);
    }
    // The ring above: the return nearest in azimuth within one column (further rings only
    // across a ring without returns here).
    const float ai = image.azimuth(i);
    for (int up = 1; up <= config_.ring_reach && r + up < image.rows(); ++up) {
      std::int64_t best = -1;
      float best_d = 1e9F;
      for (int dc = -1; dc <= 1; ++dc) {
        for (std::uint32_t j : image.cell(r + up, image.wrap_column(ci + dc))) {
          float d = std::fabs(image.azimuth(j) - ai);
          if (d > std::numbers::pi_v<float>) d = 2.0F * std::numbers::pi_v<float> - d;
          if (d < best_d) {
            best_d = d;
            best = j;
          }
        }
      }
      if (best < 0) continue;
      const auto j = static_cast<std::uint32_t>(best);
      if (mask[j] && connected(image, i, j)) {
        if (r + up < row_end) unite(i, j);
        else crossing.emplace_back(i, j);
      }
      break;
    }
  }
}

// The rows in two halves, the upper on the helper: each half's links join only its own points,
// so the two union-finds touch disjoint entries; the links from the lower half into the upper
// are made after the join. The segments are the connected components whatever the order of the
// links, and each root is its segment's smallest index (unite()), so the result is one thread's.
void RangeClustering::cluster(const range_image::RangeImage& image, std::span<const std::uint8_t> mask, Clusters& out) {
  const std::size_t n = image.point_count();
  if (mask.size() != n) throw std::invalid_argument("clustering: mask size differs from the point count");
  parent_.resize(n);
  for (std::uint32_t i = 0; i < n; ++i) parent_[i] = i;
  const auto order = image.order();
  const int rows = image.rows();
  int split = rows;  // the first row of the upper half: half of the points to cluster below it
  if (helper_ != nullptr) {
    std::size_t total = 0;
    for (std::uint32_t i : order) total += mask[i] != 0;
    std::size_t below = 0;
    for (split = 0; split < rows; ++split) {
      std::size_t in_row = 0;
      for (std::uint32_t k = image.row_begin(split); k < image.row_end(split); ++k) in_row += mask[order[k]] != 0;
      if (2 * (below + in_row) > total) break;
      below += in_row;
    }
  }
  crossing_.clear();
  std::vector<std::pair<std::uint32_t, std::uint32_t>> none;  // the upper half links nothing across
  parallel::fork_join(
      helper_, [&] { for (int r = 0; r < split; ++r) link_row(image, mask, r, split, crossing_); },
      [&] { for (int r = split; r < rows; ++r) link_row(image, mask, r, rows, none); });
  for (const auto& [i, j] : crossing_) unite(i, j);

  // Dense ids in range-image order of each segment's first point.
  out.segment.assign(n, -1);
  out.count = 0;
  for (std::uint32_t i : order) {
    if (!mask[i]) continue;
    const std::uint32_t root = find(i);
    if (out.segment[root] < 0) out.segment[root] = out.count++;
    out.segment[i] = out.segment[root];
  }
}

}  // namespace saloam::labeller
