#pragma once
// The local map of one scan (A-LOAM's laserCloudCornerFromMap / SurfFromMap): the points of
// the cubes around the sensor, copied into one cloud per feature kind and label group, each
// with its own k-d tree, rebuilt every scan. Correspondences never cross label groups.

#include <array>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "core/map/cube_map.hpp"
#include "core/mapping/map_fit.hpp"
#include "core/preprocess/kd_tree.hpp"

namespace saloam::mapping {

/// The cells of a box that lie within `reach` of a set of points (a dense bitmap of cells of edge
/// `reach`, each point marking its cell and the 26 around it): a superset of everything within
/// `reach` of any of the points.
class Footprint {
 public:
  void build(const Eigen::Vector3d& box_min, const Eigen::Vector3d& box_max, double reach_m,
             std::span<const Eigen::Vector3f> points);
  bool contains(float x, float y, float z) const;
  void clear() { empty_ = true; }

 private:
  bool cell(float x, float y, float z, int& i, int& j, int& k) const;
  bool empty_ = true;
  Eigen::Vector3f min_ = Eigen::Vector3f::Zero();
  float inverse_cell_ = 1.0F;
  int nx_ = 0, ny_ = 0, nz_ = 0;
  std::vector<std::uint64_t> bits_;
};

class LocalMap {
 public:
  /// Copies the points of `slots`, only those inside `footprint` when one is given. With
  /// `by_group` each label group gets its own cloud (semantic mode); without, every point goes
  /// to one cloud per kind (geometric mode: no labels).
  void build(const map::CubeMap& map, std::span<const std::uint32_t> slots, bool by_group,
             const Footprint* footprint = nullptr);

  std::size_t size(map::FeatureKind kind) const;
  std::size_t size(map::FeatureKind kind, semantic::LabelGroup group) const;

  /// The 5 nearest points of `group` (any group in geometric mode) to `query`, world frame;
  /// false unless 5 were found and the 5th is closer than sqrt(max_fifth_squared_m2) (A-LOAM: 1 m^2).
  bool nearest5(map::FeatureKind kind, semantic::LabelGroup group, const Eigen::Vector3f& query,
                float max_fifth_squared_m2, FitPoints& points) const;

 private:
  static constexpr std::size_t kGroups = semantic::kLabelGroupCount;
  std::size_t cloud_of(semantic::LabelGroup group) const {
    return by_group_ ? static_cast<std::size_t>(group) : static_cast<std::size_t>(semantic::LabelGroup::kInvalid);
  }

  bool by_group_ = true;
  std::array<std::array<std::vector<map::MapPoint>, kGroups>, map::kFeatureKinds> points_;
  std::array<std::array<preprocess::KdTree<map::MapPoint>, kGroups>, map::kFeatureKinds> trees_;
};

}  // namespace saloam::mapping
