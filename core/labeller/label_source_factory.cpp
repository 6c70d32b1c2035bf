#include "core/labeller/label_source_factory.hpp"

#include <string>

#include "core/semantic/precomputed_labels.hpp"

namespace saloam::labeller {

void RuleBasedSource::label(const Scan& scan, semantic::ScanLabels& out) {
  if (arriving_ != scan.sequence) sectors_.start();
  arriving_.reset();
  sectors_.finish(scan, out.words);
  out.carries_motion = false;
}

void RuleBasedSource::label_arrived(const Scan& arrived) {
  if (arrived.points.empty()) return;
  if (arriving_ != arrived.sequence) {
    sectors_.start();
    arriving_ = arrived.sequence;
  }
  try {
    sectors_.label_arrived(arrived, arrived.points.size());
  } catch (...) {
    arriving_.reset();  // label() starts the scan again
    throw;
  }
}

std::string_view to_string(LabelSourceKind kind) {
  switch (kind) {
    case LabelSourceKind::kRuleBased: return "rule-based";
    case LabelSourceKind::kKittiLabelFiles: return "kitti-label-files";
    case LabelSourceKind::kSidecar: return "sidecar";
  }
  return "invalid";
}

std::optional<LabelSourceKind> parse_label_source_kind(std::string_view text) {
  for (auto kind : {LabelSourceKind::kRuleBased, LabelSourceKind::kKittiLabelFiles, LabelSourceKind::kSidecar}) {
    if (text == to_string(kind)) return kind;
  }
  return std::nullopt;
}

std::unique_ptr<semantic::LabelSource> make_label_source(const LabelSourceConfig& config) {
  switch (config.kind) {
    case LabelSourceKind::kRuleBased:
      return std::make_unique<RuleBasedSource>(config.labeller);
    case LabelSourceKind::kKittiLabelFiles:
      if (!std::filesystem::is_directory(config.path / "labels")) {
        throw semantic::LabelSourceError("label source kitti-label-files: '" + (config.path / "labels").string() +
                                         "' is not a directory");
      }
      return std::make_unique<semantic::KittiLabelFiles>(config.path, config.kitti_index_offset);
    case LabelSourceKind::kSidecar:
      try {
        return std::make_unique<semantic::SidecarLabels>(config.path);
      } catch (const semantic::LabelSidecarError& e) {
        throw semantic::LabelSourceError(std::string("label source sidecar: ") + e.what());
      }
  }
  throw semantic::LabelSourceError("label source: unknown kind");
}

}  // namespace saloam::labeller
