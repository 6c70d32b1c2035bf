#pragma once
// A-LOAM's rolling cube map (METHOD.md section 4, step 2): a window of 21 x 21 x 11 cubes of
// 50 m that follows the sensor. Each cube holds one cloud per feature kind (edges, planes),
// voxelised (0.4 / 0.8 m) with one centroid per voxel and label group, so that the clouds of a
// label group are contiguous runs (the per-group clouds of the method).
//
// Rolling: A-LOAM shifts its cube array when the sensor comes within 3 cubes of a border. Here
// a cube at integer cube coordinate c lives in slot c mod (21, 21, 11), so moving the window is
// a change of its origin; cubes that leave the window are freed. The memory is bounded by the
// window, however long the drive.
//
// Invariants (checked by tests): every allocated cube lies inside the window; each cloud is
// sorted by voxel key (label group in the top bits) with no key twice.

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "core/map/map_point.hpp"

namespace saloam::map {

struct CubeMapConfig {
  float cube_m = 50.0F;             ///< cube edge (A-LOAM), m
  int width = 21;                   ///< cubes along x (A-LOAM)
  int height = 21;                  ///< cubes along y (A-LOAM)
  int depth = 11;                   ///< cubes along z (A-LOAM)
  int recentre_margin = 3;          ///< re-centre when the sensor is closer than this to a border, cubes (A-LOAM)
  int local_half_width = 2;         ///< local map: cubes +-this along x around the sensor (A-LOAM)
  int local_half_height = 2;        ///< ... along y (A-LOAM)
  int local_half_depth = 1;         ///< ... along z (A-LOAM)
  /// Cubes farther than this from the sensor's cube along x or y are freed even inside the
  /// window [ours]. A-LOAM keeps the whole window (10 here); a smaller radius keeps the memory
  /// of a long drive flat once the path has left the radius, at the price of forgetting
  /// places the drive comes back to after more than the radius. At least the local map's.
  int retain_half_width = 4;
  float edge_voxel_m = 0.4F;        ///< voxel of the edge map (A-LOAM mapping_line_resolution), m
  float plane_voxel_m = 0.8F;       ///< voxel of the plane map (A-LOAM mapping_plane_resolution), m
  /// A voxel's existing centroid counts as min(observations, this) points when new points merge
  /// into it. 1 is A-LOAM (its voxel filter averages the old centroid and the new points with
  /// equal weights); larger values make the map a longer-term average.
  std::uint32_t merge_weight_cap = 1;
};

/// How the new points of one insert() were placed.
struct InsertCounts {
  std::uint32_t created = 0;         ///< new voxels
  std::uint32_t merged = 0;          ///< points merged into an existing voxel (a re-observation)
  std::uint32_t outside_window = 0;  ///< dropped: outside the cube window (A-LOAM drops them too)
  std::uint32_t touched_cubes = 0;   ///< cubes re-voxelised
};

/// Integer cube coordinate; cube c covers [c * cube - cube / 2, c * cube + cube / 2) per axis
/// (A-LOAM's int((x + 25) / 50) with its correction for negatives, i.e. floor).
using CubeCoord = Eigen::Vector3i;

class CubeMap {
 public:
  explicit CubeMap(CubeMapConfig config = {});
  const CubeMapConfig& config() const { return config_; }

  CubeCoord cube_of(const Eigen::Vector3d& p_world) const;
  /// Rolls the window so that the sensor's cube is at least recentre_margin cubes from every
  /// border; frees the cubes that fall out, and those beyond retain_half_width. Returns the
  /// number of cubes freed.
  std::size_t recentre(const Eigen::Vector3d& p_sensor_world);
  bool in_window(const CubeCoord& c) const;

  /// Slots of the allocated cubes of the local map around the sensor, in a fixed order.
  void local_slots(const Eigen::Vector3d& p_sensor_world, std::vector<std::uint32_t>& slots) const;

  /// Inserts world points of one kind: each goes to its cube and voxel (kept per label group);
  /// a point whose voxel is occupied merges into it (the centroid moves, stability rises by
  /// `hit_log_odds` up to `max_log_odds`); new voxels start at the point's own stability.
  /// Only the cubes that received points are re-voxelised.
  InsertCounts insert(FeatureKind kind, std::span<const MapPoint> points, float hit_log_odds, float max_log_odds);

  /// The cloud of an allocated slot (sorted by voxel key).
  std::span<const MapPoint> cloud(std::uint32_t slot, FeatureKind kind) const;
  /// Calls update(MapPoint&) on every point of the slot's cloud and removes those for which it
  /// returns true (order kept). Returns how many were removed.
  template <typename Update>
  std::size_t update_and_erase(std::uint32_t slot, FeatureKind kind, Update&& update);

  std::size_t allocated_cubes() const { return allocated_; }
  std::size_t point_count(FeatureKind kind) const;
  std::size_t capacity_cubes() const { return slots_.size(); }
  /// Every allocated slot, in slot order (for export and statistics).
  void allocated_slots(std::vector<std::uint32_t>& slots) const;
  CubeCoord window_origin() const { return origin_; }
  /// The coordinate of the cube in an allocated slot.
  CubeCoord slot_coord(std::uint32_t slot) const { return slots_[slot]->coord; }

  /// Drops every point (the window stays).
  void clear();

  /// The invariants of the header comment; for tests and debug checks.
  bool invariants_hold() const;

 private:
  struct Cloud {
    std::vector<std::uint64_t> keys;  // voxel key per point (group | voxel), ascending
    std::vector<MapPoint> points;
  };
  struct Cube {
    CubeCoord coord = CubeCoord::Zero();
    std::array<Cloud, kFeatureKinds> clouds;
  };
  struct Pending {  // a new point headed for a cube
    std::uint32_t slot = 0;
    std::uint64_t key = 0;
    std::uint32_t index = 0;  // into the inserted span
    bool operator<(const Pending& o) const {
      return slot < o.slot || (slot == o.slot && (key < o.key || (key == o.key && index < o.index)));
    }
  };

  std::uint32_t slot_of(const CubeCoord& c) const;
  std::uint64_t voxel_key(const MapPoint& p, float inverse_voxel) const;
  void merge_into(Cloud& cloud, std::span<const MapPoint> points, std::span<const Pending> incoming, float hit_log_odds,
                  float max_log_odds, InsertCounts& counts);

  CubeMapConfig config_;
  CubeCoord size_;
  CubeCoord origin_;  // smallest cube coordinate of the window
  std::vector<std::unique_ptr<Cube>> slots_;
  std::size_t allocated_ = 0;
  // Scratch, reused from scan to scan.
  std::vector<Pending> pending_;
  Cloud merged_;
};

template <typename Update>
std::size_t CubeMap::update_and_erase(std::uint32_t slot, FeatureKind kind, Update&& update) {
  Cloud& cloud = slots_[slot]->clouds[static_cast<std::size_t>(kind)];
  std::size_t kept = 0;
  for (std::size_t i = 0; i < cloud.points.size(); ++i) {
    if (update(cloud.points[i])) continue;
    if (kept != i) {
      cloud.points[kept] = cloud.points[i];
      cloud.keys[kept] = cloud.keys[i];
    }
    ++kept;
  }
  const std::size_t removed = cloud.points.size() - kept;
  cloud.points.resize(kept);
  cloud.keys.resize(kept);
  return removed;
}

}  // namespace saloam::map
