// saloam-run: the whole pipeline offline, as fast as it goes, on a KITTI sequence or a Velodyne
// capture; writes the trajectories, per-scan timings, the map, and prints a summary.

#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include <unistd.h>
#ifndef SALOAM_JEMALLOC
#include <malloc.h>  // mallopt
#endif

#include <fmt/format.h>

#include "core/labeller/label_source_factory.hpp"
#include "core/map/map_export.hpp"
#include "core/parallel/helper_thread.hpp"
#include "core/trajectory/kitti_io.hpp"
#include "daemon/settings/daemon_config.hpp"
#include "tools/run/run_report.hpp"
#include "tools/run/scan_sources.hpp"

namespace {

namespace run = saloam::run;
namespace pipeline = saloam::pipeline;

struct Options {
  std::string kitti;
  std::string config;  ///< a saloamd config: its method and labeller settings
  std::string pcap;
  std::string calib;
  std::string model;
  std::string return_mode = "strongest";
  std::string labels;
  std::string truth;
  std::string mode;  ///< empty: the config's (semantic by default)
  std::string pipeline_mode = "lockstep";
  std::string out;
  std::string kitti_calib;
  std::string map_format = "both";
  std::string deskew = "auto";
  std::string stage_threads = "auto";
  std::string label_parts = "config";
  std::size_t first = 0;
  std::size_t count = 0;
  bool no_mapping = false;
  bool no_dynamic_filter = false;
  bool movable_features = false;
  bool quiet = false;
};

class Progress {
 public:
  Progress(bool enabled, std::size_t expected) : enabled_(enabled), expected_(expected), tty_(isatty(2) != 0) {}
  void update(std::size_t done, double elapsed_s) {
    if (!enabled_) return;
    const bool due = tty_ ? elapsed_s - last_s_ >= 0.25 : done % 100 == 0;
    if (!due) return;
    last_s_ = elapsed_s;
    const double rate = elapsed_s > 0.0 ? static_cast<double>(done) / elapsed_s : 0.0;
    if (expected_ > 0) {
      std::fprintf(stderr, "%sscan %zu/%zu  %.1f scans/s  RSS %.0f MiB%s", tty_ ? "\r" : "", done, expected_, rate,
                   static_cast<double>(run::resident_kb()) / 1024.0, tty_ ? "   " : "\n");
    } else {
      std::fprintf(stderr, "%sscan %zu  %.1f scans/s  RSS %.0f MiB%s", tty_ ? "\r" : "", done, rate,
                   static_cast<double>(run::resident_kb()) / 1024.0, tty_ ? "   " : "\n");
    }
  }
  void done() {
    if (enabled_ && tty_) std::fprintf(stderr, "\n");
  }

