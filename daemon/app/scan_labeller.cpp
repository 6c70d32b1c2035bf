#include "daemon/app/scan_labeller.hpp"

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

/// A core/semantic label source; its words are swapped out (no copy, no allocation once the
/// buffers coming back from the pipeline have grown to the scan size).
class SourceLabels final : public ScanLabeller {
 public:
  SourceLabels(std::unique_ptr<semantic::LabelSource> source, LabelSource kind) : source_(std::move(source)), kind_(kind) {}
  LabelSource label(const Scan& scan, std::vector<std::uint32_t>& words, preprocess::LabelKind& kind) override {
    labels_.words.swap(words);
    source_->label(scan, labels_);
    labels_.words.swap(words);
    kind = labels_.carries_motion ? preprocess::LabelKind::kWithMotion : preprocess::LabelKind::kWithoutMotion;
    return kind_;
  }
  LabelSource source() const override { return kind_; }

 private:
  std::unique_ptr<semantic::LabelSource> source_;
  LabelSource kind_;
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
  return std::make_unique<SourceLabels>(std::move(sidecar), LabelSource::kSidecar);
}

}  // namespace

std::unique_ptr<ScanLabeller> make_scan_labeller(const settings::DaemonConfig& config) {
  switch (config.labels.kind) {
    case settings::LabelKind::kNone:
      return std::make_unique<NoLabels>();
    case settings::LabelKind::kRules:
      return std::make_unique<SourceLabels>(std::make_unique<labeller::RuleBasedSource>([&config] {
        labeller::LabellerConfig labeller;
        labeller.threads = config.labels.threads;
        return labeller;
      }()), LabelSource::kRules);
    case settings::LabelKind::kSidecar:
      return make_sidecar(config);
  }
  throw config::ConfigError("labels.source: unknown source");
}

}  // namespace saloam::app
