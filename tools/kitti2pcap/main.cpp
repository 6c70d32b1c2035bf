// saloam-kitti2pcap: KITTI / SemanticKITTI scans as HDL-64E packets (pcap), with the
// calibration derived from the scans, the label sidecar and the round-trip figures.

#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>

#include "tools/cli/number_checks.hpp"
#include "tools/cli/output_folders.hpp"
#include "tools/kitti2pcap/convert.hpp"

int main(int argc, char** argv) {
  using namespace saloam::kitti2pcap;
  CLI::App app{
      "saloam-kitti2pcap: write KITTI/SemanticKITTI scans (velodyne/*.bin, optional labels/*.label, times.txt) as\n"
      "Velodyne HDL-64E S2 packets in a pcap, as the sensor would have sent them, decodable by saloam's driver.\n"
      "KITTI's scans are MOTION-COMPENSATED (every point moved to the sensor pose at one reference time, facing\n"
      "forward); this undoes it: per scan the sweep's motion (constant velocity) is fitted jointly with each\n"
      "laser's cone (Ceres), every point is moved back to the sensor pose at its own firing time, and the packets\n"
      "carry those firing times. The pcap is motion-distorted like a real capture: replay it with deskew ON.\n"
      "Next to the pcap: <stem>.calib.yaml (the calibration fitted to the scans: decode with it), <stem>.motion.txt\n"
      "(per scan: stamp, duration, KITTI's reference sweep fraction, T_start_end; deskewing with it returns KITTI's\n"
      "points) and <stem>.labels (label sidecar). The pcap is decoded again and every point compared with KITTI's,\n"
      "after deskewing and as decoded (docs/simulator.md, saloam-kitti2pcap)."};
  std::filesystem::path sequence;
  ConvertConfig config;
  bool quiet = false;
  app.add_option("sequence", sequence, "SemanticKITTI sequence folder (with velodyne/, optional labels/, times.txt)")->required()->check(CLI::ExistingDirectory);
  app.add_option("-o,--output", config.pcap, "pcap to write (default: kitti.pcap)");
  app.add_option("--first", config.first, "first scan (index in file-name order)");
  app.add_option("--count", config.count, "number of scans (default: all)");
  app.add_option("--max-residual", config.packer.max_residual_m, "points farther from their laser's beam are not written, m (default 0.25)")
      ->check(saloam::cli::positive_number());
  app.add_option("--share-tolerance", config.packer.max_angle_error_m,
                 "a point shares a firing if that firing's azimuth moves it by less than this, m (default 0.002; larger: fewer packets, "
                 "larger round-trip error)")
      ->check(saloam::cli::positive_number());
  app.add_option("--ref-fraction", config.sweep.ref_fraction,
                 "KITTI's reference time as a fraction of the sweep from the seam behind the car (default 0.5: facing forward, "
                 "which fits the data best)")
      ->check(CLI::Range(0.0, 1.0));
  bool no_poses = false;
  app.add_flag("--no-poses", no_poses, "do not take the sweeps' yaw from the sequence's poses.txt + calib.txt (yaw 0)");
  bool no_redistort = false;
  app.add_flag("--no-redistort", no_redistort,
               "write the points as KITTI compensated them (per-point times then mean nothing: replay with deskew off)");
  app.add_option("--fit-subsample", config.motion.subsample, "every n-th point of a scan enters the motion fit (default 12)")
      ->check(saloam::cli::positive_number());
  app.add_flag("-q,--quiet", quiet, "only the total");
  bool print_lasers = false;
  app.add_flag("--lasers", print_lasers, "print the fitted calibration, laser by laser");
  CLI11_PARSE(app, argc, argv);
  if (config.pcap.empty()) config.pcap = "kitti.pcap";
  config.redistort = !no_redistort;
  if (!no_poses && std::filesystem::exists(sequence / "poses.txt") && std::filesystem::exists(sequence / "calib.txt")) {
    config.poses_file = sequence / "poses.txt";
    config.calib_file = sequence / "calib.txt";
  }
  config.velodyne_dir = sequence / "velodyne";
  if (std::filesystem::is_directory(sequence / "labels")) config.labels_dir = sequence / "labels";
  if (std::filesystem::exists(sequence / "times.txt")) config.times_file = sequence / "times.txt";
  try {
    saloam::cli::make_output_folders({config.pcap});  // the calibration, motion and labels go next to it
    const ConvertReport report = convert(config);
    auto pct = [](std::size_t n, std::size_t of) { return of ? 100.0 * static_cast<double>(n) / static_cast<double>(of) : 0.0; };
    auto line = [&](const ScanReport& s) {
      std::printf("%-12s %7zu points %7zu decoded  within 1/2/5 cm: %7.3f %7.3f %7.3f %% of decoded (%7.3f %% of all within 2 cm; %zu beyond)  worst %.3f m  "
                  "not placed: %zu range, %zu residual, %zu extra line, %zu seam  %zu packets%s\n",
                  s.name.c_str(), s.points, s.decoded, pct(s.within_1cm, s.decoded), pct(s.within_2cm, s.decoded),
                  pct(s.within_5cm, s.decoded), pct(s.within_2cm, s.points), s.points - s.within_2cm, s.worst_m, s.unplaced[0], s.unplaced[1], s.unplaced[2], s.unplaced[3],
                  s.packets, s.labelled ? "  labelled" : "");
      std::printf("%-12s as decoded, not deskewed: within 1/2/5 cm %7.3f %7.3f %7.3f %%  worst %.3f m", "", pct(s.raw_within_1cm, s.decoded),
                  pct(s.raw_within_2cm, s.decoded), pct(s.raw_within_5cm, s.decoded), s.raw_worst_m);
      const Eigen::Vector3d t = s.motion.T_start_end.translation();
      const double angle_deg = Eigen::AngleAxisd(s.motion.T_start_end.rotation()).angle() * 180.0 / M_PI;
      if (s.name != "total") {
        const Eigen::Matrix3d R = s.motion.T_start_end.rotation();
        std::printf("  sweep motion %.3f %.3f %.3f m, %.3f deg (yaw %.3f deg%s); rms off the cones %.4f -> %.4f m", t.x(), t.y(), t.z(), angle_deg,
                    std::atan2(R(1, 0), R(0, 0)) * 180.0 / M_PI, s.pose_step_m > 0 ? " from poses.txt" : ", not fitted", s.motion.rms_before_m,
                    s.motion.rms_after_m);
      }
      std::printf("\n");
    };
    if (!quiet) {
      for (const auto& s : report.scans) line(s);
    }
    line(report.total());
    if (print_lasers) {
      for (std::size_t k = 0; k < report.lasers.size(); ++k) {
        const auto& l = report.lasers[k];
        std::printf("laser %2zu V %.4f deg vo %.4f m rot %.4f deg rms %.4f m coherence %.3f\n", k, l.vert_correction_rad * 180 / M_PI,
                    l.vert_offset_m, l.rot_correction_rad * 180 / M_PI, l.rms_residual_m, l.phase_coherence);
      }
    }
    std::printf("%zu points at KITTI's line boundary moved to the neighbouring laser\n", report.relined_points);
    std::printf("firing step %.4f deg; wrote %s, %s%s%s\n", report.firing_step_deg, config.pcap.c_str(), report.calibration.c_str(),
                report.sidecar.empty() ? "" : ", ", report.sidecar.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "saloam-kitti2pcap: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
