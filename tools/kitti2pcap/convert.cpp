#include "tools/kitti2pcap/convert.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "core/trajectory/kitti_io.hpp"
#include "drivers/source/pcap_writer.hpp"
#include "drivers/velodyne/decoder.hpp"
#include "drivers/velodyne/scan_assembler.hpp"
#include "tools/sim/output/label_sidecar.hpp"

namespace saloam::kitti2pcap {

namespace {

std::vector<std::filesystem::path> scan_files(const ConvertConfig& config) {
  if (!std::filesystem::is_directory(config.velodyne_dir)) {
    throw std::invalid_argument(config.velodyne_dir.string() + ": not a folder of KITTI .bin scans");
  }
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(config.velodyne_dir)) {
    if (entry.path().extension() == ".bin") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  if (config.first >= files.size()) {
    throw std::invalid_argument(config.velodyne_dir.string() + ": has " + std::to_string(files.size()) +
                                " scans, none from index " + std::to_string(config.first));
  }
  const std::size_t end = config.count == 0 ? files.size() : std::min(files.size(), config.first + config.count);
  return {files.begin() + static_cast<std::ptrdiff_t>(config.first), files.begin() + static_cast<std::ptrdiff_t>(end)};
}

// Scan start times, seconds (KITTI times.txt has one line per scan of the sequence).
std::vector<double> scan_times(const ConvertConfig& config, std::size_t count) {
  std::vector<double> times;
  if (config.times_file.empty()) {
    for (std::size_t i = 0; i < count; ++i) times.push_back(0.1 * static_cast<double>(i));
    return times;
  }
  // Strictly increasing, or an error naming the line (core/trajectory's reader, as saloam-run's).
  const std::vector<std::int64_t> all_ns = trajectory::read_kitti_times(config.times_file);
  if (all_ns.size() < config.first + count) {
    throw std::invalid_argument(config.times_file.string() + ": has " + std::to_string(all_ns.size()) +
                                " stamps, need " + std::to_string(config.first + count));
  }
  for (std::size_t i = 0; i < count; ++i) {
    times.push_back(static_cast<double>(all_ns[config.first + i] - all_ns[config.first]) * 1e-9);
  }
  return times;
}

std::filesystem::path sibling(const std::filesystem::path& pcap, const char* suffix) {
  auto p = pcap;
  p.replace_extension();
  return p.string() + suffix;
}

// One line per decoded scan: its device stamp (s, Scan::device_stamp_ns: the first firing),
// its duration (s, first to last firing), KITTI's reference fraction, and T_start_end (the
// sensor at the last firing in the frame of the first) as tx ty tz qx qy qz qw.
void write_motion_file(const std::filesystem::path& path, const std::vector<Scan>& decoded, const std::vector<Eigen::Isometry3d>& motion,
                       double s_ref, bool redistorted) {
  std::ofstream out(path);
  out << "# saloam-kitti2pcap sweep motion" << (redistorted ? "" : " (none: --no-redistort, the points are KITTI's as compensated)")
      << "\n# stamp_s duration_s ref_fraction tx ty tz qx qy qz qw   (T_start_end; deskew with it, then move to the pose at ref_fraction)\n";
  char line[256];
  for (std::size_t s = 0; s < decoded.size(); ++s) {
    const Eigen::Quaterniond q(motion[s].rotation());
    const Eigen::Vector3d& t = motion[s].translation();
    std::snprintf(line, sizeof(line), "%.9f %.9f %.3f %.6f %.6f %.6f %.9f %.9f %.9f %.9f\n", static_cast<double>(decoded[s].device_stamp_ns) * 1e-9,
                  static_cast<double>(decoded[s].duration_ns) * 1e-9, s_ref, t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w());
    out << line;
  }
  if (!out) throw std::invalid_argument(path.string() + ": cannot write");
}

// The poses' motion from each scan to the next (the previous step for the last scan), in the
// LiDAR frame (P_lidar = Tr^-1 P_cam Tr).
std::vector<Eigen::Isometry3d> pose_steps(const ConvertConfig& config, std::size_t count) {
  if (config.calib_file.empty()) throw std::invalid_argument(config.poses_file.string() + ": needs a calib.txt with Tr");
  const trajectory::Trajectory lidar = trajectory::to_frame(trajectory::read_kitti_poses(config.poses_file), trajectory::SensorFrame::kLidar,
                                                            trajectory::read_kitti_calib(config.calib_file));
  if (lidar.size() < config.first + count || lidar.size() < 2) {
    throw std::invalid_argument(config.poses_file.string() + ": has " + std::to_string(lidar.size()) + " poses, need " +
                                std::to_string(std::max<std::size_t>(config.first + count, 2)));
  }
  std::vector<Eigen::Isometry3d> steps;
  for (std::size_t s = 0; s < count; ++s) {
    const std::size_t i = std::min(config.first + s, lidar.size() - 2);
    steps.push_back(lidar.poses[i].T_world_sensor.inverse() * lidar.poses[i + 1].T_world_sensor);
  }
  return steps;
}

}  // namespace

ScanReport ConvertReport::total() const {
  ScanReport t;
  t.name = "total";
  for (const auto& s : scans) {
    t.points += s.points;
    t.written += s.written;
    t.decoded += s.decoded;
    t.within_1cm += s.within_1cm;
    t.within_2cm += s.within_2cm;
    t.within_5cm += s.within_5cm;
    for (std::size_t k = 0; k < t.unplaced.size(); ++k) t.unplaced[k] += s.unplaced[k];
    t.firings += s.firings;
    t.packets += s.packets;
    t.worst_m = std::max(t.worst_m, s.worst_m);
    t.raw_within_1cm += s.raw_within_1cm;
    t.raw_within_2cm += s.raw_within_2cm;
    t.raw_within_5cm += s.raw_within_5cm;
    t.raw_worst_m = std::max(t.raw_worst_m, s.raw_worst_m);
    t.worst_fraction_error = std::max(t.worst_fraction_error, s.worst_fraction_error);
  }
  return t;
}

ConvertReport convert(const ConvertConfig& config) {
  ConvertReport report;
  const auto files = scan_files(config);
  std::vector<LinedScan> scans;
  for (const auto& f : files) scans.push_back(split_lines(kitti::read_velodyne_bin(f)));
  const std::vector<double> times = scan_times(config, scans.size());
  const double s_ref = config.sweep.ref_fraction;

  // 1. The sweeps' motion, jointly with the lasers' cones; then the re-distorted points
  // (at the sweep fraction of their azimuth) and the calibration fitted to them.
  for (std::size_t s = 0; s < scans.size(); ++s) {
    if (scans[s].line_count != 64) {
      throw std::invalid_argument(files[s].string() + ": has " + std::to_string(scans[s].line_count) +
                                  " laser lines, not 64: not an HDL-64E scan in KITTI's laser-by-laser order");
    }
  }
  std::vector<Eigen::Isometry3d> motion(scans.size(), Eigen::Isometry3d::Identity());
  std::vector<LinedScan> raw = scans;
  std::vector<Eigen::Isometry3d> steps;
  if (config.redistort) {
    report.motion_fit = fit_motion(scans, config.sweep, config.motion);
    if (!config.poses_file.empty()) {
      // The cones cannot see the yaw rate: take it from the poses, scaled as the fitted
      // translation is to the poses' (KITTI compensated with its poses' velocity).
      steps = pose_steps(config, scans.size());
      MotionFitConfig with_yaw = config.motion;
      for (std::size_t s = 0; s < scans.size(); ++s) {
        const double scale = report.motion_fit.scans[s].T_start_end.translation().norm() / std::max(steps[s].translation().norm(), 1e-6);
        const Eigen::Matrix3d R = steps[s].rotation();
        with_yaw.yaw_rad_per_sweep.push_back(std::atan2(R(1, 0), R(0, 0)) * scale);
      }
      report.motion_fit = fit_motion(scans, config.sweep, with_yaw);
    }
    for (std::size_t s = 0; s < scans.size(); ++s) {
      motion[s] = report.motion_fit.scans[s].T_start_end;
      raw[s] = redistort_scan(scans[s], motion[s], config.sweep, report.motion_fit.lasers);
    }
  }
  CalibrationFit fit = fit_calibration(raw);
  if (config.redistort) {
    // Again with the lasers' rotational corrections, which decide at which end of the sweep
    // a point next to the seam is fired; the calibration refitted to the result.
    std::vector<LaserFit> cones = report.motion_fit.lasers;
    for (std::size_t k = 0; k < cones.size(); ++k) cones[k].rot_correction_rad = fit.lasers[k].rot_correction_rad;
    for (std::size_t s = 0; s < scans.size(); ++s) raw[s] = redistort_scan(scans[s], motion[s], config.sweep, cones);
    fit = fit_calibration(raw);
  }
  // KITTI's lines begin straight ahead, where a point can be stored in the line next to its
  // laser's: it goes to the neighbouring laser when that one's cone fits it (within 5 mm) and
  // its own does not (beyond 2 cm).
  for (std::size_t s = 0; s < scans.size(); ++s) {
    for (std::size_t i = 0; i < raw[s].points.size(); ++i) {
      const auto& q = raw[s].points[i];
      const int k = raw[s].line[i];
      if (k >= 64 || std::abs(std::atan2(q.y_m, q.x_m)) > 0.02) continue;
      const Eigen::Vector3d p(q.x_m, q.y_m, q.z_m);
      if (std::abs(cone_distance_m(p, fit.lasers[static_cast<std::size_t>(k)])) < 0.02) continue;
      for (const int n : {k - 1, k + 1}) {
        if (n >= 0 && n < 64 && std::abs(cone_distance_m(p, fit.lasers[static_cast<std::size_t>(n)])) < 0.005) {
          raw[s].line[i] = scans[s].line[i] = static_cast<std::uint8_t>(n);
          ++report.relined_points;
          break;
        }
      }
    }
  }
  report.firing_step_deg = fit.firing_step_deg;
  report.lasers = fit.lasers;
  report.calibration = sibling(config.pcap, ".calib.yaml");
  {
    std::ofstream out(report.calibration);
    out << "# HDL-64E calibration derived from " << files.size() << " KITTI scans by saloam-kitti2pcap\n"
        << velodyne::to_ros_yaml(fit.calibration);
    if (!out) throw std::invalid_argument(report.calibration.string() + ": cannot write");
  }
  // Encode with the calibration as written (read back: the YAML is what users get).
  const velodyne::Calibration calibration = velodyne::load_calibration(report.calibration);
  const velodyne::SensorGeometry geometry(calibration);
  velodyne::PacketEncoder encoder(velodyne::Model::kHdl64eS2, velodyne::ReturnMode::kStrongest, calibration);
  const velodyne::FiringSchedule& schedule = encoder.schedule();
  const ScanPacker packer(geometry, schedule, config.packer);
  const auto per_packet = static_cast<std::size_t>(encoder.firings_per_packet());

  // 2. Firings in azimuth order; packet stamps from the azimuth of their first firing over the
  // scan's interval (times.txt), as the turning sensor would send them; then every point
  // re-distorted again at the sweep fraction the decoder will give it (its channel's time
  // over the scan's first-to-last firing time, as core/preprocess computes it) and rewritten.
  std::vector<PackedScan> packed;
  std::vector<std::vector<std::int64_t>> stamps(scans.size());
  std::vector<std::vector<double>> fraction(scans.size());
  std::int64_t last_stamp_ns = config.start_device_ns - 1'000'000;
  packed.resize(scans.size());
  for (std::size_t s = 0; s < scans.size(); ++s) {
    // Packed again from the points as re-distorted at the previous packing's firing times,
    // until no point changes sides (at most 3 times), so that a point's firing agrees with its
    // time. A point whose firing time puts it off its laser's cone (next to the seam, where
    // its laser fires it at the other end of the sweep than KITTI assumed) is left out.
    const std::int64_t stamp_before_ns = last_stamp_ns;
    std::vector<std::uint8_t> seam(scans[s].points.size(), 0);
    bool new_seam = true;
    for (int round = 0; round < (config.redistort ? 3 : 1) && (round < 2 || new_seam); ++round) {
      new_seam = false;
      last_stamp_ns = stamp_before_ns;
      stamps[s].clear();
      packed[s] = packer.pack(raw[s], seam);
      PackedScan& p = packed[s];
      const std::size_t packets = p.firings.size() / per_packet;
      const double interval_ns = 1e9 * (s + 1 < scans.size() ? times[s + 1] - times[s] : 0.1);
      for (std::size_t k = 0; k < packets; ++k) {
        const double key = std::fmod(p.firings[k * per_packet].azimuth_cdeg + 36000.0 - config.packer.cut_azimuth_cdeg, 36000.0);
        const auto ns = config.start_device_ns + static_cast<std::int64_t>(times[s] * 1e9 + key / 36000.0 * interval_ns);
        last_stamp_ns = std::max(ns / 1000 * 1000, last_stamp_ns + 1000);
        stamps[s].push_back(last_stamp_ns);
      }
      const double duration_ns = static_cast<double>(stamps[s].back() - stamps[s].front()) +
                                 static_cast<double>(schedule.firing_period_ns() * (per_packet - 1));
      fraction[s].assign(p.point_slot.size(), 0.0);
      for (std::size_t i = 0; i < p.point_slot.size(); ++i) {
        if (p.point_slot[i] < 0) continue;
        const auto slot = static_cast<std::size_t>(p.point_slot[i]);
        const auto offset_ns = static_cast<double>(stamps[s][slot / 384] - stamps[s].front()) +
                               static_cast<double>(schedule.channel(static_cast<int>(slot % 384 / 32), static_cast<int>(slot % 32)).time_offset_ns);
        fraction[s][i] = duration_ns > 0.0 ? offset_ns / duration_ns : 1.0;
        const auto& q = scans[s].points[i];
        const Eigen::Vector3d r = redistort(motion[s], s_ref, Eigen::Vector3d(q.x_m, q.y_m, q.z_m), fraction[s][i]);
        auto& settled = raw[s].points[i];
        const LaserFit& laser = fit.lasers[scans[s].line[i]];
        if (std::abs(cone_distance_m(r, laser)) > std::abs(cone_distance_m({settled.x_m, settled.y_m, settled.z_m}, laser)) + 0.01) {
          seam[i] = 1;
          new_seam = true;
          continue;
        }
        settled.x_m = static_cast<float>(r.x());
        settled.y_m = static_cast<float>(r.y());
        settled.z_m = static_cast<float>(r.z());
      }
    }
    if (config.redistort) packer.rewrite(raw[s], seam, packed[s]);
  }

  // 3. The pcap, decoded again as it is written.
  velodyne::Decoder decoder(velodyne::Model::kHdl64eS2, velodyne::ReturnMode::kStrongest, calibration);
  velodyne::ScanAssemblerConfig assembler_config;
  assembler_config.cut_azimuth_cdeg = config.packer.cut_azimuth_cdeg;
  std::vector<Scan> decoded;
  velodyne::ScanAssembler assembler(assembler_config, [&](Scan&& s) { decoded.push_back(std::move(s)); });
  velodyne::PacketCounters counters;
  source::PcapWriter pcap(config.pcap);
  const source::UdpEndpoint from{0xC0A801C9, 2368}, to{0xFFFFFFFF, 2368};
  velodyne::RawPacket packet;
  auto decoded_packet = std::make_unique<velodyne::DecodedPacket>();
  auto emit = [&](std::span<const velodyne::FiringData> firings, std::int64_t device_ns) {
    encoder.encode(firings, static_cast<std::uint32_t>((device_ns / 1000) % velodyne::kMicrosecondsPerHour), packet);
    packet.host_stamp_ns = config.epoch_hour_ns + device_ns;
    pcap.write_udp(packet.host_stamp_ns, from, to, std::span(packet.payload.data(), packet.size));
    decoder.decode(packet, *decoded_packet, counters);
    assembler.push(*decoded_packet, counters);
  };
  // A lead-in packet just before the cut, so that the first scan starts at a cut (the
  // assembler drops a stream's partial first revolution).
  std::vector<velodyne::FiringData> lead(per_packet);
  for (std::size_t f = 0; f < lead.size(); ++f) {
    lead[f].azimuth_cdeg = static_cast<std::uint16_t>((config.packer.cut_azimuth_cdeg + 36000 - 60 + 10 * f) % 36000);
  }
  emit(lead, config.start_device_ns - 1'000'000);
  for (std::size_t s = 0; s < scans.size(); ++s) {
    for (std::size_t k = 0; k < stamps[s].size(); ++k) emit(std::span(packed[s].firings).subspan(k * per_packet, per_packet), stamps[s][k]);
  }
  assembler.finish();
  pcap.close();
  if (decoded.size() != scans.size()) {
    throw std::logic_error("kitti2pcap: " + std::to_string(scans.size()) + " scans written but " +
                           std::to_string(decoded.size()) + " decoded: the cut is not where the scans begin");
  }
  report.motion = sibling(config.pcap, ".motion.txt");
  write_motion_file(report.motion, decoded, motion, s_ref, config.redistort);

  // 4. Round trip: each decoded point, deskewed by our deskew with the motion (at the sweep
  // fraction core/preprocess gives it), against the KITTI point written into its slot.
  std::unique_ptr<sim::LabelSidecarWriter> sidecar;
  if (!config.labels_dir.empty()) {
    report.sidecar = sibling(config.pcap, ".labels");
    sidecar = std::make_unique<sim::LabelSidecarWriter>(report.sidecar, sim::SidecarHeader{config.packer.cut_azimuth_cdeg, 0});
  }
  for (std::size_t s = 0; s < scans.size(); ++s) {
    const LinedScan& scan = scans[s];
    const PackedScan& p = packed[s];
    ScanReport r;
    r.name = files[s].filename().string();
    r.points = scan.points.size();
    r.unplaced = p.unplaced;
    r.firings = p.firings.size();
    r.packets = p.firings.size() / per_packet;
    if (config.redistort) r.motion = report.motion_fit.scans[s];
    if (!steps.empty()) r.pose_step_m = steps[s].translation().norm();
    std::vector<std::int64_t> slot_to_point(r.packets * 384, -1);
    for (std::size_t i = 0; i < p.point_slot.size(); ++i) {
      if (p.point_slot[i] >= 0) {
        slot_to_point[static_cast<std::size_t>(p.point_slot[i])] = static_cast<std::int64_t>(i);
        ++r.written;
      }
    }
    std::vector<std::uint32_t> kitti_labels;
    const auto label_file = config.labels_dir / files[s].filename().replace_extension(".label");
    if (sidecar && std::filesystem::exists(label_file)) {
      kitti_labels = kitti::read_label_file(label_file, scan.points.size());
      r.labelled = true;
    }
    std::vector<std::uint32_t> labels;
    const double per_ns = decoded[s].duration_ns > 0 ? 1.0 / static_cast<double>(decoded[s].duration_ns) : 0.0;
    for (const LidarPoint& q : decoded[s].points) {
      const std::size_t index = static_cast<std::size_t>(q.packet) * 384 + q.block * 32u + q.channel;
      const std::int64_t i = index < slot_to_point.size() ? slot_to_point[index] : -1;
      if (i < 0) throw std::logic_error("kitti2pcap: scan " + r.name + " decoded a point from an empty slot");
      const auto& k = scan.points[static_cast<std::size_t>(i)];
      const Eigen::Vector3d kitti(k.x_m, k.y_m, k.z_m), p_raw(q.x_m, q.y_m, q.z_m);
      const double s_point = per_ns > 0.0 ? static_cast<double>(q.time_offset_ns) * per_ns : 1.0;
      r.worst_fraction_error = std::max(r.worst_fraction_error, std::abs(s_point - fraction[s][static_cast<std::size_t>(i)]));
      const double e = (compensate(motion[s], s_ref, p_raw, s_point) - kitti).norm();
      const double e_raw = (p_raw - kitti).norm();
      ++r.decoded;
      r.within_1cm += e <= 0.01;
      r.within_2cm += e <= 0.02;
      r.within_5cm += e <= 0.05;
      r.worst_m = std::max(r.worst_m, e);
      r.raw_within_1cm += e_raw <= 0.01;
      r.raw_within_2cm += e_raw <= 0.02;
      r.raw_within_5cm += e_raw <= 0.05;
      r.raw_worst_m = std::max(r.raw_worst_m, e_raw);
      labels.push_back(r.labelled ? kitti_labels[static_cast<std::size_t>(i)] : 0u);
    }
    if (sidecar) sidecar->write_scan(static_cast<std::uint32_t>(decoded[s].sequence), labels);
    report.scans.push_back(r);
  }
  if (sidecar) sidecar->close();
  return report;
}

}  // namespace saloam::kitti2pcap
