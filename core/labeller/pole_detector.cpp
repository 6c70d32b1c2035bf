#include "core/labeller/pole_detector.hpp"

#include <algorithm>
#include <cmath>

namespace saloam::labeller {

// A pole section stands in front of what is beside it on its ring: each neighbour of the run
// is ground, missing, or farther away. A strip of wall seen between two trees is not.
bool PoleDetector::stands_out(const range_image::RangeImage& image, const Clusters& clusters, std::uint32_t begin,
                              std::uint32_t end, std::uint32_t first, std::uint32_t last) const {
  const auto order = image.order();
  float nearest = 1e30F;
  for (std::uint32_t q = first; q <= last; ++q) nearest = std::min(nearest, image.range(order[q]));
  const auto side_ok = [&](std::int64_t pos, std::uint32_t edge) {
    if (pos < static_cast<std::int64_t>(begin) || pos >= static_cast<std::int64_t>(end)) return true;
    const std::uint32_t j = order[static_cast<std::size_t>(pos)];
    const int gap = std::abs(static_cast<int>(image.column(j)) - static_cast<int>(image.column(order[edge])));
    if (gap > config_.max_side_gap_columns) return true;
    if (clusters.segment[j] < 0) return true;
    return image.range(j) > nearest + config_.min_depth_step_m;
  };
  return side_ok(static_cast<std::int64_t>(first) - 1, first) && side_ok(static_cast<std::int64_t>(last) + 1, last);
}

std::uint32_t PoleDetector::find(std::uint32_t r) {
  while (parent_[r] != r) {
    parent_[r] = parent_[parent_[r]];
    r = parent_[r];
  }
  return r;
}

void PoleDetector::detect(const range_image::RangeImage& image, const Clusters& clusters,
                          std::span<const float> height_m, PoleStacks& out) {
  const std::size_t n = image.point_count();
  const auto order = image.order();
  runs_.clear();
  run_of_.assign(n, -1);
  const float step2 = config_.max_step_m * config_.max_step_m;

  // Runs: maximal sequences of ring neighbours of one segment, each step short.
  for (int r = 0; r < image.rows(); ++r) {
    const std::uint32_t begin = image.row_begin(r);
    const std::uint32_t end = image.row_end(r);
    for (std::uint32_t k = begin; k < end;) {
      const std::uint32_t i = order[k];
      const std::int32_t seg = clusters.segment[i];
      if (seg < 0) {
        ++k;
        continue;
      }
      Run run;
      run.segment = seg;
      run.row = r;
      run.first = k;
      std::uint32_t last = k;
      while (last + 1 < end) {
        const std::uint32_t a = order[last], b = order[last + 1];
        if (clusters.segment[b] != seg) break;
        const float dx = image.x(b) - image.x(a), dy = image.y(b) - image.y(a), dz = image.z(b) - image.z(a);
        if (dx * dx + dy * dy + dz * dz > step2) break;
        ++last;
      }
      run.last = last;
      const std::uint32_t a = order[run.first], b = order[run.last];
      const float wx = image.x(b) - image.x(a), wy = image.y(b) - image.y(a);
      run.narrow = wx * wx + wy * wy < config_.max_width_m * config_.max_width_m &&
                   stands_out(image, clusters, begin, end, run.first, run.last);
      float sx = 0.0F, sy = 0.0F;
      run.zmin = 1e30F;
      run.zmax = -1e30F;
      for (std::uint32_t q = run.first; q <= run.last; ++q) {
        const std::uint32_t p = order[q];
        sx += image.x(p);
        sy += image.y(p);
        run.zmin = std::min(run.zmin, height_m[p]);
        run.zmax = std::max(run.zmax, height_m[p]);
        run_of_[p] = static_cast<std::int32_t>(runs_.size());
      }
      const float count = static_cast<float>(run.last - run.first + 1);
      run.cx = sx / count;
      run.cy = sy / count;
      runs_.push_back(run);
      k = last + 1;
    }
  }

  // Stack narrow runs of adjacent rings that share a segment and an axis.
  parent_.resize(runs_.size());
  for (std::uint32_t q = 0; q < runs_.size(); ++q) parent_[q] = q;
  const float offset2 = config_.max_offset_m * config_.max_offset_m;
  const int columns = image.columns();
  for (std::uint32_t q = 0; q < runs_.size(); ++q) {
    const Run& run = runs_[q];
    if (!run.narrow || run.row + 1 >= image.rows()) continue;
    const int c0 = image.column(order[run.first]) - 1;
    int c1 = image.column(order[run.last]) + 1;
    if (c1 < c0) c1 += columns;  // the run wraps past column 0
    for (int c = c0; c <= c1; ++c) {
      for (std::uint32_t p : image.cell(run.row + 1, image.wrap_column(c))) {
        const std::int32_t other = run_of_[p];
        if (other < 0) continue;
        const Run& up = runs_[static_cast<std::size_t>(other)];
        if (!up.narrow || up.segment != run.segment) continue;
        const float dx = up.cx - run.cx, dy = up.cy - run.cy;
        if (dx * dx + dy * dy > offset2) continue;
        const std::uint32_t a = find(q), b = find(static_cast<std::uint32_t>(other));
        if (a != b) parent_[std::max(a, b)] = std::min(a, b);
      }
    }
  }

  // Keep the stacks that are tall enough and stand on the ground.
  struct Extent {
    float foot = 1e30F, top = -1e30F;
    int runs = 0;
  };
  std::vector<Extent> extent(runs_.size());
  for (std::uint32_t q = 0; q < runs_.size(); ++q) {
    if (!runs_[q].narrow) continue;
    Extent& e = extent[find(q)];
    e.foot = std::min(e.foot, runs_[q].zmin);
    e.top = std::max(e.top, runs_[q].zmax);
    ++e.runs;
  }
  out.stacks.clear();
  stack_of_root_.assign(runs_.size(), -1);
  for (std::uint32_t q = 0; q < runs_.size(); ++q) {
    const Extent& e = extent[q];
    if (find(q) != q || e.runs < config_.min_runs || e.top - e.foot < config_.min_span_m || e.foot > config_.max_foot_m) {
      continue;
    }
    stack_of_root_[q] = static_cast<std::int32_t>(out.stacks.size());
    out.stacks.push_back({runs_[q].segment, e.top, e.foot, 0});
  }
  out.stack.assign(n, -1);
  for (std::uint32_t i : order) {
    const std::int32_t run = run_of_[i];
    if (run < 0 || !runs_[static_cast<std::size_t>(run)].narrow) continue;
    const std::int32_t stack = stack_of_root_[find(static_cast<std::uint32_t>(run))];
    if (stack < 0) continue;
    out.stack[i] = stack;
    ++out.stacks[static_cast<std::size_t>(stack)].points;
  }
}

}  // namespace saloam::labeller
