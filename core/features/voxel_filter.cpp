#include "core/features/voxel_filter.hpp"

#include <algorithm>
#include <array>

namespace saloam::features {
namespace {

// 20 bits per axis (+-524288 voxels: +-105 km at 0.2 m) and 4 bits of group in 64; farther
// coordinates wrap around, which only merges voxels a world apart.
std::uint64_t voxel_key(const preprocess::LabelledPoint& p, std::uint64_t group, float inverse_voxel) {
  const auto axis = [inverse_voxel](float v) {
    // floor without a libm call (no SSE4.1 in the x86-64 baseline): truncate, then step down
    // for negative non-integers.
    const float scaled = v * inverse_voxel;
    auto cell = static_cast<std::int64_t>(scaled);
    if (static_cast<float>(cell) > scaled) --cell;
    return static_cast<std::uint64_t>(cell + (std::int64_t{1} << 19)) & ((std::uint64_t{1} << 20) - 1);
  };
  return (group << 60) | (axis(p.x_m) << 40) | (axis(p.y_m) << 20) | axis(p.z_m);
}

}  // namespace

// The runs are numbered in order of their first point, so (key, number) pairs sort as wanted.
// The key's fields (group, x, y, z, most significant first) span far fewer values in a scan than
// their 20 bits hold, so they and the number fit in a word for a radix sort (radix_sort.hpp),
// which takes half of std::sort's time on the pairs (perf of saloam-run, default drive: 0.61
// against 1.27 % of the run's CPU). Spans too wide for a word (1 mm voxels a kilometre across)
// sort the pairs.
void VoxelFilter::sort_runs() {
  const auto n = static_cast<std::uint32_t>(runs_.size());
  const auto fields = [this](std::uint32_t r) {
    const std::uint64_t key = runs_[r].key;
    constexpr std::uint64_t kAxis = (std::uint64_t{1} << 20) - 1;
    return std::array<std::uint64_t, 4>{key >> 60, (key >> 40) & kAxis, (key >> 20) & kAxis, key & kAxis};
  };
  if (preprocess::sort_by_packed_fields<4>(n, fields, sort_buffers_, sorted_)) return;
  pairs_.resize(n);
  for (std::uint32_t r = 0; r < n; ++r) pairs_[r] = {runs_[r].key, r};
  std::sort(pairs_.begin(), pairs_.end());
  for (std::uint32_t k = 0; k < n; ++k) sorted_[k] = pairs_[k].second;
}

void VoxelFilter::run(std::span<const preprocess::LabelledPoint> points, std::span<const std::uint32_t> selected,
                      const GroupVoxels& voxel_m, bool by_group, std::vector<preprocess::LabelledPoint>& out) {
  GroupVoxels inverse{};
  for (std::size_t g = 0; g < inverse.size(); ++g) inverse[g] = 1.0F / voxel_m[g];
  // The open run's sums stay in registers until it ends (in the vector, each point's additions
  // waited for the last point's stores to be read back).
  runs_.clear();
  Run open;
  for (std::size_t i = 0; i < selected.size(); ++i) {
    const auto& p = points[selected[i]];
    const auto group = static_cast<std::size_t>(by_group ? p.group : semantic::LabelGroup::kInvalid);
    const std::uint64_t key = voxel_key(p, group, inverse[group]);
    if (i == 0 || open.key != key) {
      if (i > 0) runs_.push_back(open);
      open = Run{key, static_cast<std::uint32_t>(i), 0};
    }
    ++open.count;
    open.x += p.x_m;
    open.y += p.y_m;
    open.z += p.z_m;
    open.s += p.sweep_fraction;
  }
  if (!selected.empty()) runs_.push_back(open);
  sort_runs();
  for (std::size_t begin = 0; begin < sorted_.size();) {
    Run total = runs_[sorted_[begin]];
    std::size_t end = begin + 1;
    for (; end < sorted_.size() && runs_[sorted_[end]].key == total.key; ++end) {
      const Run& run = runs_[sorted_[end]];
      total.count += run.count;
      total.x += run.x;
      total.y += run.y;
      total.z += run.z;
      total.s += run.s;
    }
    const double n = static_cast<double>(total.count);
    preprocess::LabelledPoint centroid = points[selected[total.first]];  // the voxel's first point
    centroid.x_m = static_cast<float>(total.x / n);
    centroid.y_m = static_cast<float>(total.y / n);
    centroid.z_m = static_cast<float>(total.z / n);
    centroid.sweep_fraction = static_cast<float>(total.s / n);
    out.push_back(centroid);
    begin = end;
  }
}

}  // namespace saloam::features
