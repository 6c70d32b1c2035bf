#pragma once
// The label source chosen in config: the rule-based labeller, SemanticKITTI .label files, or a
// label sidecar. One interface (semantic::LabelSource) for the pipeline.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string_view>

#include "core/labeller/labeller.hpp"
#include "core/semantic/label_source.hpp"

namespace saloam::labeller {

/// Runs the rule-based labeller; its labels carry no motion.
class RuleBasedSource final : public semantic::LabelSource {
 public:
  explicit RuleBasedSource(const LabellerConfig& config = {}) : labeller_(config) {}
  void label(const Scan& scan, semantic::ScanLabels& out) override;
  std::string_view name() const override { return "rule-based"; }
  const RuleBasedLabeller& labeller() const { return labeller_; }

 private:
  RuleBasedLabeller labeller_;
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
