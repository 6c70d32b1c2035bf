#include <fmt/core.h>

#include <filesystem>
#include <stdexcept>

#include "core/kitti/kitti_scan.hpp"
#include "tools/label/label_modes.hpp"
#include "tools/label/label_summary.hpp"

namespace saloam::label_tool {

namespace fs = std::filesystem;

int run_kitti(const KittiOptions& o, const labeller::LabellerConfig& config) {
  if (!o.truths.empty() && o.truths.size() != o.bins.size()) {
    throw std::runtime_error(fmt::format("--truth: {} files for {} --bin files", o.truths.size(), o.bins.size()));
  }
  const bool to_directory = fs::is_directory(o.out);
  if (o.bins.size() > 1 && !to_directory) {
    throw std::runtime_error(fmt::format("--out '{}' must be an existing directory for {} scans", o.out, o.bins.size()));
  }
  labeller::RuleBasedLabeller labeller(config);
  LabelSummary summary(o.per_scan, o.confusion);
  std::vector<semantic::LabelWord> labels;
  for (std::size_t k = 0; k < o.bins.size(); ++k) {
    const fs::path bin = o.bins[k];
    const auto points = kitti::read_velodyne_bin(bin);
    labeller.label(kitti::to_scan(points, k), labels);
    const fs::path out = to_directory ? fs::path(o.out) / bin.filename().replace_extension(".label") : fs::path(o.out);
    kitti::write_label_file(out, labels);
    std::vector<semantic::LabelWord> truth;
    if (!o.truths.empty()) truth = kitti::read_label_file(o.truths[k], points.size());
    summary.add(bin.filename().string(), labels, labeller.timings(), truth);
  }
  summary.print();
  return 0;
}

}  // namespace saloam::label_tool
