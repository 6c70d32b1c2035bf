#pragma once
// What filter 1 dropped from one scan, and why.

#include <cstdint>

namespace saloam::preprocess {

struct FilterCounters {
  std::uint32_t input = 0;             ///< points of the scan
  std::uint32_t kept = 0;              ///< points handed to feature extraction
  std::uint32_t non_finite = 0;        ///< NaN or inf coordinate
  std::uint32_t duplicate_return = 0;  ///< dual-return copy, or the second return of a firing
  std::uint32_t too_close = 0;         ///< range < FilterConfig::min_range_m (ego vehicle)
  std::uint32_t too_far = 0;           ///< range > FilterConfig::max_range_m
  std::uint32_t outlier = 0;           ///< SemanticKITTI outlier (1)
  std::uint32_t unlabeled = 0;         ///< unlabeled (0), when configured to drop them
  std::uint32_t unknown_label = 0;     ///< an id not in semantic-kitti.yaml
  std::uint32_t moving = 0;            ///< moving-* ids (labels that carry motion)
  std::uint32_t tiny_movable_cluster = 0;  ///< movable points in clusters below the minimum size
  std::uint32_t movable_clusters = 0;      ///< movable clusters kept (labels without motion)
  std::uint32_t movable_undecided = 0;     ///< points in those clusters (marked kMovableUndecided)

  bool operator==(const FilterCounters&) const = default;
  /// Adds another part's counts (filter 1 in halves).
  FilterCounters& operator+=(const FilterCounters& o) {
    input += o.input;
    kept += o.kept;
    non_finite += o.non_finite;
    duplicate_return += o.duplicate_return;
    too_close += o.too_close;
    too_far += o.too_far;
    outlier += o.outlier;
    unlabeled += o.unlabeled;
    unknown_label += o.unknown_label;
    moving += o.moving;
    tiny_movable_cluster += o.tiny_movable_cluster;
    movable_clusters += o.movable_clusters;
    movable_undecided += o.movable_undecided;
    return *this;
  }
};

}  // namespace saloam::preprocess
