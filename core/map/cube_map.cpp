#include "core/map/cube_map.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace saloam::map {
namespace {

int floor_div(double value, double cube_m) { return static_cast<int>(std::floor(value / cube_m)); }

int positive_mod(int value, int size) {
  const int r = value % size;
  return r < 0 ? r + size : r;
}

// 20 bits per axis (+-524288 voxels: +-210 km at 0.4 m) and 4 bits of group; farther
// coordinates wrap, which can only merge voxels in cubes that are never in one window.
std::uint64_t axis_bits(float v, float inverse_voxel) {
  const auto cell = static_cast<std::int64_t>(std::floor(v * inverse_voxel));
  return static_cast<std::uint64_t>(cell + (std::int64_t{1} << 19)) & ((std::uint64_t{1} << 20) - 1);
}

}  // namespace

CubeMap::CubeMap(CubeMapConfig config)
    : config_(config),
      size_(config.width, config.height, config.depth),
      origin_(-(config.width / 2), -(config.height / 2), -(config.depth / 2)) {
  const auto check = [](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument("CubeMapConfig: " + what);
  };
  check(config.cube_m > 0.0F && std::isfinite(config.cube_m), "cube_m must be positive");
  check(config.width > 0 && config.height > 0 && config.depth > 0, "width, height and depth must be positive");
  check(config.recentre_margin >= 0 && 2 * config.recentre_margin < std::min({config.width, config.height, config.depth}),
        "recentre_margin must leave at least one cube between the margins");
  check(config.local_half_width >= 0 && config.local_half_height >= 0 && config.local_half_depth >= 0,
        "local_half_* must not be negative");
  check(config.edge_voxel_m > 0.0F && config.plane_voxel_m > 0.0F, "voxel sizes must be positive");
  check(config.merge_weight_cap >= 1, "merge_weight_cap must be at least 1");
  check(config.retain_half_width >= std::max(config.local_half_width, config.local_half_height),
        "retain_half_width must cover the local map");
  slots_.resize(static_cast<std::size_t>(config.width) * config.height * config.depth);
}

CubeCoord CubeMap::cube_of(const Eigen::Vector3d& p_world) const {
  const double half = 0.5 * config_.cube_m;
  return {floor_div(p_world.x() + half, config_.cube_m), floor_div(p_world.y() + half, config_.cube_m),
          floor_div(p_world.z() + half, config_.cube_m)};
}

bool CubeMap::in_window(const CubeCoord& c) const {
  return (c.array() >= origin_.array()).all() && (c.array() < (origin_ + size_).array()).all();
}

std::uint32_t CubeMap::slot_of(const CubeCoord& c) const {
  return static_cast<std::uint32_t>(positive_mod(c.x(), size_.x()) +
                                    size_.x() * (positive_mod(c.y(), size_.y()) + size_.y() * positive_mod(c.z(), size_.z())));
}

std::size_t CubeMap::recentre(const Eigen::Vector3d& p_sensor_world) {
  const CubeCoord c = cube_of(p_sensor_world);
  const int margin = config_.recentre_margin;
  const CubeCoord old_origin = origin_;  // compared below: only a roll can push cubes out
  for (int axis = 0; axis < 3; ++axis) {
    const int local = c[axis] - origin_[axis];
    if (local < margin) origin_[axis] -= margin - local;
    if (local >= size_[axis] - margin) origin_[axis] += local - (size_[axis] - margin - 1);
  }
  const bool rolled = origin_ != old_origin;
  std::size_t freed = 0;
  for (auto& cube : slots_) {
    if (!cube) continue;
    const CubeCoord d = (cube->coord - c).cwiseAbs();
    if ((rolled && !in_window(cube->coord)) || std::max(d.x(), d.y()) > config_.retain_half_width) {
      cube.reset();  // the memory goes back: the map is bounded by the window and the radius
      ++freed;
    }
  }
  allocated_ -= freed;
  return freed;
}

void CubeMap::local_slots(const Eigen::Vector3d& p_sensor_world, std::vector<std::uint32_t>& slots) const {
  slots.clear();
  const CubeCoord c = cube_of(p_sensor_world);
  for (int i = c.x() - config_.local_half_width; i <= c.x() + config_.local_half_width; ++i) {
    for (int j = c.y() - config_.local_half_height; j <= c.y() + config_.local_half_height; ++j) {
      for (int k = c.z() - config_.local_half_depth; k <= c.z() + config_.local_half_depth; ++k) {
        const CubeCoord cube(i, j, k);
        if (!in_window(cube)) continue;
        const std::uint32_t slot = slot_of(cube);
        if (slots_[slot]) slots.push_back(slot);
      }
    }
  }
}

std::uint64_t CubeMap::voxel_key(const MapPoint& p, float inverse_voxel) const {
  const auto group = static_cast<std::uint64_t>(p.group) & 0xFu;
  return (group << 60) | (axis_bits(p.x_m, inverse_voxel) << 40) | (axis_bits(p.y_m, inverse_voxel) << 20) |
         axis_bits(p.z_m, inverse_voxel);
}