 private:
  bool enabled_;
  std::size_t expected_;
  bool tty_;
  double last_s_ = -1.0;
};

// The method of --config (saloamd's defaults without one), with what the options set over it.
pipeline::PipelineConfig make_config(const Options& o, const pipeline::PipelineConfig& method, bool kitti) {
  pipeline::PipelineConfig config = method;
  if (o.mode == "semantic") {
    config.odometry.features.mode = saloam::features::FeatureMode::kSemantic;
  } else if (o.mode == "geometric") {
    config.odometry.features.mode = saloam::features::FeatureMode::kGeometric;
  } else {
    throw CLI::ValidationError("--mode", fmt::format("'{}' is not semantic or geometric", o.mode));
  }
  if (o.pipeline_mode == "lockstep") {
    config.mode = pipeline::PipelineMode::kLockstep;
  } else if (o.pipeline_mode == "realtime") {
    config.mode = pipeline::PipelineMode::kRealTime;
  } else {
    throw CLI::ValidationError("--pipeline", fmt::format("'{}' is not lockstep or realtime", o.pipeline_mode));
  }
  // KITTI scans are motion-compensated and carry no firing times: deskew off (METHOD.md 3).
  if (o.deskew == "auto") {
    config.odometry.odometry.deskew = !kitti && config.odometry.odometry.deskew;
  } else if (o.deskew == "on" || o.deskew == "off") {
    config.odometry.odometry.deskew = o.deskew == "on";
  } else {
    throw CLI::ValidationError("--deskew", fmt::format("'{}' is not auto, on or off", o.deskew));
  }
  if (o.movable_features) config.odometry.features.candidates.movable_as_features = true;
  if (o.no_mapping) config.mapping_enabled = false;
  if (o.no_dynamic_filter) config.mapping.dynamic.enabled = false;
  return config;
}

// --labels as given, or its default: KITTI ground truth in semantic mode, else none.
std::string chosen_labels(const Options& o) {
  if (!o.labels.empty()) return o.labels;
  return !o.kitti.empty() && o.mode == "semantic" ? "gt" : "none";
}

// --stage-threads: the threads of each stage (labeller, odometry, mapping), or none for the
// config's. Lockstep with the rule-based labeller keeps the reader, odometry and mapping threads
// all busy; on at most three CPUs they fill them, and a stage's helper only adds its hand-overs:
// about 10 % more CPU a scan and 8 % fewer scans a second on two cores (BENCHMARK.md ## Pipeline).
// With precomputed labels the reader idles and the helpers use what it leaves.
std::optional<std::uint32_t> stage_threads(const Options& o) {
  if (o.stage_threads == "1" || o.stage_threads == "2") return static_cast<std::uint32_t>(std::stoul(o.stage_threads));
  if (o.stage_threads == "config") return std::nullopt;
  if (o.stage_threads != "auto") {
    throw CLI::ValidationError("--stage-threads", fmt::format("'{}' is not auto, config, 1 or 2", o.stage_threads));
  }
  if (o.pipeline_mode == "lockstep" && chosen_labels(o) == "rules" && saloam::parallel::process_cpu_count() <= 3) {
    return 1U;
  }
  return std::nullopt;
}

// The rule-based labeller with --labels rules, else none (the scan sources read precomputed
// labels). In the parts saloamd labels (labels.parts_deg), so that a replay here gives its poses.
std::unique_ptr<saloam::semantic::LabelSource> make_labeller(const Options& o,
                                                             const saloam::settings::LabelsConfig& labels) {
  if (chosen_labels(o) != "rules") return nullptr;
  return saloam::settings::make_rule_labeller(labels);
}

// --label-parts: config (the config's labels.parts_deg), whole, or part ends in degrees.
std::string label_parts(const Options& o, const std::string& configured) {
  if (o.label_parts == "config") return configured;
  if (o.label_parts == "whole") return "";
  try {
    saloam::labeller::parse_core_ends_deg(o.label_parts);
  } catch (const std::invalid_argument& e) {
    throw CLI::ValidationError("--label-parts", fmt::format("'{}': {}", o.label_parts, e.what()));
  }
  return o.label_parts;
}

std::unique_ptr<run::ScanSource> make_source(const Options& o) {
  const std::string chosen = chosen_labels(o);
  if (!o.kitti.empty()) {
    run::KittiLabels labels = run::KittiLabels::kNone;
    if (chosen == "gt") {
      labels = run::KittiLabels::kGroundTruth;
    } else if (chosen != "none" && chosen != "rules") {
      throw CLI::ValidationError("--labels", fmt::format("'{}' is not gt, rules or none for --kitti", chosen));
    }
    return std::make_unique<run::KittiSequence>(o.kitti, labels, o.first, o.count);
  }
  if (o.calib.empty() || o.model.empty()) throw CLI::ValidationError("--pcap", "needs --calib and --model");
  run::PcapScansConfig config;
  if (chosen != "none" && chosen != "rules") {
    if (!std::filesystem::is_regular_file(o.labels)) {
      throw CLI::ValidationError("--labels",
                                 fmt::format("'{}' is not a label sidecar file (or rules, or none)", o.labels));
    }
    config.labels = o.labels;
  }
  // Ground truth for ghost counts: --truth, else the sidecar next to the capture if there is one.
  const std::filesystem::path beside = std::filesystem::path(o.pcap).replace_extension(".labels");
  if (!o.truth.empty()) {
    config.truth = o.truth;
  } else if (!config.labels.empty()) {
    config.truth = config.labels;
  } else if (std::filesystem::is_regular_file(beside)) {
    config.truth = beside;
  }
  config.pcap = o.pcap;
  config.calibration = o.calib;
  config.model = o.model;
  config.return_mode = o.return_mode;
  config.first = o.first;
  config.count = o.count;
  return std::make_unique<run::PcapScans>(config);
}

int run_all(const Options& given) {
  saloam::settings::DaemonConfig daemon;  // saloamd's defaults, or --config's
  if (!given.config.empty()) daemon = saloam::settings::load_config(given.config);
  Options o = given;
  if (o.mode.empty()) {
    o.mode = daemon.method.odometry.features.mode == saloam::features::FeatureMode::kSemantic ? "semantic" : "geometric";
  }
  const bool kitti = !o.kitti.empty();
  if (kitti == !o.pcap.empty()) throw CLI::ValidationError("input", "give exactly one of --kitti and --pcap");
  if (o.map_format != "pcd" && o.map_format != "ply" && o.map_format != "both" && o.map_format != "none") {
    throw CLI::ValidationError("--map-format", fmt::format("'{}' is not pcd, ply, both or none", o.map_format));
  }
  if (const std::optional<std::uint32_t> threads = stage_threads(o)) {
    daemon.labels.threads = *threads;
    daemon.method.odometry.threads = *threads;
    daemon.method.mapping.threads = *threads;
  }
  const pipeline::PipelineConfig config = make_config(o, daemon.method, kitti);
  std::unique_ptr<run::ScanSource> source = make_source(o);
  std::optional<Eigen::Isometry3d> T_cam_lidar;
  const std::filesystem::path calib_txt = !o.kitti_calib.empty() ? std::filesystem::path(o.kitti_calib)
                                          : kitti ? std::filesystem::path(o.kitti) / "calib.txt"
                                                  : std::filesystem::path();
  if (!calib_txt.empty() && std::filesystem::exists(calib_txt)) {
    T_cam_lidar = saloam::trajectory::read_kitti_calib(calib_txt);
  } else if (!o.kitti_calib.empty()) {
    throw CLI::ValidationError("--kitti-calib", o.kitti_calib + ": no such file");
  }
  const std::filesystem::path out_dir = o.out;
  std::filesystem::create_directories(out_dir);

  pipeline::Pipeline pipeline(config);
  // The rule-based labeller runs here, on the reader's thread, before each push (as saloamd's
  // labels thread does): it labels a scan while odometry works on the one before. On the
  // odometry thread (the pipeline's label source) the two ran in series: 30-31 against 38.7-38.9
  // scans/s on the default drive, the same poses.
  daemon.labels.parts_deg = label_parts(o, daemon.labels.parts_deg);
  const std::unique_ptr<saloam::semantic::LabelSource> labeller = make_labeller(o, daemon.labels);
  saloam::semantic::ScanLabels label_scratch;
  run::RunReport report;
  run::RunSummary summary;
  summary.input = source->describe();
  summary.mode = fmt::format(
      "{} features, labels {}, {} pipeline, mapping {}, dynamic filter 2 {}, deskew {}; threads: {}odometry {}, mapping {}",
      o.mode, chosen_labels(o), o.pipeline_mode, o.no_mapping ? "off" : "on", o.no_dynamic_filter ? "off" : "on",
      config.odometry.odometry.deskew ? "on" : "off",
      labeller ? fmt::format("labeller {} (parts ending at {}), ", daemon.labels.threads,
                             daemon.labels.parts_deg.empty() ? "the scan's end" : daemon.labels.parts_deg + " deg")
               : std::string(),
      config.odometry.threads,
      config.mapping.threads);
  Progress progress(!o.quiet, source->expected_scans());
  const auto start = std::chrono::steady_clock::now();
  const auto elapsed_s = [&start] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  pipeline::ScanInput input;
  pipeline::ScanResult result;
  saloam::mapping::MappingOutput mapped;
  const auto take = [&](const pipeline::ScanResult& r) {
    report.add(r);
    if (report.results() == 500) summary.rss_at_500_kb = run::resident_kb();
    progress.update(report.results(), elapsed_s());
  };
  bool have_truth = false;
  while (source->next(input)) {
    have_truth |= !input.truth_labels.empty();
    if (labeller) pipeline::label_scan(*labeller, label_scratch, input);
    pipeline.push(input);
    while (pipeline.try_pop(result)) take(result);
    while (pipeline.try_pop_mapping(mapped)) report.add(mapped);
  }
  pipeline.finish();
  while (pipeline.pop(result)) take(result);
  while (pipeline.pop_mapping(mapped)) report.add(mapped);
  summary.wall_s = elapsed_s();
  summary.reader_cpu_s = run::thread_cpu_s();
  pipeline.join();
  summary.process_cpu_s = run::process_cpu_s();
  progress.done();
  summary.rss_end_kb = run::resident_kb();
  summary.stats = pipeline.stats();
  summary.have_truth = have_truth;
  summary.input_warning = source->warning();
  if (!summary.input_warning.empty()) std::fprintf(stderr, "saloam-run: warning: %s\n", summary.input_warning.c_str());
  summary.ghost_points = pipeline.mapping().ghost_points();
  const auto points = saloam::map::collect_points(pipeline.mapping().map());
  summary.map_points = points.size();
  if (o.map_format == "pcd" || o.map_format == "both") {
    saloam::map::write_map(points, out_dir / "map.pcd", saloam::map::MapFormat::kPcd);
  }
  if (o.map_format == "ply" || o.map_format == "both") {
    saloam::map::write_map(points, out_dir / "map.ply", saloam::map::MapFormat::kPly);
  }
  if (report.results() == 0) {
    const std::string why = source->why_no_scans();
    std::fprintf(stderr, "saloam-run: error: %s gave no scans%s\n", summary.input.c_str(),
                 why.empty() ? "" : (": " + why).c_str());
    return 1;
  }
  report.write(out_dir, T_cam_lidar, summary);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
#ifndef SALOAM_JEMALLOC
  // With glibc's malloc (SALOAM_JEMALLOC=OFF), per-scan buffers (decoded scans, labels:
  // megabytes each) from mmap, always: glibc otherwise raises its mmap threshold after the
  // first free and serves them from a heap that fragments, which shows up as slow RSS growth
  // over a long run (the RSS figure is part of the summary).
  mallopt(M_MMAP_THRESHOLD, 1 << 20);
#endif
  CLI::App app{"Runs the whole S-ALOAM pipeline offline (as fast as it goes) on a KITTI sequence or a Velodyne "
               "capture, and writes the trajectories (TUM; KITTI camera frame with a calib.txt), per-scan timings "
               "(timings.csv), the map (map.pcd / map.ply) and a summary (summary.json).",
               "saloam-run"};
  Options o;
  app.add_option("--kitti", o.kitti, "KITTI / SemanticKITTI sequence folder (velodyne/, labels/, times.txt, calib.txt)")
      ->check(CLI::ExistingDirectory);
  app.add_option("--pcap", o.pcap, "Velodyne capture (.pcap / .pcapng)")->check(CLI::ExistingFile);
  app.add_option("--calib", o.calib, "with --pcap: calibration (ROS YAML or db.xml)")->check(CLI::ExistingFile);
  app.add_option("--model", o.model, "with --pcap: hdl64e-s2, hdl64e-s2.1, hdl64e-s3, hdl32e or vlp16");
  app.add_option("--return", o.return_mode, "with --pcap: strongest, last or dual")->capture_default_str();
  app.add_option("--labels", o.labels,
                 "--kitti: gt (labels/*.label), rules (the rule-based labeller) or none (default: gt in semantic "
                 "mode, else none); --pcap: a label sidecar (ground truth, carries motion), rules or none (default)");
  app.add_option("--truth", o.truth,
                 "--pcap: label sidecar used only to count ghosts in the map (default: the --labels sidecar, or "
                 "<capture>.labels if it exists)")
      ->check(CLI::ExistingFile);
  app.add_option("--config", o.config,
                 "a saloamd config (YAML): the run takes its odometry, mapping and pose sections, the pipeline's "
                 "queue capacities, labels.threads and labels' parts; the options below set theirs over it")
      ->check(CLI::ExistingFile);
  app.add_option("--mode", o.mode, "semantic (S-ALOAM) or geometric (A-LOAM features) (default: the config's, semantic)");
  app.add_option("--pipeline", o.pipeline_mode,
                 "lockstep (deterministic: each pose waits for the previous scan's mapping) or realtime")
      ->capture_default_str();
  app.add_option("--out", o.out, "output folder (created)")->required();
  app.add_option("--kitti-calib", o.kitti_calib, "calib.txt for KITTI camera-frame poses (default: SEQ_DIR/calib.txt)");
  app.add_option("--map-format", o.map_format, "pcd, ply, both or none")->capture_default_str();
  app.add_option("--deskew", o.deskew, "auto (off for KITTI, for captures the config's: on by default), on or off")->capture_default_str();
  app.add_option("--first", o.first, "skip this many scans")->capture_default_str();
  app.add_option("--count", o.count, "process at most this many scans (0 = all)")->capture_default_str();
  app.add_option("--stage-threads", o.stage_threads,
                 "threads of the labeller, odometry and mapping each: 1, 2, config (--config's, 2 without one) or auto "
                 "(1 in lockstep with rule labels on at most 3 CPUs, where the three stages fill them; else config)")
      ->capture_default_str();
  app.add_option("--label-parts", o.label_parts,
                 "with --labels rules: the parts of a scan the labeller labels (saloamd's labels.parts_deg): config "
                 "(--config's, \"150 310\" without one), whole, or where each part ends, degrees from the scan's "
                 "first firing (\"150 310\")")
      ->capture_default_str();
  app.add_flag("--no-mapping", o.no_mapping, "odometry only");
  app.add_flag("--no-dynamic-filter", o.no_dynamic_filter, "mapping without dynamic filter 2");
  app.add_flag("--movable-features", o.movable_features, "semantic mode: static movable classes give features too");
  app.add_flag("--quiet", o.quiet, "no progress line");
  CLI11_PARSE(app, argc, argv);
  try {
    return run_all(o);
  } catch (const CLI::Error& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::fflush(stdout);
    std::fprintf(stderr, "saloam-run: error: %s\n", e.what());
    return 1;
  }
}
