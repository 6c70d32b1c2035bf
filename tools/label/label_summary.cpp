#include "tools/label/label_summary.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace saloam::label_tool {

std::string format_score(const semantic::LabelScore& s) {
  std::string out = fmt::format("ground P {:.2f} R {:.2f} F1 {:.2f} |", s.ground.precision_pct(), s.ground.recall_pct(),
                                s.ground.f1_pct());
  for (std::size_t c = 0; c < semantic::kScoredClassCount; ++c) {
    out += fmt::format(" {} {:.1f}", semantic::to_string(static_cast<semantic::ScoredClass>(c)), s.classes[c].iou_pct());
  }
  return out + fmt::format(" | mIoU {:.1f}", s.mean_iou_pct());
}

void LabelSummary::add(const std::string& name, std::span<const semantic::LabelWord> labels, const labeller::LabellerTimings& timings,
                       std::span<const semantic::LabelWord> truth) {
  const double labeller_ms = timings.total_ms();
  times_ms_.push_back(labeller_ms);
  stage_sums_ms_.group_ms += timings.group_ms;
  stage_sums_ms_.range_image_ms += timings.range_image_ms;
  stage_sums_ms_.ground_ms += timings.ground_ms;
  stage_sums_ms_.segments_ms += timings.segments_ms;
  stage_sums_ms_.classify_ms += timings.classify_ms;
  points_ += labels.size();
  for (auto w : labels) ++counts_[semantic::semantic_id(w)];
  if (truth.empty()) {
    if (per_scan_) fmt::print("{}: {} points, {:.2f} ms\n", name, labels.size(), labeller_ms);
    return;
  }
  const semantic::LabelScore s = semantic::score_labels(truth, labels);
  if (confusion_) {
    for (std::size_t i = 0; i < truth.size(); ++i) {
      ++confusion_counts_[semantic::semantic_id(truth[i])][semantic::semantic_id(labels[i])];
    }
  }
  for (std::size_t k = 0; k < semantic::kGroundKindCount; ++k) {
    ground_kinds_[k].intersection += s.ground_kinds[k].intersection;
    ground_kinds_[k].union_count += s.ground_kinds[k].union_count;
  }
  if (per_scan_) fmt::print("{}: {}, {:.2f} ms\n", name, format_score(s), labeller_ms);
  precision_ += s.ground.precision_pct();
  recall_ += s.ground.recall_pct();
  f1_ += s.ground.f1_pct();
  for (std::size_t c = 0; c < semantic::kScoredClassCount; ++c) {
    const double iou = s.classes[c].iou_pct();
    if (std::isnan(iou)) continue;
    iou_[c] += iou;
    ++iou_scans_[c];
  }
  if (!std::isnan(s.mean_iou_pct())) {
    miou_ += s.mean_iou_pct();
    ++miou_scans_;
  }
  ++scored_;
}

void LabelSummary::print() const {
  fmt::print("scans {}, points {}\n", times_ms_.size(), points_);
  for (const auto& [id, n] : counts_) {
    fmt::print("  {:>3} {:<20} {:>9} {:6.2f} %\n", id, semantic::class_name(id), n,
               100.0 * static_cast<double>(n) / static_cast<double>(std::max<std::size_t>(points_, 1)));
  }
  if (!times_ms_.empty()) {
    const double mean = std::accumulate(times_ms_.begin(), times_ms_.end(), 0.0) / static_cast<double>(times_ms_.size());
    fmt::print("labeller: {:.2f} ms/scan mean, {:.2f} min, {:.2f} max (wall clock)\n", mean,
               *std::min_element(times_ms_.begin(), times_ms_.end()), *std::max_element(times_ms_.begin(), times_ms_.end()));
    const double scans = static_cast<double>(times_ms_.size());
    fmt::print("  per stage, mean ms: grouping by ring {:.2f}, range image {:.2f}, ground {:.2f}, segments {:.2f}, "
               "label words {:.2f}\n",
               stage_sums_ms_.group_ms / scans, stage_sums_ms_.range_image_ms / scans, stage_sums_ms_.ground_ms / scans,
               stage_sums_ms_.segments_ms / scans, stage_sums_ms_.classify_ms / scans);
  }
  if (scored_ == 0) return;
  const double n = scored_;
  fmt::print("mean over {} scans: ground P {:.2f} R {:.2f} F1 {:.2f} |", scored_, precision_ / n, recall_ / n, f1_ / n);
  for (std::size_t c = 0; c < semantic::kScoredClassCount; ++c) {
    fmt::print(" {} {:.1f}", semantic::to_string(static_cast<semantic::ScoredClass>(c)),
               iou_scans_[c] ? iou_[c] / iou_scans_[c] : std::nan(""));
  }
  fmt::print(" | mIoU {:.1f}\n", miou_scans_ ? miou_ / miou_scans_ : std::nan(""));
  fmt::print("ground kinds, IoU over all scored points:");
  for (std::size_t k = 0; k < semantic::kGroundKindCount; ++k) {
    fmt::print(" {} {:.1f}", semantic::to_string(static_cast<semantic::GroundKind>(k)), ground_kinds_[k].iou_pct());
  }
  fmt::print(" (road: truth road + parking + lane-marking)\n");
  if (!confusion_) return;
  fmt::print("confusion: truth class (points): predicted classes with at least 1 % of them\n");
  for (const auto& [truth, row] : confusion_counts_) {
    std::size_t total = 0;
    for (const auto& [predicted, count] : row) total += count;
    fmt::print("  {:<20} {:>9}:", semantic::class_name(truth), total);
    for (const auto& [predicted, count] : row) {
      if (100 * count < total) continue;
      fmt::print(" {} {:.0f}%", semantic::class_name(predicted), 100.0 * static_cast<double>(count) / static_cast<double>(total));
    }
    fmt::print("\n");
  }
}

}  // namespace saloam::label_tool
