#include <fmt/core.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>

#include "core/kitti/kitti_scan.hpp"
#include "core/labeller/sector_labelling.hpp"
#include "core/semantic/precomputed_labels.hpp"
#include "drivers/source/pcap_source.hpp"
#include "drivers/velodyne/calibration.hpp"
#include "drivers/velodyne/decoder.hpp"
#include "drivers/velodyne/scan_assembler.hpp"
#include "tools/label/label_modes.hpp"
#include "tools/label/label_summary.hpp"

namespace saloam::label_tool {

namespace fs = std::filesystem;

int run_pcap(const PcapOptions& o, const labeller::LabellerConfig& config) {
  // One file per scan: --out is always a folder here, made if it is missing.
  if (fs::exists(o.out) && !fs::is_directory(o.out)) {
    throw std::runtime_error(fmt::format("--out '{}' is not a directory (a capture gives one .label file per scan)", o.out));
  }
  fs::create_directories(o.out);
  const velodyne::Model model = velodyne::parse_model(o.model);
  const velodyne::ReturnMode mode = velodyne::parse_return_mode(o.return_mode);
  const velodyne::Calibration calibration = velodyne::load_calibration(o.calibration);
  velodyne::Decoder decoder(model, mode, calibration);
  velodyne::PacketCounters counters;
  source::PcapSourceConfig source_config;
  source_config.path = o.pcap;
  source_config.destination_port = o.port;
  source::PcapSource source(source_config, counters);
  std::unique_ptr<semantic::SidecarLabels> truth_source;
  if (!o.truth_sidecar.empty()) truth_source = std::make_unique<semantic::SidecarLabels>(o.truth_sidecar);

  labeller::SectorLabelling labeller(config, labeller::SectorConfig{labeller::parse_core_ends_deg(o.parts_deg),
                                                                     o.part_margin_deg});
  LabelSummary summary(o.per_scan, o.confusion);
  std::vector<semantic::LabelWord> labels;
  semantic::ScanLabels truth;
  velodyne::ScanAssemblerConfig assembler_config;
  assembler_config.cut_azimuth_cdeg = o.cut_azimuth_cdeg;
  velodyne::ScanAssembler assembler(assembler_config, [&](Scan&& scan) {
    labeller.label(scan, labels);
    char name[32];
    std::snprintf(name, sizeof(name), "%06llu.label", static_cast<unsigned long long>(scan.sequence));
    kitti::write_label_file(fs::path(o.out) / name, labels);
    truth.words.clear();
    if (truth_source) truth_source->label(scan, truth);
    summary.add(fmt::format("scan {}", scan.sequence), labels, labeller.timings(), truth.words);
  });

  velodyne::RawPacket packet;
  auto decoded = std::make_unique<velodyne::DecodedPacket>();
  while (source.read(packet, std::chrono::milliseconds(1000)) == source::ReadResult::kPacket) {
    if (decoder.decode(packet, *decoded, counters) == velodyne::PacketStatus::kAccepted) {
      assembler.push(*decoded, counters);
    }
  }
  assembler.finish();
  fmt::print("{}: {}; {} packets decoded, {} wrong size, {} bad bank id, {} bad azimuth; {} partial scans dropped\n",
             o.pcap, source::summarize(source.stats()), counters.accepted.load(), counters.wrong_size.load(),
             counters.bad_bank_id.load(), counters.bad_azimuth.load(), assembler.partial_scans_dropped());
  if (summary.scans() == 0) {
    const std::string hint = velodyne::wrong_model_hint(counters, model, "--model");
    throw std::runtime_error(fmt::format("'{}' holds no complete scan{}", o.pcap, hint.empty() ? "" : ": " + hint));
  }
  summary.print();
  return 0;
}

}  // namespace saloam::label_tool
