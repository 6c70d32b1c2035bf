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
#include "drivers/velodyne/calibration.hpp"

namespace saloam::app {

class ScanLabeller {
 public:
  virtual ~ScanLabeller() = default;
  /// Fills `words` (one per point, reusing its storage) and `kind`; returns the source used.
  /// Throws std::runtime_error naming the scan when labels cannot be had (the scan then goes
  /// on unlabelled).
  virtual LabelSource label(const Scan& scan, std::vector<std::uint32_t>& words, preprocess::LabelKind& kind) = 0;
  virtual LabelSource source() const = 0;
  /// A scan still arriving: `arrived` holds its first points. A labeller that labels in parts
  /// labels those that have arrived; label() of the same scan then does the rest, with the
  /// same labels as without this call.
  virtual void label_arrived(const Scan& arrived) { (void)arrived; }
  /// Azimuths past a scan's first firing (0.01 deg, increasing) at which label_arrived() has
  /// work: where the decoder hands over the points so far. Empty: never.
  virtual std::vector<std::uint32_t> arrived_wanted_at_cdeg() const { return {}; }
  /// Before the first scan: a labeller that keeps per-point buffers labels `scan` (as large as
  /// the sensor's largest, warm_up_scan()) into `words` and `kind`, so that the first real
  /// scans do not pay for growing and first touching those buffers (the pipeline then warms
  /// up on the labelled scan). Sources whose labels follow the capture (the sidecar) and no
  /// labels leave `words` empty.
  virtual void warm_up(const Scan& scan, std::vector<std::uint32_t>& words, preprocess::LabelKind& kind) {
    (void)scan;
    words.clear();
    kind = preprocess::LabelKind::kNone;
  }
};

/// A scan with a return from every laser at every firing of a revolution at 10 Hz (2 250
/// firings: the HDL-64E fires about 2 083 times), over a flat ground 1.73 m below the sensor
/// and a wall 30 m around it. Lasers and rings as in `calibration`.
Scan warm_up_scan(const velodyne::Calibration& calibration);

/// Throws config::ConfigError naming labels.source / labels.sidecar when it cannot be built.
std::unique_ptr<ScanLabeller> make_scan_labeller(const settings::DaemonConfig& config);

}  // namespace saloam::app
