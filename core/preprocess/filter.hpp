#pragma once
// Filter 1 (METHOD.md section 1): drops outliers, moving objects, non-finite and too-close
// points before feature extraction, and marks movable points whose labels say nothing about
// motion so that mapping can decide on them.

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "core/parallel/helper_thread.hpp"
#include "core/preprocess/euclidean_clusters.hpp"
#include "core/preprocess/filter_counters.hpp"
#include "core/preprocess/labelled_point.hpp"
#include "core/scan/scan.hpp"

namespace saloam::preprocess {

struct FilterConfig {
  bool drop_unlabeled = true;       ///< drop SemanticKITTI unlabeled (0) points [ours]
  float min_range_m = 5.0F;         ///< closer points are the ego vehicle (A-LOAM on the HDL-64E), m
  float max_range_m = 120.0F;       ///< farther points are dropped (HDL-64E: 120 m), m
  bool keep_second_returns = false; ///< dual mode: also keep last returns (they break ring order)
  /// Labels without motion: movable points closer than this are one cluster, m.
  float movable_cluster_tolerance_m = 0.5F;
  /// Labels without motion: movable clusters with fewer points are noise and dropped.
  std::uint32_t min_movable_cluster_points = 15;
};

/// What the labels of a scan can say (a label source tells which kind it produces).
enum class LabelKind : std::uint8_t {
  kNone,           ///< no labels (geometric mode): only the geometric gates apply
  kWithMotion,     ///< SemanticKITTI ground truth: moving-* ids mark moving objects
  kWithoutMotion,  ///< a labeller that only says "car": movable points are clustered and marked
};

enum class FilterResult : std::uint8_t {
  kOk,
  kLabelMismatch,  ///< label count != point count: nothing kept
};

class Filter {
 public:
  /// With a `helper`, each scan's gates run in two halves, one on it (the same result).
  explicit Filter(FilterConfig config = {}, parallel::HelperThread* helper = nullptr);
  const FilterConfig& config() const { return config_; }

  /// Keeps the usable points of `scan` in `out` (scan order), with labels when `kind` is not
  /// kNone (then `labels` holds one SemanticKITTI word per scan point). Reuses `out`'s memory.
  FilterResult run(const Scan& scan, std::span<const std::uint32_t> labels, LabelKind kind,
                   std::vector<LabelledPoint>& out, FilterCounters& counters);

 private:
  /// Appends the points [begin, end) of `scan` that pass the gates to `out`, counting the others.
  void keep(const Scan& scan, std::span<const std::uint32_t> labels, bool labelled, std::size_t begin,
            std::size_t end, std::vector<LabelledPoint>& out, FilterCounters& counters) const;
  bool keep_geometry(const LidarPoint& p, FilterCounters& counters) const;
  bool keep_label(std::uint16_t id, FilterCounters& counters) const;
  void cluster_movable(std::vector<LabelledPoint>& points, FilterCounters& counters);

  // What to do with each SemanticKITTI id below kIdTableSize (larger ids are unknown), and its
  // group: looked up once here instead of searching the class list per point.
  enum class LabelAction : std::uint8_t { kKeep, kOutlier, kUnlabeled, kUnknown, kMoving };
  static constexpr std::size_t kIdTableSize = 260;
  struct IdEntry {
    LabelAction action = LabelAction::kUnknown;
    semantic::LabelGroup group = semantic::LabelGroup::kInvalid;
    bool movable = false;
  };
  const IdEntry& entry(std::uint16_t id) const { return ids_[id < kIdTableSize ? id : 2]; }  // 2: never a class

  FilterConfig config_;
  parallel::HelperThread* helper_;
  std::array<IdEntry, kIdTableSize> ids_{};
  EuclideanClusters clusters_;
  // Scratch, reused from scan to scan: movable points, their positions in `out`, and the
  // number (1..) each of their clusters keeps, 0 if dropped.
  std::vector<LabelledPoint> movable_points_;
  std::vector<std::uint32_t> movable_index_;
  std::vector<std::uint16_t> cluster_number_;
  // The helper's half of the kept points and its counts.
  std::vector<LabelledPoint> helper_part_;
  FilterCounters helper_counters_;
};

}  // namespace saloam::preprocess
