// saloam-label: the rule-based labeller offline. KITTI scans (--bin) or a Velodyne pcap
// decoded with the driver (--pcap): one SemanticKITTI .label per scan, a summary (points,
// per-class counts, ms per scan) and, with ground truth (--truth / --truth-sidecar), the scores:
// ground precision / recall / F1 under the Patchwork++ protocol and class IoUs.

#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include <exception>
#include <stdexcept>
#include <string>

#include "core/labeller/sector_labelling.hpp"
#include "core/parallel/helper_thread.hpp"
#include "tools/cli/number_checks.hpp"
#include "tools/label/label_modes.hpp"

int main(int argc, char** argv) {
  using namespace saloam;
  CLI::App app{
      "saloam-label: the rule-based labeller (no neural network), offline.\n"
      "  saloam-label --bin FILE.bin --out FILE.label [--truth FILE.label]\n"
      "  saloam-label --pcap FILE --model M --calib C --out DIR [--truth-sidecar FILE.labels]"};
  label_tool::KittiOptions kitti;
  label_tool::PcapOptions pcap;
  std::string out;
  bool per_scan = false;
  float sensor_height_m = 0.0F;
  auto* bin = app.add_option("--bin", kitti.bins, "KITTI velodyne .bin scan(s); rings from KITTI's point order")
                  ->check(CLI::ExistingFile);
  auto* pcap_opt = app.add_option("--pcap", pcap.pcap, "Velodyne capture (.pcap/.pcapng), decoded scan by scan")
                       ->check(CLI::ExistingFile)
                       ->excludes(bin);
  app.add_option("--out", out, "output: .label file (one KITTI scan), existing directory (KITTI scans), or directory, made if missing (--pcap)")->required();
  app.add_option("--truth", kitti.truths, "SemanticKITTI ground truth, one .label per --bin")
      ->check(CLI::ExistingFile)
      ->needs(bin);
  app.add_option("--model", pcap.model, "sensor: hdl64e-s2, hdl64e-s2.1, hdl64e-s3, hdl32e, vlp16")->needs(pcap_opt);
  app.add_option("--calib", pcap.calibration, "calibration: ROS YAML or Velodyne db.xml")
      ->check(CLI::ExistingFile)
      ->needs(pcap_opt);
  app.add_option("--return-mode", pcap.return_mode, "strongest, last or dual (default strongest)")->needs(pcap_opt);
  app.add_option("--port", pcap.port, "UDP destination port of the data packets (default 2368)")->needs(pcap_opt);
  app.add_option("--cut-azimuth", pcap.cut_azimuth_cdeg, "scan cut azimuth, 0.01 deg (default 18000, behind)")
      ->check(CLI::Range(0, 35999))
      ->needs(pcap_opt);
  app.add_option("--truth-sidecar", pcap.truth_sidecar, "label sidecar of the capture, to score against")
      ->check(CLI::ExistingFile)
      ->needs(pcap_opt);
  app.add_option("--parts", pcap.parts_deg,
                 "label each scan in parts as saloamd does (labels.parts_deg), e.g. \"150 310\": where each part "
                 "ends, degrees from the scan's first firing (default: the whole scan at once)")
      ->check(CLI::Validator(
          [](std::string& text) {
            try {
              labeller::parse_core_ends_deg(text);
            } catch (const std::invalid_argument& e) {
              return std::string(e.what());
            }
            return std::string();
          },
          "DEG_LIST"))
      ->needs(pcap_opt);
  app.add_option("--part-margin", pcap.part_margin_deg, "with --parts: context either side of a part, degrees")
      ->check(CLI::Range(0.0F, 90.0F))
      ->capture_default_str()
      ->needs(pcap_opt);
  app.add_option("--sensor-height", sensor_height_m, "LiDAR height above the road, m (default 1.723, KITTI)")
      ->check(saloam::cli::positive_number());
  app.add_flag("--per-scan", per_scan, "print one line per scan");
  bool confusion = false;
  app.add_flag("--confusion", confusion, "with ground truth: print which classes each true class was given");
  CLI11_PARSE(app, argc, argv);

  // One thread reads and labels, so the labeller's helper has the other CPU to itself: let it
  // wake there, not on this thread's CPU, where its halves would wait for this thread and run
  // in series; and let it poll through the gaps between forks. As saloamd does in real time.
  parallel::set_other_cpus_idle(true);
  labeller::LabellerConfig config;
  if (sensor_height_m > 0.0F) config.ground.sensor_height_m = sensor_height_m;
  try {
    if (!pcap.pcap.empty()) {
      if (pcap.model.empty() || pcap.calibration.empty()) throw std::runtime_error("--pcap needs --model and --calib");
      pcap.out = out;
      pcap.per_scan = per_scan;
      pcap.confusion = confusion;
      return label_tool::run_pcap(pcap, config);
    }
    if (kitti.bins.empty()) throw std::runtime_error("give --bin FILE... or --pcap FILE (see --help)");
    kitti.out = out;
    kitti.per_scan = per_scan;
    kitti.confusion = confusion;
    return label_tool::run_kitti(kitti, config);
  } catch (const std::exception& e) {
    fmt::print(stderr, "saloam-label: {}\n", e.what());
    return 1;
  }
}
