// saloam-eval: an estimated trajectory against a reference, with evo's APE/RPE and the KITTI
// devkit's relative error. Prints a table; optionally writes JSON with every figure and a PNG.

#include <charconv>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <optional>
#include <string>
#include <string_view>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "core/eval/evaluation.hpp"
#include "core/trajectory/kitti_io.hpp"
#include "core/trajectory/text_file.hpp"
#include "core/trajectory/tum_io.hpp"
#include "tools/cli/number_checks.hpp"
#include "tools/eval/plot.hpp"
#include "tools/eval/report.hpp"

namespace {

using saloam::trajectory::SensorFrame;
using saloam::trajectory::Trajectory;

// KITTI pose files have 12 numbers a line, TUM files 8 (after '#' comments).
std::string detect_format(const std::string& path) {
  saloam::trajectory::detail::TextFile file(path);
  std::vector<std::string_view> fields;
  if (!file.next_record(fields, true)) throw saloam::trajectory::FileError(fmt::format("{}: no poses", path));
  if (fields.size() == 12) return "kitti";
  if (fields.size() == 8) return "tum";
  throw saloam::trajectory::FileError(fmt::format(
      "{}: cannot tell the format: the first record has {} fields (KITTI poses have 12, TUM 8); give --format",
      file.where(), fields.size()));
}

// "WIDTHxHEIGHT", both within what the layout and cairo can draw; checked before any work.
saloam::eval_tool::PlotConfig parse_plot_size(const std::string& text) {
  saloam::eval_tool::PlotConfig config;
  const auto x = text.find('x');
  const auto number = [&](std::string_view part, int& out) {
    const auto [end, ec] = std::from_chars(part.data(), part.data() + part.size(), out);
    return ec == std::errc() && end == part.data() + part.size();
  };
  const std::string_view view(text);
  if (x == std::string::npos || !number(view.substr(0, x), config.width_px) ||
      !number(view.substr(x + 1), config.height_px)) {
    throw std::invalid_argument(fmt::format("--plot-size '{}' is not WIDTHxHEIGHT (e.g. 1600x800)", text));
  }
  if (config.width_px < saloam::eval_tool::kMinPlotWidthPx || config.height_px < saloam::eval_tool::kMinPlotHeightPx ||
      config.width_px > saloam::eval_tool::kMaxPlotSidePx || config.height_px > saloam::eval_tool::kMaxPlotSidePx) {
    throw std::invalid_argument(fmt::format("--plot-size {}: width and height must be {}x{} to {}x{} pixels", text,
                                            saloam::eval_tool::kMinPlotWidthPx, saloam::eval_tool::kMinPlotHeightPx,
                                            saloam::eval_tool::kMaxPlotSidePx, saloam::eval_tool::kMaxPlotSidePx));
  }
  return config;
}

struct Input {
  std::string path, times, format, frame;
};

Trajectory read_input(const Input& input) {
  const auto frame_or = [&](SensorFrame fallback) {
    if (input.frame.empty()) return fallback;
    return input.frame == "camera" ? SensorFrame::kCamera : SensorFrame::kLidar;
  };
  Trajectory trajectory;
  if (input.format == "kitti") {
    trajectory = saloam::trajectory::read_kitti_poses(input.path, input.times);
    trajectory.frame = frame_or(SensorFrame::kCamera);
  } else {
    if (!input.times.empty())
      throw std::invalid_argument(fmt::format("{}: a TUM file has its own stamps; drop its times file", input.path));
    trajectory = saloam::trajectory::read_tum(input.path, frame_or(SensorFrame::kLidar));
  }
  return trajectory;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Evaluates an estimated trajectory against a reference (ground truth).\n"
      "APE and RPE as evo (evo_ape / evo_rpe), the KITTI odometry relative error as the KITTI devkit\n"
      "(segments of 100..800 m every 10 frames, on the unaligned estimate). KITTI pose files are in the\n"
      "camera (cam0) frame, TUM files are taken as LiDAR frame unless told otherwise; with --calib the\n"
      "estimate is converted into the reference's frame (P = Tr E Tr^-1).",
      "saloam-eval"};
  Input ref, est;
  std::string format = "auto", times, calib, associate = "auto", align = "none", rpe_unit = "frames", json_path,
              plot_path;
  std::string plot_size = "1600x800";
  saloam::eval::EvaluationConfig config;
  bool no_kitti = false;
  app.add_option("--ref", ref.path, "reference trajectory (ground truth)")->required()->check(CLI::ExistingFile);
  app.add_option("--est", est.path, "estimated trajectory")->required()->check(CLI::ExistingFile);
  app.add_option("--format", format, "file format of both files: auto (12 fields KITTI, 8 TUM), kitti, tum")
      ->check(CLI::IsMember({"auto", "kitti", "tum"}))
      ->capture_default_str();
  app.add_option("--times", times, "KITTI times.txt for every KITTI file without its own")->check(CLI::ExistingFile);
  app.add_option("--ref-times", ref.times, "KITTI times.txt of the reference")->check(CLI::ExistingFile);
  app.add_option("--est-times", est.times, "KITTI times.txt of the estimate")->check(CLI::ExistingFile);
  app.add_option("--ref-frame", ref.frame, "sensor of the reference poses (default: camera for KITTI, lidar for TUM)")
      ->check(CLI::IsMember({"camera", "lidar"}));
  app.add_option("--est-frame", est.frame, "sensor of the estimated poses (default as --ref-frame)")
      ->check(CLI::IsMember({"camera", "lidar"}));
  app.add_option("--calib", calib,
                 "KITTI calib.txt (Tr: velo -> cam0) to convert the estimate into the reference's frame")
      ->check(CLI::ExistingFile);
  app.add_option("--associate", associate,
                 "pairing: index (pose i with pose i), time (nearest stamps, evo), auto (time when both have stamps "
                 "and one is TUM)")
      ->check(CLI::IsMember({"auto", "index", "time"}))
      ->capture_default_str();
  app.add_option("--t-max-diff", config.association.max_time_diff_s, "largest stamp difference for a pair, s")
      ->check(saloam::cli::positive_number())
      ->capture_default_str();
  app.add_option("--t-offset", config.association.est_time_offset_s, "added to the estimate's stamps, s")
      ->capture_default_str();
  app.add_option("--align", align, "alignment before APE/RPE: none, se3 (Umeyama), sim3 (Umeyama with scale), origin")
      ->check(CLI::IsMember({"none", "se3", "sim3", "origin"}))
      ->capture_default_str();
  app.add_option("--n-to-align", config.align_first_n, "fit the alignment on the first N poses (0: all)")
      ->capture_default_str();
  app.add_option("--rpe-delta", config.rpe.delta, "RPE pair distance (frames: an integer; m: path length)")
      ->check(saloam::cli::positive_number())
      ->capture_default_str();
  app.add_option("--rpe-unit", rpe_unit, "unit of --rpe-delta: frames or m")
      ->check(CLI::IsMember({"frames", "m"}))
      ->capture_default_str();
  app.add_flag("--all-pairs", config.rpe.all_pairs, "RPE over all pairs at the delta, not consecutive ones");
  app.add_option("--rel-delta-tol", config.rpe.rel_delta_tol, "with --all-pairs and m: accepted relative length error")
      ->check(saloam::cli::positive_number())
      ->capture_default_str();
  app.add_flag("--pairs-from-ref", config.rpe.pairs_from_reference,
               "take RPE pair lengths from the reference (evo: estimate)");
  app.add_flag("--no-kitti", no_kitti, "skip the KITTI relative error");
  app.add_option("--json", json_path, "write every figure to this JSON file");
  app.add_option("--plot", plot_path, "write a PNG: trajectories from above coloured by APE, APE along the path");
  app.add_option("--plot-size", plot_size, "PNG size, WIDTHxHEIGHT pixels")->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  try {
    const saloam::eval_tool::PlotConfig plot_config = parse_plot_size(plot_size);
    ref.format = format == "auto" ? detect_format(ref.path) : format;
    est.format = format == "auto" ? detect_format(est.path) : format;
    if (ref.format == "kitti" && ref.times.empty()) ref.times = times;
    if (est.format == "kitti" && est.times.empty()) est.times = times;
    const Trajectory reference = read_input(ref);
    Trajectory estimate = read_input(est);
    if (estimate.frame != reference.frame) {
      if (calib.empty()) {
        throw std::invalid_argument(
            fmt::format("the reference is in the {} frame and the estimate in the {} frame: "
                        "give --calib calib.txt to convert the estimate",
                        to_string(reference.frame), to_string(estimate.frame)));
      }
      estimate = saloam::trajectory::to_frame(estimate, reference.frame, saloam::trajectory::read_kitti_calib(calib));
    }
    const bool stamped = reference.has_stamps && estimate.has_stamps;
    if (associate == "auto") associate = stamped && (ref.format == "tum" || est.format == "tum") ? "time" : "index";
    config.association_method =
        associate == "time" ? saloam::eval::AssociationMethod::kTime : saloam::eval::AssociationMethod::kIndex;
    static const std::map<std::string, saloam::eval::Alignment> kAlignments = {
        {"none", saloam::eval::Alignment::kNone},
        {"se3", saloam::eval::Alignment::kSE3},
        {"sim3", saloam::eval::Alignment::kSim3},
        {"origin", saloam::eval::Alignment::kOrigin}};
    config.alignment = kAlignments.at(align);
    config.rpe.unit = rpe_unit == "m" ? saloam::eval::DeltaUnit::kMetres : saloam::eval::DeltaUnit::kFrames;
    config.kitti_error = !no_kitti;

    const auto start = std::chrono::steady_clock::now();
    const saloam::eval::Evaluation evaluation = saloam::eval::evaluate(reference, estimate, config);
    saloam::eval_tool::RunInfo run{
        ref.path,         est.path,
        ref.format,       est.format,
        reference.size(), estimate.size(),
        config,           std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()};
    fmt::print("{}", saloam::eval_tool::format_table(evaluation, run));
    fmt::print("evaluated in {:.3f} s\n", run.runtime_s);
    if (!json_path.empty()) {
      std::ofstream out(json_path);
      out << saloam::eval_tool::to_json(evaluation, run).dump(2) << '\n';
      out.close();  // a full disk shows only when the buffer is flushed
      if (!out) throw std::runtime_error(fmt::format("--json {}: cannot write the JSON", json_path));
      fmt::print("wrote {}\n", json_path);
    }
    if (!plot_path.empty()) {
      saloam::eval_tool::write_plot(evaluation, run, plot_path, plot_config);
      fmt::print("wrote {}\n", plot_path);
    }
  } catch (const std::exception& error) {
    fmt::print(stderr, "saloam-eval: error: {}\n", error.what());
    return 1;
  }
  return 0;
}
