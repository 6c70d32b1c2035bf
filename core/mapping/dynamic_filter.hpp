#pragma once
// The second dynamic filter (METHOD.md section 4, step 6; the paper says it exists, the rule
// is ours, every number a key of DynamicFilterConfig):
//
// 1. Insertion gate (semantic mode). A movable-class feature (vehicle, human, or a movable point
//    whose labels carry no motion, "undecided" after filter 1) is inserted at once only if its
//    cluster (instance id, or filter 1's movable cluster) found consistent same-label support in
//    the map: a correspondence whose residual after the solve is small, for enough of its
//    points. Otherwise the cluster is held back ("pending") and decided by the next scans.
// 2. Scan-to-scan evidence for pending clusters: a later scan that sees the points again at their
//    range with their label inserts the cluster (a parked car); one that sees through them or
//    sees another label there drops it (a car that moved on); no evidence for
//    `pending_max_scans` scans drops it too.
// 3. Map stability (SuMa++-style log-odds, every mode): each local map point the scan can see is
//    raised when seen again with its label, lowered when a ray passes through it to a farther
//    return (seen through) or a return at its range carries another label (a penalty of 1.0 for
//    movable classes, as SuMa++); points below the threshold are deleted. This also removes the
//    ghosts of geometric mode, where no label says what moves.

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Geometry>

#include "core/map/cube_map.hpp"
#include "core/mapping/mapping_output.hpp"
#include "core/mapping/visibility_image.hpp"

namespace saloam::mapping {

struct DynamicFilterConfig {
  bool enabled = true;  ///< off: every feature is inserted and map points are never scored
  // Insertion gate and pending decisions.
  float max_support_residual_m = 0.3F;  ///< a supporting correspondence's residual after the solve, m
  /// A movable cluster is inserted at once when at least this share of its features are supported.
  float min_supported_fraction = 0.5F;
  std::uint32_t pending_max_scans = 3;  ///< pending clusters without evidence this long are dropped, scans
  // Stability, log-odds.
  float initial_log_odds = 0.0F;        ///< a new map point
  float hit_log_odds = 0.4F;            ///< seen again at its range with its label group
  float see_through_log_odds = 0.5F;    ///< subtracted: a ray passed through it to a farther return
  float movable_label_penalty = 1.0F;   ///< subtracted: another label at a movable point's range (SuMa++)
  float static_label_penalty = 0.0F;    ///< subtracted: another label at a static point's range
  float max_log_odds = 3.0F;            ///< cap, so that a long-seen point can still go (SuMa++: 20)
  /// Cap for movable-class points: an object sliding along its own surface (a car passing) looks
  /// static to each single scan, so what it leaves behind must go after a few seen-through rays.
  float movable_max_log_odds = 1.0F;
  float delete_below_log_odds = -1.0F;  ///< points below are deleted
  // Geometry of the evidence.
  float range_margin_m = 0.3F;          ///< "at its range": within this plus the fraction below, m
  float range_margin_fraction = 0.02F;  ///< ... of the point's range
  float max_check_range_m = 60.0F;      ///< map points farther from the sensor are not scored, m
};

/// A feature of the current scan, in the world frame after the solve, ready for the map.
struct MapCandidate {
  map::MapPoint point;
  map::FeatureKind kind = map::FeatureKind::kPlane;
  bool supported = false;        ///< consistent same-label map correspondence after the solve
  std::uint64_t cluster = 0;     ///< movable points: instance / cluster key (see cluster_key)
};

/// Key of a movable point's object: the instance id of its label, else filter 1's cluster number,
/// else the point alone; made unique per scan by the scan index.
std::uint64_t cluster_key(std::uint64_t scan_index, std::uint32_t label, std::uint16_t movable_cluster,
                          std::uint32_t point_index);

class DynamicFilter {
 public:
  explicit DynamicFilter(DynamicFilterConfig config = {});
  const DynamicFilterConfig& config() const { return config_; }

  /// Scores the points of `slots` within max_check_range_m against the scan and deletes the
  /// unstable ones (step 3).
  void update_map(map::CubeMap& map, std::span<const std::uint32_t> slots, const Eigen::Isometry3d& T_world_lidar,
                  const VisibilityImage& image, DynamicFilterCounters& counters) const;

  /// Decides the pending clusters with this scan (step 2) and moves the confirmed points to
  /// `insert` (indexed by FeatureKind).
  void decide_pending(const Eigen::Isometry3d& T_world_lidar, const VisibilityImage& image,
                      std::array<std::vector<map::MapPoint>, map::kFeatureKinds>& insert,
                      DynamicFilterCounters& counters);

  /// The gate (step 1): static points go to `insert`; movable clusters with support too, the
  /// others become pending. Candidates of movable points carry kMapPointMovable.
  void gate(std::span<const MapCandidate> candidates, std::array<std::vector<map::MapPoint>, map::kFeatureKinds>& insert,
            DynamicFilterCounters& counters);

  std::size_t pending_points() const { return pending_.size(); }
  void clear() { pending_.clear(); }

 private:
  enum class Evidence : std::uint8_t { kNone, kSeenAgain, kSeenThrough, kOtherLabel };
  Evidence evidence(const map::MapPoint& p, const Eigen::Isometry3f& T_lidar_world, const VisibilityImage& image) const;

  struct PendingPoint {
    map::MapPoint point;
    map::FeatureKind kind = map::FeatureKind::kPlane;
    std::uint64_t cluster = 0;
    std::uint32_t age = 0;  // scans without evidence
  };
  struct ClusterTally {
    std::uint64_t cluster = 0;
    std::uint32_t first = 0;  // index of its first point (the points of a cluster are contiguous)
    std::uint32_t count = 0;
    std::uint32_t positive = 0;  // supported / seen again
    std::uint32_t negative = 0;  // seen through / other label
  };
  // Tallies per cluster of `keys` (contiguous runs of equal keys).
  static void tally(std::span<const std::uint64_t> keys, std::vector<ClusterTally>& clusters);

  DynamicFilterConfig config_;
  std::vector<PendingPoint> pending_;  // sorted by cluster key
  // Scratch.
  std::vector<std::uint32_t> order_;
  std::vector<std::uint64_t> keys_;
  std::vector<ClusterTally> clusters_;
  std::vector<PendingPoint> kept_;
};

}  // namespace saloam::mapping
