// saloam-sim: simulate a drive as a Velodyne HDL-64E sees it. Writes a pcap (Ethernet/IPv4/
// UDP, capture times = packet timestamps), the label sidecar, ground-truth poses (KITTI and
// TUM, LiDAR frame, pose at each scan's last firing) and optionally SemanticKITTI folders.

#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <iostream>
#include <string>

#include <unistd.h>

#include "tools/cli/number_checks.hpp"
#include "tools/cli/output_folders.hpp"
#include "tools/sim/simulator.hpp"

namespace {

using namespace saloam;

std::filesystem::path sibling(const std::filesystem::path& pcap, const std::string& suffix) {
  auto path = pcap;
  path.replace_extension();
  return path.string() + suffix;
}

void print_summary(const sim::SimulationSummary& s, const sim::OutputConfig& out) {
  const auto& st = s.scans;
  std::printf("\nsaloam-sim: %llu scans, %llu points (%.0f per scan), %llu packets, %.1f s simulated in %.1f s\n",
              static_cast<unsigned long long>(st.scans), static_cast<unsigned long long>(st.points),
              st.scans ? static_cast<double>(st.points) / static_cast<double>(st.scans) : 0.0,
              static_cast<unsigned long long>(s.packets), s.simulated_s, s.wall_s);
  std::printf("  speed: %.2f scans/s, %.2f Mrays/s (%llu rays incl. follow-through), %.2fx real time\n",
              static_cast<double>(st.scans) / s.wall_s, static_cast<double>(s.rays) / s.wall_s * 1e-6,
              static_cast<unsigned long long>(s.rays), s.simulated_s / s.wall_s);
  std::printf("  world: %zu static objects, at most %zu triangles loaded\n", s.objects, s.max_triangles);
  std::printf("  road users: %zu planned (", s.actors_planned);
  bool first = true;
  for (const auto& [role, n] : s.actors_by_role) {
    std::printf("%s%d %s", first ? "" : ", ", n, role.c_str());
    first = false;
  }
  std::printf("); %zu seen moving, %llu moving points (%.1f %%)\n", st.moving_instances.size(),
              static_cast<unsigned long long>(st.moving_points),
              st.points ? 100.0 * static_cast<double>(st.moving_points) / static_cast<double>(st.points) : 0.0);
  std::printf("  points by class:");
  for (const auto& [semantic, n] : st.points_by_class) {
    std::printf(" %u:%.1f%%", semantic, 100.0 * static_cast<double>(n) / static_cast<double>(std::max<std::uint64_t>(st.points, 1)));
  }
  std::printf("\n  wrote %s, %s", out.pcap.c_str(), out.scans.labels.c_str());
  if (!out.scans.gt_kitti.empty()) std::printf(", %s", out.scans.gt_kitti.c_str());
  if (!out.scans.gt_tum.empty()) std::printf(", %s", out.scans.gt_tum.c_str());
  if (!out.scans.semantic_kitti_dir.empty()) std::printf(", %s/", out.scans.semantic_kitti_dir.c_str());
  if (!out.scans.preview_png.empty()) std::printf(", %s", out.scans.preview_png.c_str());
  if (!out.scans.map_png.empty()) std::printf(", %s", out.scans.map_png.c_str());
  std::printf("\n");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "saloam-sim: simulate a drive as a Velodyne HDL-64E S2/S3 sees it, through saloam's own calibration, packet\n"
      "encoder, decoder and scan assembler. Without options: a 32 s urban drive with traffic (the README demo).\n"
      "Outputs: the pcap; <pcap>.labels (per decoded point, SemanticKITTI label, docs/label-sidecar.md);\n"
      "ground truth at each scan's LAST firing, device time, LiDAR frame, relative to the first scan's pose\n"
      "(<pcap stem>.gt_kitti.txt, .gt_tum.txt); optionally SemanticKITTI folders (motion-distorted: unlike KITTI's\n"
      "own scans, points are NOT motion-compensated). docs/simulator.md has the models and their limits."};
  sim::SimulatorConfig config;
  sim::OutputConfig out;
  std::string model = "hdl64e-s2", mode = "strongest", scene_type = "urban", frames;
  std::filesystem::path pcap = "drive.pcap", labels, gt_kitti, gt_tum;
  double start_time_s = 5.0;
  bool quiet = false, no_alongside = false, no_queue = false, no_body = false;
  app.add_option("-o,--output", pcap, "pcap to write (default drive.pcap)");
  app.add_option("--scene", scene_type, "urban or highway (the highway path implies highway)")->check(CLI::IsMember({"urban", "highway"}));
  app.add_option("--path", config.scene.path.preset, "parametric path: demo, straight, curves, stop-and-go, highway");
  app.add_option("--kitti-poses", config.scene.path.kitti_poses, "drive along a KITTI pose file (camera frame) instead")->check(CLI::ExistingFile);
  app.add_option("--kitti-times", config.scene.path.kitti_times, "its times.txt (default: 10 Hz)")->check(CLI::ExistingFile);
  app.add_option("--kitti-calib", config.scene.path.kitti_calib, "calib.txt with Tr (default: KITTI 00-02)")->check(CLI::ExistingFile);
  app.add_option("--frames", frames, "frame range FIRST:LAST of the KITTI pose file");
  app.add_option("--duration", config.scene.duration_s, "simulate at most this many seconds (default: the whole path)")
      ->check(saloam::cli::positive_number());  // the config's 0 means the whole path: not a value to ask for
  app.add_option("--seed", config.scene.seed, "world and traffic seed (same seed and options: same bytes)");
  app.add_option("--model", model, "hdl64e-s2, hdl64e-s2.1 or hdl64e-s3");
  app.add_option("--return-mode", mode, "strongest, last or dual (dual: S3 only)");
  app.add_option("--calibration", config.sensor.calibration, "calibration (ROS YAML or db.xml; default: config/calibration nominal)")
      ->check(CLI::ExistingFile);
  app.add_option("--rpm", config.sensor.rpm, "spin rate (default 600 = 10 Hz)");
  app.add_option("--start-time", start_time_s, "device time of the first packet, seconds past the hour (default 5)")->check(CLI::Range(0.0, 3599.0));
  app.add_option("--range-noise", config.returns.range_noise_m, "1-sigma range noise, m (default 0.02)")->check(saloam::cli::non_negative_number());
  app.add_option("--max-range", config.returns.max_range_m, "maximum range, m (default 120)")->check(CLI::Range(5.0, 130.0));
  app.add_option("--dropout", config.returns.dropout_probability, "returns lost at random, 0..1 (default 0.002)")->check(CLI::Range(0.0, 1.0));
  app.add_option("--traffic", config.scene.traffic_density, "traffic density (0 = none, default 1)")->check(saloam::cli::non_negative_number());
  app.add_option("--pedestrians", config.scene.pedestrian_density, "pedestrian and cyclist density (default 1)")->check(saloam::cli::non_negative_number());
  app.add_option("--buildings", config.scene.building_density, "building density (default 1)")->check(saloam::cli::non_negative_number());
  app.add_option("--trees", config.scene.tree_density, "tree density (default 1)")->check(saloam::cli::non_negative_number());
  app.add_option("--parked", config.scene.parked_density, "parked-car density (default 1)")->check(saloam::cli::non_negative_number());
  app.add_flag("--no-alongside", no_alongside, "no car driving alongside at the ego's speed");
  app.add_flag("--no-queue", no_queue, "no queue ahead where the ego stops");
  app.add_flag("--no-ego-body", no_body, "the ego vehicle does not block the lowest beams");
  app.add_option("--threads", config.threads, "ray-casting threads (default 2)")->check(CLI::Range(1, 64));
  app.add_option("--cut-azimuth", config.cut_azimuth_cdeg, "scan cut, 0.01 deg (the assembler's; default 18000)")->check(CLI::Range(0, 35999));
  app.add_option("--labels", labels, "label sidecar (default: <pcap>.labels)");
  app.add_option("--gt-kitti", gt_kitti, "ground truth, KITTI format (default: <pcap stem>.gt_kitti.txt)");
  app.add_option("--gt-tum", gt_tum, "ground truth, TUM format (default: <pcap stem>.gt_tum.txt)");
  app.add_flag("--gt-path-world", out.scans.gt_in_path_world, "ground truth in the path's world frame instead of relative to the first scan");
  app.add_option("--semantic-kitti", out.scans.semantic_kitti_dir, "also write velodyne/*.bin + labels/*.label here");
  app.add_option("--preview", out.scans.preview_png, "bird's-eye PNG of one scan, coloured by label");
  app.add_option("--preview-scan", out.scans.preview_scan, "which scan the preview shows (default 10)");
  app.add_option("--map", out.scans.map_png, "bird's-eye PNG of every 5th scan, each point placed with the ground truth at its own firing time");
  app.add_flag("-q,--quiet", quiet, "no progress line");
  CLI11_PARSE(app, argc, argv);

