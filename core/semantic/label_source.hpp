#pragma once
// Where per-point labels come from: one interface for precomputed files (SemanticKITTI .label,
// the label sidecar of simulated captures) and the rule-based labeller, chosen in config.

#include <stdexcept>
#include <string_view>
#include <vector>

#include "core/scan/scan.hpp"
#include "core/semantic/semantic_class.hpp"

namespace saloam::semantic {

/// Raised when a source cannot label a scan (missing file, count mismatch, truncation);
/// the message names the scan and the file.
class LabelSourceError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Labels of one scan, one word per point in the scan's point order.
struct ScanLabels {
  std::vector<LabelWord> words;
  /// True when moving objects carry the moving ids 252-259 (ground truth does); false for a
  /// labeller that says "car" whether or not the car moves.
  bool carries_motion = false;
};

class LabelSource {
 public:
  virtual ~LabelSource() = default;
  /// Fills `out` (reusing its storage) with the labels of `scan`; throws LabelSourceError.
  virtual void label(const Scan& scan, ScanLabels& out) = 0;
  /// Short name for logs and summaries ("kitti-label-files", "sidecar", "rule-based").
  virtual std::string_view name() const = 0;
};

}  // namespace saloam::semantic
