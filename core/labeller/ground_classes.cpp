#include "core/labeller/ground_classes.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

#include "core/semantic/semantic_class.hpp"

namespace saloam::labeller {

// Along each ring, the ground height span within curb_radius_m of arc length around every
// return. The ring's arc lengths and heights are gathered first; two pointers give each
// return's window, and sparse tables (the maximum and the minimum of every run of 2^l returns)
// give the window's span from two entries each. These are the sliding window's extremes (a
// monotonic deque gave the same), without its data-dependent loops, whose mispredicted exits
// made it the helper's largest cost.
//
// Rings are independent: a caller may find the curbs of two sets of rows at once (`part` 0 and 1).
void GroundClassifier::begin_curbs(const range_image::RangeImage& image) { curb_.assign(image.point_count(), 0); }

void GroundClassifier::find_curbs(const range_image::RangeImage& image, std::span<const std::uint8_t> ground,
                                  int row_begin, int row_end, int part) {
  CurbScratch& scratch = curb_scratch_[static_cast<std::size_t>(part)];
  std::uint8_t* const curb = curb_.data();
  const auto order = image.order();
  const float radius = config_.curb_radius_m;
  const float curb_min = config_.curb_min_m;
  std::vector<std::vector<float>>& z_max = scratch.z_max;
  std::vector<std::vector<float>>& z_min = scratch.z_min;
  for (int r = row_begin; r < row_end; ++r) {
    const std::uint32_t begin = image.row_begin(r), end = image.row_end(r);
    const std::size_t most = end - begin;
    if (most == 0) continue;
    if (scratch.index.size() < most) {
      scratch.index.resize(most);
      scratch.arc.resize(most + 1);
      scratch.first.resize(most);
      scratch.last.resize(most);
    }
    // Levels 0 .. bit_width(window length) - 1, and no window is longer than the ring.
    const auto most_levels = static_cast<std::size_t>(std::bit_width(most));
    if (z_max.size() < most_levels) z_max.resize(most_levels);
    if (z_min.size() < most_levels) z_min.resize(most_levels);
    std::uint32_t* const index = scratch.index.data();
    float* const arc = scratch.arc.data();
    if (z_max[0].size() < most) z_max[0].resize(most);
    float* const z = z_max[0].data();  // level 0 of both tables: the heights themselves
    std::size_t m = 0;
    float s = 0.0F, last_x = 0.0F, last_y = 0.0F;
    for (std::uint32_t k = begin; k < end; ++k) {
      const std::uint32_t i = order[k];
      if (!ground[i]) continue;
      const float x = image.x(i), y = image.y(i);
      if (m > 0) {
        const float dx = x - last_x, dy = y - last_y;
        s = s + std::sqrt(dx * dx + dy * dy);
      }
      last_x = x;
      last_y = y;
      index[m] = i;
      arc[m] = s;
      z[m] = image.z(i);
      ++m;
    }
    if (m == 0) continue;
    // Window of return k: the returns q with arc[k] - radius <= arc[q] <= arc[k] + radius.
    std::uint32_t* const first = scratch.first.data();
    std::uint32_t* const last = scratch.last.data();
    // The ends move a return or two per step: two conditional increments each, which compile
    // to no branch, and a loop only for the rare longer moves. arc[m] is a sentinel beyond any
    // reach (lo never passes k, whose arc is always in its own window).
    arc[m] = std::numeric_limits<float>::infinity();
    std::size_t lo = 0, hi = 0, longest = 1;
    for (std::size_t k = 0; k < m; ++k) {
      const float behind = arc[k] - radius, reach = arc[k] + radius;
      lo += arc[lo] < behind ? 1 : 0;
      lo += arc[lo] < behind ? 1 : 0;
      while (arc[lo] < behind) ++lo;
      hi += arc[hi + 1] <= reach ? 1 : 0;
      hi += arc[hi + 1] <= reach ? 1 : 0;
      while (arc[hi + 1] <= reach) ++hi;
      first[k] = static_cast<std::uint32_t>(lo);
      last[k] = static_cast<std::uint32_t>(hi);
      longest = std::max(longest, hi - lo + 1);
    }
    // Level l holds the extremes of the 2^l returns from q on, for q + 2^l <= m.
    const int levels = std::bit_width(longest);
    for (int l = 1; l < levels; ++l) {
      const std::size_t half = std::size_t{1} << (l - 1);
      const std::size_t count = m + 1 - 2 * half;
      std::vector<float>& max_l = z_max[static_cast<std::size_t>(l)];
      std::vector<float>& min_l = z_min[static_cast<std::size_t>(l)];
      if (max_l.size() < most) max_l.resize(most);
      if (min_l.size() < most) min_l.resize(most);
      const float* const max_below = z_max[static_cast<std::size_t>(l - 1)].data();
      const float* const min_below = l == 1 ? z : z_min[static_cast<std::size_t>(l - 1)].data();
      float* const max_out = max_l.data();
      float* const min_out = min_l.data();
      for (std::size_t q = 0; q < count; ++q) {
        max_out[q] = std::max(max_below[q], max_below[q + half]);
        min_out[q] = std::min(min_below[q], min_below[q + half]);
      }
    }
    for (std::size_t k = 0; k < m; ++k) {
      const std::uint32_t a = first[k], b = last[k];
      const std::uint32_t length = b - a + 1;
      const int l = std::bit_width(length) - 1;
      const std::uint32_t other = b + 1 - (std::uint32_t{1} << l);
      const float* const max_l = z_max[static_cast<std::size_t>(l)].data();
      const float* const min_l = l == 0 ? z : z_min[static_cast<std::size_t>(l)].data();
      const float top = std::max(max_l[a], max_l[other]);
      const float bottom = std::min(min_l[a], min_l[other]);
      curb[index[k]] = top - bottom > curb_min ? 1 : 0;
    }
  }
}

// Breadth-first from the seeds. One byte per point says what growth may do there (kClosed:
// not ground, terrain or a curb; kOpen: may become road; kRoad), so that each step reads one
// array instead of four.
void GroundClassifier::grow_road(const range_image::RangeImage& image, std::span<const std::uint8_t> ground,
                                 std::span<const std::uint8_t> terrain, std::span<const std::uint8_t> road_seeds) {
  const std::size_t n = image.point_count();
  state_.resize(n);
  std::uint8_t* const state = state_.data();
  for (std::size_t i = 0; i < n; ++i) {
    state[i] = (ground[i] != 0) & (terrain[i] == 0) & (curb_[i] == 0) ? kOpen : kClosed;
  }
  level_.resize(n);  // read only where the growth wrote it
  // Each return enters the queue once at most (it is road from then on): a queue of n, written
  // by index, so that the growth's loop makes no call.
  queue_.resize(n);
  std::uint32_t* const queue = queue_.data();
  std::size_t tail = 0;
  const auto order = image.order();
  const float half = config_.seed_half_angle_deg * 3.14159265F / 180.0F;
  for (int r = 0; r < std::min(config_.seed_rings, image.rows()); ++r) {
    for (std::uint32_t k = image.row_begin(r); k < image.row_end(r); ++k) {
      const std::uint32_t i = order[k];
      const float a = image.azimuth(i);
      const bool ahead = a < half || a > 2.0F * 3.14159265F - half;
      const bool behind = std::fabs(a - 3.14159265F) < half;
      if (state[i] == kOpen && (ahead || behind)) {
        state[i] = kRoad;
        level_[i] = image.z(i);
        queue[tail++] = i;
      }
    }
  }
  for (std::size_t i = 0; i < road_seeds.size(); ++i) {
    if (road_seeds[i] != 0 && state[i] == kOpen) {
      state[i] = kRoad;
      level_[i] = image.z(static_cast<std::uint32_t>(i));
      queue[tail++] = static_cast<std::uint32_t>(i);
    }
  }
  const float ring_gap2 = config_.ring_max_gap_m * config_.ring_max_gap_m;
  // From road return a to open return b, horizontal distance `run`: b must be near a's
  // carried road height.
  const auto visit = [&](std::uint32_t a, std::uint32_t b, float run) {
    if (std::fabs(image.z(b) - level_[a]) >= config_.column_max_step_m + config_.road_slope * run) return;
    state[b] = kRoad;
    level_[b] = level_[a] + config_.level_gain * (image.z(b) - level_[a]);
    queue[tail++] = b;
  };
  for (std::size_t head = 0; head < tail; ++head) {
    const std::uint32_t i = queue[head];
    const int r = image.row(i);
    const std::uint32_t begin = image.row_begin(r), end = image.row_end(r);
    const std::uint32_t k = image.position(i);
    // Along the ring, unless a curb lies between.
    const auto along = [&](std::uint32_t j) {
      if (state[j] != kOpen) return;
      const float dx = image.x(j) - image.x(i), dy = image.y(j) - image.y(i), d2 = dx * dx + dy * dy;
      if (d2 < ring_gap2) visit(i, j, std::sqrt(d2));
    };
    if (k + 1 < end) along(order[k + 1]);
    if (k > begin) along(order[k - 1]);
    // Across the rings: the ground returns of the same column above and below, if level.
    for (const int rr : {r - 1, r + 1}) {
      if (rr < 0 || rr >= image.rows()) continue;
      for (std::uint32_t j : image.cell(rr, image.column(i))) {
        if (state[j] != kOpen) continue;
        const float run = std::fabs(image.range_xy(j) - image.range_xy(i));
        const float dz = std::fabs(image.z(j) - image.z(i));
        const bool face = dz > config_.step_noise_m && dz > config_.max_step_slope * run;
        if (run < config_.column_max_run_m && !face) visit(i, j, run);
      }
    }
  }
}

void GroundClassifier::classify(const range_image::RangeImage& image, std::span<const std::uint8_t> ground,
                                std::span<const std::uint8_t> rough, std::span<const std::uint8_t> road_seeds,
                                std::vector<std::uint16_t>& ground_class) {
  const std::size_t n = image.point_count();
  ground_class.resize(n);
  const int rows = image.rows();
  ground_counts_.build(image, [&](std::uint32_t i) { return ground[i] != 0; });
  rough_counts_.build(image, [&](std::uint32_t i) { return rough[i] != 0; });
  terrain_.assign(n, 0);
  for (std::uint32_t i : image.order()) {
    if (!ground[i]) continue;
    const int r = image.row(i);
    const int r0 = std::max(0, r - config_.terrain_half_rows);
    const int r1 = std::min(rows - 1, r + config_.terrain_half_rows);
    const int g = ground_counts_.window(r0, r1, image.column(i), config_.terrain_half_columns);
    const int rg = rough_counts_.window(r0, r1, image.column(i), config_.terrain_half_columns);
    terrain_[i] = g > 0 && static_cast<float>(rg) >= config_.terrain_min_fraction * static_cast<float>(g);
  }
  grow_road(image, ground, terrain_, road_seeds);
  for (std::uint32_t i : image.order()) {
    if (!ground[i]) continue;
    ground_class[i] = terrain_[i] ? semantic::kTerrain : (state_[i] == kRoad ? semantic::kRoad : semantic::kSidewalk);
  }
}

}  // namespace saloam::labeller