InsertCounts CubeMap::insert(FeatureKind kind, std::span<const MapPoint> points, float hit_log_odds, float max_log_odds) {
  InsertCounts counts;
  const float voxel_m = kind == FeatureKind::kEdge ? config_.edge_voxel_m : config_.plane_voxel_m;
  const float inverse_voxel = 1.0F / voxel_m;
  pending_.clear();
  for (std::size_t i = 0; i < points.size(); ++i) {
    const MapPoint& p = points[i];
    const CubeCoord c = cube_of(Eigen::Vector3d(p.x_m, p.y_m, p.z_m));
    if (!in_window(c)) {
      ++counts.outside_window;
      continue;
    }
    pending_.push_back({slot_of(c), voxel_key(p, inverse_voxel), static_cast<std::uint32_t>(i)});
  }
  std::sort(pending_.begin(), pending_.end());
  for (std::size_t begin = 0; begin < pending_.size();) {
    std::size_t end = begin;
    while (end < pending_.size() && pending_[end].slot == pending_[begin].slot) ++end;
    auto& cube = slots_[pending_[begin].slot];
    if (!cube) {
      cube = std::make_unique<Cube>();
      const MapPoint& p = points[pending_[begin].index];
      cube->coord = cube_of(Eigen::Vector3d(p.x_m, p.y_m, p.z_m));
      ++allocated_;
    }
    merge_into(cube->clouds[static_cast<std::size_t>(kind)], points,
               std::span<const Pending>(pending_).subspan(begin, end - begin), hit_log_odds, max_log_odds, counts);
    ++counts.touched_cubes;
    begin = end;
  }
  return counts;
}

// Re-voxelises one cloud with its new points: both are sorted by key, so one merge pass keeps
// the cloud sorted and gives each voxel one centroid.
void CubeMap::merge_into(Cloud& cloud, std::span<const MapPoint> points, std::span<const Pending> incoming,
                         float hit_log_odds, float max_log_odds, InsertCounts& counts) {
  merged_.keys.clear();
  merged_.points.clear();
  merged_.keys.reserve(cloud.keys.size() + incoming.size());
  merged_.points.reserve(cloud.points.size() + incoming.size());
  std::size_t i = 0;
  std::size_t j = 0;
  while (i < cloud.keys.size() || j < incoming.size()) {
    if (j == incoming.size() || (i < cloud.keys.size() && cloud.keys[i] < incoming[j].key)) {
      merged_.keys.push_back(cloud.keys[i]);
      merged_.points.push_back(cloud.points[i]);
      ++i;
      continue;
    }
    const std::uint64_t key = incoming[j].key;
    double x = 0.0, y = 0.0, z = 0.0;
    std::size_t end = j;
    for (; end < incoming.size() && incoming[end].key == key; ++end) {
      const MapPoint& p = points[incoming[end].index];
      x += p.x_m;
      y += p.y_m;
      z += p.z_m;
    }
    const auto n = static_cast<double>(end - j);
    MapPoint voxel;
    if (i < cloud.keys.size() && cloud.keys[i] == key) {
      voxel = cloud.points[i++];
      const double w = std::min<double>(voxel.observations, config_.merge_weight_cap);
      voxel.x_m = static_cast<float>((w * voxel.x_m + x) / (w + n));
      voxel.y_m = static_cast<float>((w * voxel.y_m + y) / (w + n));
      voxel.z_m = static_cast<float>((w * voxel.z_m + z) / (w + n));
      voxel.stability = std::min(voxel.stability + hit_log_odds, max_log_odds);
      if (voxel.observations < std::numeric_limits<std::uint16_t>::max()) ++voxel.observations;
      counts.merged += static_cast<std::uint32_t>(end - j);
    } else {
      voxel = points[incoming[j].index];  // labels and stability of the voxel's first point
      voxel.x_m = static_cast<float>(x / n);
      voxel.y_m = static_cast<float>(y / n);
      voxel.z_m = static_cast<float>(z / n);
      voxel.observations = 1;
      ++counts.created;
    }
    merged_.keys.push_back(key);
    merged_.points.push_back(voxel);
    j = end;
  }
  cloud.keys.swap(merged_.keys);
  cloud.points.swap(merged_.points);
}

std::span<const MapPoint> CubeMap::cloud(std::uint32_t slot, FeatureKind kind) const {
  return slots_[slot]->clouds[static_cast<std::size_t>(kind)].points;
}

std::size_t CubeMap::point_count(FeatureKind kind) const {
  std::size_t n = 0;
  for (const auto& cube : slots_) {
    if (cube) n += cube->clouds[static_cast<std::size_t>(kind)].points.size();
  }
  return n;
}

void CubeMap::allocated_slots(std::vector<std::uint32_t>& slots) const {
  slots.clear();
  for (std::size_t s = 0; s < slots_.size(); ++s) {
    if (slots_[s]) slots.push_back(static_cast<std::uint32_t>(s));
  }
}

bool CubeMap::invariants_hold() const {
  std::size_t allocated = 0;
  for (std::size_t s = 0; s < slots_.size(); ++s) {
    const auto& cube = slots_[s];
    if (!cube) continue;
    ++allocated;
    if (!in_window(cube->coord) || slot_of(cube->coord) != s) return false;
    for (std::size_t k = 0; k < kFeatureKinds; ++k) {
      const Cloud& cloud = cube->clouds[k];
      if (cloud.keys.size() != cloud.points.size()) return false;
      for (std::size_t i = 0; i < cloud.keys.size(); ++i) {
        if (i > 0 && !(cloud.keys[i - 1] < cloud.keys[i])) return false;
        if ((cloud.keys[i] >> 60) != (static_cast<std::uint64_t>(cloud.points[i].group) & 0xFu)) return false;
      }
    }
  }
  return allocated == allocated_;
}

void CubeMap::clear() {
  for (auto& cube : slots_) cube.reset();
  allocated_ = 0;
}

}  // namespace saloam::map
