#pragma once
// What the mapping stage takes and gives once per scan (docs/mapping.md).

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "core/odometry/odometry_output.hpp"
#include "core/scan/scan.hpp"

namespace saloam::mapping {

/// One scan for mapping: odometry's result (features in the scan-end frame), the whole scan
/// with its labels (what it saw, for the second dynamic filter) and, for evaluation only, the
/// ground-truth label of every scan point.
struct MappingInput {
  std::uint64_t index = 0;  ///< pipeline index of the scan: 0, 1, 2, ... (never reset)
  odometry::OdometryOutput odometry;
  /// The scan as odometry got it; mapping bins it into filter 2's range image on its own
  /// thread (off the pose's latency path).
  Scan scan;
  /// One SemanticKITTI word per point of `scan`, or empty (unlabelled).
  std::vector<std::uint32_t> labels;
  /// The points carry firing times (false: motion-compensated scans, e.g. KITTI, taken as
  /// fired at the scan end).
  bool use_firing_times = true;
  /// Ground truth per point of the scan (simulator sidecar, SemanticKITTI .label), or empty.
  /// Only stored with map points (MapPoint::truth_label) to count ghosts; never used to decide.
  std::vector<std::uint32_t> truth_labels;
  /// Whether the features were deskewed with a measured sweep motion (or need no deskew). The
  /// first scan and scans after a gap are deskewed with a guess (no motion, or a prediction):
  /// they are registered but not inserted, so that a distorted sweep never becomes map.
  bool sweep_motion_known = true;
};

/// Why the mapping result is what it is (bit set; 0 = a normal solve).
enum MappingStatus : std::uint32_t {
  kMappingFirstScan = 1u << 0,           ///< the map was empty: features inserted at the prediction
  kMappingSkipped = 1u << 1,             ///< odometry did not use the scan (no features): nothing changed
  kMappingMapTooSmall = 1u << 2,         ///< too few local map points to solve: inserted at the prediction
  kMappingFewCorrespondences = 1u << 3,  ///< fewer than the warning count in a round
  kMappingNoCorrespondences = 1u << 4,   ///< none: the prediction is kept
  kMappingSolverFailed = 1u << 5,        ///< Ceres failed: the prediction is kept
  kMappingDegenerate = 1u << 6,          ///< at least one direction unconstrained (degeneracy.axes)
  kMappingNotInserted = 1u << 7,         ///< deskewed without a measured motion: registered, not inserted
};
/// "first-scan|degenerate", or "ok".
std::string describe_mapping_status(std::uint32_t status);

/// The second dynamic filter's work on one scan.
struct DynamicFilterCounters {
  std::uint32_t movable_features = 0;   ///< movable-class features of the scan (semantic mode)
  std::uint32_t movable_inserted = 0;   ///< ... inserted at once: their cluster had consistent same-label support
  std::uint32_t movable_held = 0;       ///< ... held back (pending): no support or a large residual
  std::uint32_t pending_confirmed = 0;  ///< pending points inserted: this scan saw them again
  std::uint32_t pending_rejected = 0;   ///< pending points dropped: this scan saw through them or another label
  std::uint32_t pending_expired = 0;    ///< pending points dropped: no evidence for too many scans
  std::uint32_t checked = 0;            ///< map points tested against the scan's visibility image
  std::uint32_t seen_again = 0;         ///< ... seen again at their range (with their label group)
  std::uint32_t seen_through = 0;       ///< ... a ray passed them to a farther return
  std::uint32_t label_conflicts = 0;    ///< ... seen at their range with another label group
  std::uint32_t deleted = 0;            ///< map points removed: stability below the threshold
};

/// Map size after the scan.
struct MapCounts {
  std::uint32_t edges = 0;           ///< edge points in the whole map
  std::uint32_t planes = 0;          ///< plane points in the whole map
  std::uint32_t local_edges = 0;     ///< edge points of the local map (the k-d trees)
  std::uint32_t local_planes = 0;
  std::uint32_t cubes = 0;           ///< allocated cubes (<= 21 x 21 x 11)
  std::uint32_t cubes_freed = 0;     ///< cubes freed by the window's roll this scan
  std::uint32_t created = 0;         ///< new voxels this scan
  std::uint32_t merged = 0;          ///< features merged into existing voxels this scan
  std::uint32_t outside_window = 0;  ///< features dropped: outside the window
};

/// Wall-clock milliseconds (not deterministic; never fed back).
struct MappingTimings {
  double visibility_ms = 0.0;   ///< binning the scan into filter 2's range image
  double prepare_ms = 0.0;      ///< window roll, local map copy, k-d tree builds
  double downsample_ms = 0.0;   ///< voxel filter of the scan's features
  double association_ms = 0.0;  ///< 5-NN searches and line/plane fits, all rounds
  double solve_ms = 0.0;        ///< Ceres, all rounds
  double degeneracy_ms = 0.0;
  double filter_ms = 0.0;       ///< dynamic filter 2: map stability, pending decisions, gate
  double insert_ms = 0.0;       ///< insertion and re-voxelisation
  double total_ms = 0.0;
};

struct MappingOutput {
  std::uint64_t index = 0;             ///< MappingInput::index
  std::uint64_t scan_sequence = 0;
  std::int64_t scan_end_stamp_ns = 0;
  std::uint32_t status = 0;            ///< MappingStatus bits
  bool solved = false;                 ///< T_world_lidar comes from a solve (not the prediction)
  Eigen::Isometry3d T_world_lidar = Eigen::Isometry3d::Identity();  ///< the LiDAR at scan end, after the solve
  Eigen::Isometry3d T_world_odom = Eigen::Isometry3d::Identity();   ///< the correction after this scan
  /// Of the final solve, in the LiDAR frame (x, y, z, roll, pitch, yaw), same scaling as
  /// odometry's (odometry::DegeneracyConfig). All axes set when there was no solve.
  odometry::Degeneracy degeneracy;
  /// The scaled information J^T J of the final solve in the LiDAR frame (zero without a solve).
  Eigen::Matrix<double, 6, 6> information = Eigen::Matrix<double, 6, 6>::Zero();
  odometry::CorrespondenceCounts correspondences;
  DynamicFilterCounters dynamic;
  MapCounts map;
  MappingTimings timings;
};

}  // namespace saloam::mapping
