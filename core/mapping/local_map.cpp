#include "core/mapping/local_map.hpp"

#include <algorithm>
#include <cmath>

namespace saloam::mapping {

void Footprint::build(const Eigen::Vector3d& box_min, const Eigen::Vector3d& box_max, double reach_m,
                      std::span<const Eigen::Vector3f> points) {
  min_ = box_min.cast<float>();
  inverse_cell_ = static_cast<float>(1.0 / reach_m);
  const Eigen::Vector3d extent = (box_max - box_min) / reach_m;
  nx_ = static_cast<int>(std::ceil(extent.x())) + 1;
  ny_ = static_cast<int>(std::ceil(extent.y())) + 1;
  nz_ = static_cast<int>(std::ceil(extent.z())) + 1;
  const std::size_t cells = static_cast<std::size_t>(nx_) * ny_ * nz_;
  bits_.assign((cells + 63) / 64, 0);
  empty_ = false;
  for (const auto& p : points) {
    int i = 0, j = 0, k = 0;
    cell(p.x(), p.y(), p.z(), i, j, k);
    for (int a = std::max(0, i - 1); a <= std::min(nx_ - 1, i + 1); ++a) {
      for (int b = std::max(0, j - 1); b <= std::min(ny_ - 1, j + 1); ++b) {
        for (int c = std::max(0, k - 1); c <= std::min(nz_ - 1, k + 1); ++c) {
          const std::size_t index = (static_cast<std::size_t>(c) * ny_ + b) * nx_ + a;
          bits_[index >> 6] |= std::uint64_t{1} << (index & 63);
        }
      }
    }
  }
}

// The cell of (x, y, z), clamped into the box; false when it lies outside.
bool Footprint::cell(float x, float y, float z, int& i, int& j, int& k) const {
  const float fx = (x - min_.x()) * inverse_cell_;
  const float fy = (y - min_.y()) * inverse_cell_;
  const float fz = (z - min_.z()) * inverse_cell_;
  const bool inside = fx >= 0.0F && fy >= 0.0F && fz >= 0.0F && fx < static_cast<float>(nx_) &&
                      fy < static_cast<float>(ny_) && fz < static_cast<float>(nz_);
  i = std::clamp(static_cast<int>(fx), 0, nx_ - 1);
  j = std::clamp(static_cast<int>(fy), 0, ny_ - 1);
  k = std::clamp(static_cast<int>(fz), 0, nz_ - 1);
  return inside;
}

bool Footprint::contains(float x, float y, float z) const {
  if (empty_) return true;
  int i = 0, j = 0, k = 0;
  if (!cell(x, y, z, i, j, k)) return false;
  const std::size_t index = (static_cast<std::size_t>(k) * ny_ + j) * nx_ + i;
  return (bits_[index >> 6] >> (index & 63)) & 1U;
}

void LocalMap::build(const map::CubeMap& map, std::span<const std::uint32_t> slots, bool by_group,
                     const Footprint* footprint) {
  by_group_ = by_group;
  for (std::size_t k = 0; k < map::kFeatureKinds; ++k) {
    const auto kind = static_cast<map::FeatureKind>(k);
    for (auto& cloud : points_[k]) cloud.clear();
    for (const std::uint32_t slot : slots) {
      for (const map::MapPoint& p : map.cloud(slot, kind)) {
        if (footprint == nullptr || footprint->contains(p.x_m, p.y_m, p.z_m)) points_[k][cloud_of(p.group)].push_back(p);
      }
    }
    for (std::size_t g = 0; g < kGroups; ++g) trees_[k][g].build(points_[k][g]);
  }
}

std::size_t LocalMap::size(map::FeatureKind kind) const {
  std::size_t n = 0;
  for (const auto& cloud : points_[static_cast<std::size_t>(kind)]) n += cloud.size();
  return n;
}

std::size_t LocalMap::size(map::FeatureKind kind, semantic::LabelGroup group) const {
  return points_[static_cast<std::size_t>(kind)][cloud_of(group)].size();
}

bool LocalMap::nearest5(map::FeatureKind kind, semantic::LabelGroup group, const Eigen::Vector3f& query,
                        float max_fifth_squared_m2, FitPoints& points) const {
  const std::size_t k = static_cast<std::size_t>(kind);
  const std::size_t g = cloud_of(group);
  std::array<std::uint32_t, kFitPoints> indices{};
  std::array<float, kFitPoints> squared_m2{};
  const float q[3] = {query.x(), query.y(), query.z()};
  if (trees_[k][g].nearest_k(q, kFitPoints, indices.data(), squared_m2.data(), max_fifth_squared_m2) != kFitPoints) {
    return false;
  }
  for (std::size_t i = 0; i < kFitPoints; ++i) {
    const map::MapPoint& p = points_[k][g][indices[i]];
    points[i] = Eigen::Vector3d(p.x_m, p.y_m, p.z_m);
  }
  return true;
}

}  // namespace saloam::mapping
