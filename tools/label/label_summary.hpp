#pragma once
// What saloam-label prints after a run: points, per-class counts, labeller time per scan and,
// when ground truth was given, the mean scores over the scans (Patchwork++ averages per scan).

#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "core/labeller/labeller.hpp"
#include "core/semantic/label_metrics.hpp"

namespace saloam::label_tool {

class LabelSummary {
 public:
  LabelSummary(bool per_scan, bool confusion) : per_scan_(per_scan), confusion_(confusion) {}
  /// One labelled scan; `truth` may be empty (no ground truth).
  void add(const std::string& name, std::span<const semantic::LabelWord> labels, const labeller::LabellerTimings& timings,
           std::span<const semantic::LabelWord> truth);
  void print() const;
  std::size_t scans() const { return times_ms_.size(); }

 private:
  bool per_scan_;
  bool confusion_;
  std::map<std::uint16_t, std::map<std::uint16_t, std::size_t>> confusion_counts_;  ///< truth -> predicted (--confusion)
  std::array<semantic::ClassOverlap, semantic::kGroundKindCount> ground_kinds_{};  ///< pooled over scans
  std::map<std::uint16_t, std::size_t> counts_;
  std::size_t points_ = 0;
  std::vector<double> times_ms_;
  labeller::LabellerTimings stage_sums_ms_;  ///< summed over scans, for the per-stage means
  int scored_ = 0;
  double precision_ = 0, recall_ = 0, f1_ = 0, miou_ = 0;
  std::array<double, semantic::kScoredClassCount> iou_{};
  std::array<int, semantic::kScoredClassCount> iou_scans_{};
  int miou_scans_ = 0;
};

/// "ground P 98.76 R 99.58 F1 99.17 | building 59.3 ... | mIoU 52.9"
std::string format_score(const semantic::LabelScore& score);

}  // namespace saloam::label_tool
