#include "daemon/app/scan_labeller.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/labeller/label_source_factory.hpp"
#include "core/semantic/precomputed_labels.hpp"

namespace saloam::app {
namespace {

class NoLabels final : public ScanLabeller {
 public:
  LabelSource label(const Scan&, std::vector<std::uint32_t>& words, preprocess::LabelKind& kind) override {
    words.clear();
    kind = preprocess::LabelKind::kNone;
    return LabelSource::kNone;
  }
  LabelSource source() const override { return LabelSource::kNone; }
};

/// `source`'s labels of `scan` into `words`: swapped through `scratch` (no copy, no allocation
/// once the buffers coming back from the pipeline have grown to the scan size).
void label_into(semantic::LabelSource& source, semantic::ScanLabels& scratch, const Scan& scan,
                std::vector<std::uint32_t>& words, preprocess::LabelKind& kind) {
  scratch.words.swap(words);
  source.label(scan, scratch);
  scratch.words.swap(words);
  kind = scratch.carries_motion ? preprocess::LabelKind::kWithMotion : preprocess::LabelKind::kWithoutMotion;
}

/// The label sidecar of a simulated capture. Its records follow the capture scan by scan, so it
/// has no warm-up.
class SidecarFile final : public ScanLabeller {
 public:
  explicit SidecarFile(std::unique_ptr<semantic::SidecarLabels> source) : source_(std::move(source)) {}
  LabelSource label(const Scan& scan, std::vector<std::uint32_t>& words, preprocess::LabelKind& kind) override {
    label_into(*source_, labels_, scan, words, kind);
    return LabelSource::kSidecar;
  }
  LabelSource source() const override { return LabelSource::kSidecar; }

 private:
  std::unique_ptr<semantic::SidecarLabels> source_;
  semantic::ScanLabels labels_;
};

/// The rule-based labeller, which labels the parts of a scan that have arrived while the rest
/// still does.
class RuleLabels final : public ScanLabeller {
 public:
  explicit RuleLabels(const settings::DaemonConfig& config) : rules_(settings::make_rule_labeller(config.labels)) {}
  LabelSource label(const Scan& scan, std::vector<std::uint32_t>& words, preprocess::LabelKind& kind) override {
    label_into(*rules_, labels_, scan, words, kind);
    return LabelSource::kRules;
  }
  void label_arrived(const Scan& arrived) override { rules_->label_arrived(arrived); }
  std::vector<std::uint32_t> arrived_wanted_at_cdeg() const override { return rules_->sectors().ready_at_cdeg(); }
  LabelSource source() const override { return LabelSource::kRules; }
  void warm_up(const Scan& scan, std::vector<std::uint32_t>& words, preprocess::LabelKind& kind) override {
    label(scan, words, kind);
  }

 private:
  std::unique_ptr<labeller::RuleBasedSource> rules_;
  semantic::ScanLabels labels_;
};

std::unique_ptr<ScanLabeller> make_sidecar(const settings::DaemonConfig& config) {
  const std::filesystem::path path = settings::resolve(config, config.labels.sidecar);
  std::unique_ptr<semantic::SidecarLabels> sidecar;
  try {
    sidecar = std::make_unique<semantic::SidecarLabels>(path);
  } catch (const std::exception& e) {
    throw config::ConfigError(std::string("labels.sidecar: ") + e.what());
  }
  // Records are the scans of the capture as cut then: another cut would mismatch every scan.
  const std::int32_t cut = sidecar->header().cut_azimuth_cdeg;
  if (cut != static_cast<std::int32_t>(config.assembler.cut_azimuth_cdeg)) {
    throw config::ConfigError(fmt::format("labels.sidecar: '{}' labels scans cut at {} cdeg but assembler.cut_azimuth_cdeg "
                                          "is {}",
                                          path.string(), cut, config.assembler.cut_azimuth_cdeg));
  }
  return std::make_unique<SidecarFile>(std::move(sidecar));
}

}  // namespace

Scan warm_up_scan(const velodyne::Calibration& calibration) {
  constexpr int kFirings = 2250;
  constexpr double kSensorHeightM = 1.73;
  constexpr double kWallRangeM = 30.0;
  Scan scan;
  scan.points.reserve(static_cast<std::size_t>(kFirings) * calibration.lasers.size());
  for (int k = 0; k < kFirings; ++k) {
    const double azimuth_rad = 2.0 * M_PI * k / kFirings;
    for (std::size_t laser = 0; laser < calibration.lasers.size(); ++laser) {
      const double elevation_rad = calibration.lasers[laser].vert_correction_rad;
      // The ground where the beam reaches it within the wall, else the wall.
      const double ground_m = elevation_rad < 0.0 ? kSensorHeightM / std::tan(-elevation_rad) : kWallRangeM + 1.0;
      const double horizontal_m = std::min(ground_m, kWallRangeM);
      const double z_m = horizontal_m < kWallRangeM ? -kSensorHeightM : kWallRangeM * std::tan(elevation_rad);
      LidarPoint p;
      p.x_m = static_cast<float>(horizontal_m * std::cos(azimuth_rad));
      p.y_m = static_cast<float>(horizontal_m * std::sin(azimuth_rad));
      p.z_m = static_cast<float>(z_m);
      p.range_m = static_cast<float>(std::hypot(horizontal_m, z_m));
      p.intensity = 40.0F;
      p.time_offset_ns = static_cast<std::uint32_t>(k) * 44'000U;  // 99 ms a revolution
      p.azimuth_cdeg = static_cast<std::uint16_t>(36000 * k / kFirings);
      p.laser_id = static_cast<std::uint8_t>(laser);
      p.ring = laser < calibration.ring.size() ? calibration.ring[laser] : static_cast<std::uint8_t>(laser);
      scan.points.push_back(p);
    }
  }
  scan.duration_ns = (kFirings - 1) * 44'000U;
  return scan;
}

std::unique_ptr<ScanLabeller> make_scan_labeller(const settings::DaemonConfig& config) {
  switch (config.labels.kind) {
    case settings::LabelKind::kNone:
      return std::make_unique<NoLabels>();
    case settings::LabelKind::kRules:
      return std::make_unique<RuleLabels>(config);
    case settings::LabelKind::kSidecar:
      return make_sidecar(config);
  }
  throw config::ConfigError("labels.source: unknown source");
}

}  // namespace saloam::app
