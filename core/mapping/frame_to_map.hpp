#pragma once
// Frame-to-map mapping (METHOD.md section 4, Algorithm 1): predict with the correction, match
// the scan's down-sampled features against the local map (same label group only), solve,
// update the correction, run the second dynamic filter, insert.

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include <ceres/loss_function.h>

#include "core/features/voxel_filter.hpp"
#include "core/map/cube_map.hpp"
#include "core/mapping/dynamic_filter.hpp"
#include "core/mapping/local_map.hpp"
#include "core/mapping/map_fit.hpp"
#include "core/mapping/mapping_output.hpp"
#include "core/mapping/visibility_image.hpp"
#include "core/odometry/degeneracy.hpp"
#include "core/parallel/helper_thread.hpp"
#include "core/residuals/cost_function_pool.hpp"
#include "core/residuals/pose_parameters.hpp"

namespace saloam::mapping {

struct MappingConfig {
  /// 2: filter 2's visibility image is built on a helper thread while the scan is registered
  /// (neither reads the other's result: same map, same poses); 1: all on the mapping thread.
  std::uint32_t threads = 2;
  map::CubeMapConfig map;                 ///< cube window, local map, map voxels
  float edge_voxel_m = 0.4F;              ///< down-sampling of the scan's edges before matching (A-LOAM), m
  float plane_voxel_m = 0.8F;             ///< ... of its planes (A-LOAM), m
  float max_fifth_squared_m2 = 1.0F;      ///< 5-NN accepted if the 5th is closer than this (A-LOAM), m^2
  /// The k-d trees hold only map points within sqrt(max_fifth_squared_m2) + this of a feature at
  /// the predicted pose [ours]: the others can never be accepted as a neighbour unless the solve
  /// moves the scan by more than this. Negative: the whole local map (A-LOAM).
  float footprint_margin_m = 1.0F;
  FitConfig fit;                          ///< line / plane tests (A-LOAM)
  std::uint32_t rounds = 2;               ///< association + solve rounds (A-LOAM)
  /// A later round keeps a feature's correspondence (found or not) when the feature moved less
  /// than this since it was searched [ours]: the 5 neighbours and their fit would be the same.
  /// 0 re-searches every feature every round (A-LOAM).
  float research_distance_m = 0.05F;
  std::uint32_t iterations_per_round = 4; ///< Ceres iterations per round (A-LOAM)
  double huber_m = 0.1;                   ///< Huber loss scale (A-LOAM), m
  std::uint32_t min_local_edges = 10;     ///< solve only with more local edge points (A-LOAM: 10)
  std::uint32_t min_local_planes = 50;    ///< ... and more local plane points (A-LOAM: 50)
  std::uint32_t warn_below_correspondences = 10;  ///< status flag below this many in a round
  odometry::DegeneracyConfig degeneracy;  ///< same scaling and threshold as odometry's
  DynamicFilterConfig dynamic;            ///< the second dynamic filter
  VisibilityConfig visibility;            ///< the range image of each scan that filter 2 reads
};

class FrameToMap {
 public:
  explicit FrameToMap(MappingConfig config = {});
  const MappingConfig& config() const { return config_; }

  /// Processes one scan; reuses `out`. Never throws on bad input: the status says what happened.
  void process(const MappingInput& input, MappingOutput& out);

  const map::CubeMap& map() const { return map_; }
  const Eigen::Isometry3d& T_world_odom() const { return T_world_odom_; }
  std::size_t pending_points() const { return filter_.pending_points(); }

  /// Map points whose ground-truth label is a moving class (252-259): ghosts of moving objects.
  std::size_t ghost_points() const;

 private:
  struct Correspondence {
    bool searched = false;
    Eigen::Vector3f query = Eigen::Vector3f::Zero();  // world position the search was made at
    bool found = false;
    bool edge = false;
    Line line;
    Plane plane;
  };
  void downsample(const features::FeatureSet& features, bool semantic);
  void build_local_map(const Eigen::Isometry3d& T_world_lidar, bool semantic);
  void solve(Eigen::Isometry3d& T_world_lidar, bool semantic, MappingOutput& out);
  std::uint32_t associate(const Eigen::Isometry3d& T_world_lidar, bool semantic, ceres::Problem& problem,
                          odometry::CorrespondenceCounts& counts);
  /// matches[i], the correspondence of a feature at `query`: searched, or kept from the previous
  /// round. Touches nothing else (the searches run on two threads).
  void match(std::vector<Correspondence>& matches, std::size_t i, const Eigen::Vector3f& query, bool edge,
             semantic::LabelGroup group, const Eigen::Vector3d& sensor);
  void mark_support(const Eigen::Isometry3d& T_world_lidar);
  bool prepare(const features::FeatureSet& features, bool semantic, const Eigen::Isometry3d& T_world_lidar,
               MappingOutput& out);
  void register_scan(const MappingInput& input, bool semantic, bool first, Eigen::Isometry3d& T_world_lidar,
                     MappingOutput& out);
  void build_visibility(const MappingInput& input, double& ms);
  void build_candidates(const MappingInput& input, const Eigen::Isometry3d& T_world_lidar, bool semantic);
  Eigen::Isometry3d pose() const;

  MappingConfig config_;
  std::unique_ptr<parallel::HelperThread> helper_;  // threads >= 2
  map::CubeMap map_;
  DynamicFilter filter_;
  LocalMap local_;
  Eigen::Isometry3d T_world_odom_ = Eigen::Isometry3d::Identity();
  ceres::HuberLoss huber_;
  residuals::PoseParameters pose_;  // T_world_lidar in Ceres' parameter blocks
  residuals::CostFunctionPool residuals_;  // the residuals of a round's problem

  // Scratch, reused from scan to scan.
  std::vector<std::uint32_t> slots_;
  VisibilityImage visibility_;  // what this scan saw, for filter 2
  Footprint footprint_;
  std::vector<Eigen::Vector3f> predicted_;  // the features at the predicted pose, world frame
  features::VoxelFilter voxel_filter_;
  std::vector<std::uint32_t> all_;
  std::vector<features::FeaturePoint> edges_;   // down-sampled, scan-end frame
  std::vector<features::FeaturePoint> planes_;
  std::vector<Correspondence> edge_matches_;
  std::vector<Correspondence> plane_matches_;
  std::vector<std::uint8_t> edge_supported_;
  std::vector<std::uint8_t> plane_supported_;
  std::vector<MapCandidate> candidates_;
  std::array<std::vector<map::MapPoint>, map::kFeatureKinds> insert_;
};

}  // namespace saloam::mapping
