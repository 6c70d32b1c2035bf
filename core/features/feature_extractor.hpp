#pragma once
// Feature extraction (METHOD.md section 2): candidates by label (semantic mode) or by
// curvature alone (geometric mode), then A-LOAM's sector culling and voxel down-sampling.

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "core/features/candidates.hpp"
#include "core/features/feature_set.hpp"
#include "core/features/voxel_filter.hpp"
#include "core/parallel/helper_thread.hpp"

namespace saloam::features {

struct FeatureConfig {
  FeatureMode mode = FeatureMode::kSemantic;
  std::uint32_t sectors_per_ring = 6;        ///< equal index ranges per ring (A-LOAM)
  std::uint32_t max_sharp_per_sector = 2;    ///< sharp edges per sector (A-LOAM)
  std::uint32_t max_edges_per_sector = 20;   ///< less-sharp edges per sector, sharp included (A-LOAM)
  std::uint32_t max_flat_per_sector = 4;     ///< flat points per sector (A-LOAM)
  /// c = |sum_{k=-5..5,k!=0} p_{i+k} - 10 p_i|^2 above: edge, below: plane (A-LOAM), m^2.
  float curvature_threshold_m2 = 0.1F;
  /// Neighbour suppression (+-5 points) stops at a squared gap above this (A-LOAM), m^2.
  float suppression_gap_m2 = 0.05F;
  float plane_voxel_m = 0.2F;   ///< voxel for less-flat points (A-LOAM), m
  float ground_voxel_m = 0.4F;  ///< semantic mode: voxel for less-flat ground points [ours], m
  /// Semantic mode: also apply the curvature threshold to labelled candidates. Off: the labels
  /// replace the curvature test and curvature only ranks candidates within a sector (paper).
  bool semantic_curvature_gate = false;
  CandidateRules candidates;    ///< semantic mode: which labels are candidates
};

/// Half-window of the curvature and of neighbour suppression (A-LOAM: 5 points each side).
inline constexpr std::size_t kCurvatureHalfWindow = 5;

class FeatureExtractor {
 public:
  /// With a `helper` (which must outlive this), the upper rings are extracted on it: the same
  /// features as on one thread.
  explicit FeatureExtractor(FeatureConfig config = {}, parallel::HelperThread* helper = nullptr);
  const FeatureConfig& config() const { return config_; }

  /// Extracts the features of one filtered scan (any point order; rings are read from the
  /// points, each ring in the order given). Reuses `out`'s memory.
  void extract(std::span<const preprocess::LabelledPoint> points, std::uint64_t scan_sequence, FeatureSet& out);

  /// extract() in two steps, for a caller that needs the less-flat planes later than the rest:
  /// frame-to-frame registration matches only sharp edges and flat planes, and the planes'
  /// down-sampling (a third of the extraction) can wait until the pose is out. The first step
  /// fills all but out.planes; the second adds those, exactly as extract() would, and must
  /// follow before the next scan.
  void extract_all_but_planes(std::span<const preprocess::LabelledPoint> points, std::uint64_t scan_sequence,
                              FeatureSet& out);
  void extract_planes(FeatureSet& out);

 private:
  // What one thread needs of its own to extract rings (rings are independent of each other).
  struct RingScratch {
    std::vector<std::uint64_t> edge_order;   // sort_key of a sector's edge candidates
    std::vector<std::uint64_t> plane_order;  // ... and of its plane candidates
    std::vector<std::uint32_t> ring_planes;  // less-flat points of a ring, into ordered_
    VoxelFilter voxel_filter;
  };
  void extract_rings(std::size_t first_ring, std::size_t end_ring, RingScratch& scratch, FeatureSet& out);
  void extract_ring(std::size_t begin, std::size_t end, RingScratch& scratch, FeatureSet& out);
  void planes_of_rings(std::size_t first_ring, std::size_t end_ring, RingScratch& scratch, FeatureSet& out);
  static void append(const std::vector<FeaturePoint>& from, std::vector<FeaturePoint>& to);
  /// A-LOAM keeps a ring when scanEndInd - scanStartInd >= 6, i.e. at least 2h + 7 points.
  static constexpr std::size_t kMinRingPoints = 2 * kCurvatureHalfWindow + 7;
  void cull_sector(std::size_t sp, std::size_t ep, RingScratch& scratch, FeatureSet& out);
  void suppress_neighbours(std::size_t index);
  bool edge_ok(std::size_t i) const;
  std::uint64_t sort_key(std::size_t i) const;
  bool plane_ok(std::size_t i) const;

  FeatureConfig config_;
  parallel::HelperThread* helper_;
  VoxelFilter::GroupVoxels voxel_m_{};
  // Scratch, reused from scan to scan; indexed like ordered_ (the points grouped by ring), each
  // ring's entries written only by the thread that extracts it.
  std::vector<preprocess::LabelledPoint> ordered_;
  std::vector<std::uint32_t> ring_begin_;
  std::vector<float> curvature_;
  std::vector<std::uint8_t> candidate_;
  std::vector<std::uint8_t> picked_;
  std::vector<std::int8_t> kind_;  // A-LOAM cloudLabel: 2 sharp, 1 less sharp, -1 flat, 0 other
  static constexpr std::size_t kMaxRings = 256;  // a ring is one byte
  std::array<std::vector<std::uint32_t>, 2> ring_slot_;  // grouping by ring, per half: counts, then cursors
  std::size_t split_ = 0;                    // rings [0, split_) here, the rest on the helper
  RingScratch here_, helper_scratch_;
  FeatureSet helper_part_;  // the helper's rings, appended to the caller's
};

}  // namespace saloam::features
