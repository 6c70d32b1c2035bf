#pragma once
// The label source chosen in config: the rule-based labeller, SemanticKITTI .label files, or a
// label sidecar. One interface (semantic::LabelSource) for the pipeline.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <utility>
#include <string_view>

#include "core/labeller/labeller.hpp"
#include "core/labeller/sector_labelling.hpp"
#include "core/semantic/label_source.hpp"

namespace saloam::labeller {

/// Runs the rule-based labeller, on the whole scan or in parts (SectorLabelling); its labels
/// carry no motion.
class RuleBasedSource final : public semantic::LabelSource {
 public:
  explicit RuleBasedSource(const LabellerConfig& config = {}, SectorConfig sectors = {})
      : sectors_(config, std::move(sectors)) {}
  void label(const Scan& scan, semantic::ScanLabels& out) override;
  /// A scan still arriving: `arrived` holds its first points (and its sequence). Labels the
  /// parts that lie within them; label() of the same scan then labels only the rest (the same
  /// labels as without this call).
  void label_arrived(const Scan& arrived);
  std::string_view name() const override { return "rule-based"; }
  const RuleBasedLabeller& labeller() const { return sectors_.labeller(); }
  const SectorLabelling& sectors() const { return sectors_; }

 private:
  SectorLabelling sectors_;
  std::optional<std::uint64_t> arriving_;  // sequence of the scan label_arrived() started
};

enum class LabelSourceKind : std::uint8_t {
  kRuleBased,        ///< "rule-based"
  kKittiLabelFiles,  ///< "kitti-label-files": <path>/labels/NNNNNN.label
  kSidecar,          ///< "sidecar": the label sidecar at <path>
};

std::string_view to_string(LabelSourceKind kind);
std::optional<LabelSourceKind> parse_label_source_kind(std::string_view text);

struct LabelSourceConfig {
  LabelSourceKind kind = LabelSourceKind::kRuleBased;
  std::filesystem::path path;            ///< KITTI sequence folder, or sidecar file
  std::uint64_t kitti_index_offset = 0;  ///< scan sequence of the file 000000.label
  LabellerConfig labeller;               ///< for kRuleBased
};

/// Builds the configured source; throws semantic::LabelSourceError (naming the path) if a
/// precomputed source cannot be opened.
std::unique_ptr<semantic::LabelSource> make_label_source(const LabelSourceConfig& config);

}  // namespace saloam::labeller
