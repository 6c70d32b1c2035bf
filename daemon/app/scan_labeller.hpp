#pragma once
// Labels for one scan, as configured (labels.source): none, the rule-based labeller
// (core/labeller, labels without motion), or the label sidecar of a simulated capture
// (core/semantic, ground truth with motion).

#include <cstdint>
#include <memory>
#include <vector>

#include "core/pipeline/pipeline.hpp"
#include "core/pose/pose_estimate.hpp"
#include "core/scan/scan.hpp"
#include "daemon/settings/daemon_config.hpp"

namespace saloam::app {

class ScanLabeller {
 public:
  virtual ~ScanLabeller() = default;
  /// Fills `words` (one per point, reusing its storage) and `kind`; returns the source used.
  /// Throws std::runtime_error naming the scan when labels cannot be had (the scan then goes
  /// on unlabelled).
  virtual LabelSource label(const Scan& scan, std::vector<std::uint32_t>& words, preprocess::LabelKind& kind) = 0;
  virtual LabelSource source() const = 0;
};

/// Throws config::ConfigError naming labels.source / labels.sidecar when it cannot be built.
std::unique_ptr<ScanLabeller> make_scan_labeller(const settings::DaemonConfig& config);

}  // namespace saloam::app