  try {
    config.scene.type = scene_type == "highway" ? sim::SceneType::kHighway : sim::SceneType::kUrban;
    if (!frames.empty()) {
      const auto colon = frames.find(':');
      if (colon == std::string::npos) throw std::invalid_argument("--frames: expected FIRST:LAST, got '" + frames + "'");
      try {
        config.scene.path.first_frame = std::stoi(frames.substr(0, colon));
        config.scene.path.last_frame = std::stoi(frames.substr(colon + 1));
      } catch (const std::exception&) {
        throw std::invalid_argument("--frames: expected FIRST:LAST frame numbers, got '" + frames + "'");
      }
    }
    config.sensor.model = velodyne::parse_model(model);
    config.sensor.return_mode = velodyne::parse_return_mode(mode);
    config.sensor.start_device_ns = static_cast<std::int64_t>(start_time_s * 1e9);
    config.scene.alongside_car = !no_alongside;
    config.scene.junction_queue = !no_queue;
    config.ego_body = !no_body;
    out.pcap = pcap;
    out.scans.labels = labels.empty() ? sim::sidecar_path_for(pcap) : labels;
    out.scans.gt_kitti = gt_kitti.empty() ? sibling(pcap, ".gt_kitti.txt") : gt_kitti;
    out.scans.gt_tum = gt_tum.empty() ? sibling(pcap, ".gt_tum.txt") : gt_tum;
    cli::make_output_folders({out.pcap, out.scans.labels, out.scans.gt_kitti, out.scans.gt_tum, out.scans.preview_png,
                              out.scans.map_png});
    sim::DriveSimulator simulator(config);
    // On a terminal the progress line rewrites itself every second; into a log, a line every 10 s.
    const bool terminal = isatty(fileno(stderr)) != 0;
    int calls = 0;
    const auto summary = simulator.run(out, [&](const sim::Progress& p) {
      if (quiet || (!terminal && calls++ % 10 != 0)) return;
      std::fprintf(stderr, "%ssaloam-sim: %6.1f / %.1f s  %5llu scans  %.2f Mrays/s  %zu tiles  %zu road users  %.2f M triangles   %s",
                   terminal ? "\r" : "", p.sim_s, p.total_s, static_cast<unsigned long long>(p.scans), p.rays_per_s * 1e-6,
                   p.tiles, p.actors, static_cast<double>(p.triangles) * 1e-6, terminal ? "" : "\n");
    });
    if (!quiet && terminal) std::fprintf(stderr, "\n");
    print_summary(summary, out);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "\nsaloam-sim: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
