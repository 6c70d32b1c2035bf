// kitti2pcap: a scan fired from a moving sensor and motion-compensated as KITTI's are gives
// back the motion and its points within millimetres; KITTI's own scans come back within 2 cm
// after our deskew, with their SemanticKITTI labels, and nothing is lost silently.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>

#include "core/kitti/kitti_scan.hpp"
#include "tests/support/test_data.hpp"
#include "tools/kitti2pcap/convert.hpp"
#include "tools/sim/output/label_sidecar.hpp"

namespace saloam::kitti2pcap {
namespace {

std::filesystem::path temp_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("saloam_kitti2pcap_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir / "velodyne");
  return dir;
}

// A KITTI-ordered scan (laser by laser from the top, each counter-clockwise from just above
// 0 deg) of a sensor with the given cones, in a round room with a sloped floor; each point
// fired at the sweep fraction of its azimuth from a sensor moving by T_start_end over the
// sweep, then moved to the sensor at mid-sweep as KITTI's compensation does.
std::vector<kitti::KittiPoint> synthetic_scan(int seed, const Eigen::Isometry3d& T_start_end = Eigen::Isometry3d::Identity()) {
  const SweepModel sweep;
  std::vector<kitti::KittiPoint> points;
  for (int k = 0; k < 64; ++k) {
    const double v = (2.0 - 26.8 * k / 63.0) * M_PI / 180.0;
    const double vo = k < 32 ? 0.21 : 0.11;
    const double phase = 0.02 * ((k * 7) % 9 - 4);  // rotational corrections, degrees
    for (int f = 0; f < 2000; ++f) {
      const double phi_deg = 0.09 + 0.18 * f + phase;
      if (phi_deg >= 360.0 || (f + k + seed) % 37 == 0) continue;  // a few missing returns
      const double phi = (phi_deg > 180.0 ? phi_deg - 360.0 : phi_deg) * M_PI / 180.0;
      const double range = v < -0.02 ? (1.73 + vo) / std::sin(-v) * (1.0 + 0.05 * std::sin(3 * phi)) : 20.0 + 5.0 * std::cos(2 * phi);
      const double r_xy = range * std::cos(v) - vo * std::sin(v);
      const Eigen::Vector3d p_raw(r_xy * std::cos(phi), r_xy * std::sin(phi), range * std::sin(v) + vo * std::cos(v));
      const Eigen::Vector3d p = compensate(T_start_end, sweep.ref_fraction, p_raw, sweep.fraction(p_raw.x(), p_raw.y()));
      points.push_back({static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()), static_cast<float>((f % 100) / 100.0)});
    }
  }
  return points;
}

// Scans 0 .. count-1 of synthetic_scan as dir/velodyne/NNNNNN.bin.
void write_synthetic_scans(const std::filesystem::path& dir, int count,
                           const Eigen::Isometry3d& T_start_end = Eigen::Isometry3d::Identity()) {
  for (int s = 0; s < count; ++s) {
    char name[32];
    std::snprintf(name, sizeof(name), "%06d.bin", s);
    kitti::write_velodyne_bin(dir / "velodyne" / name, synthetic_scan(s, T_start_end));
  }
}

TEST(Kitti2Pcap, PointsOnLaserConesComeBackWithinMillimetres) {
  const auto dir = temp_dir("synthetic");
  write_synthetic_scans(dir, 3);
  ConvertConfig config;
  config.velodyne_dir = dir / "velodyne";
  config.pcap = dir / "synthetic.pcap";
  const ConvertReport report = convert(config);
  const ScanReport total = report.total();
  ASSERT_EQ(report.scans.size(), 3u);
  EXPECT_EQ(total.decoded, total.points);
  EXPECT_EQ(total.within_1cm, total.points);
  EXPECT_LT(total.worst_m, 0.005);
  EXPECT_NEAR(report.firing_step_deg, 0.18, 0.002);
  // The fitted cones are the generating ones.
  for (int k = 0; k < 64; ++k) {
    EXPECT_NEAR(report.lasers[static_cast<std::size_t>(k)].vert_correction_rad, (2.0 - 26.8 * k / 63.0) * M_PI / 180.0, 1e-5);
    EXPECT_NEAR(report.lasers[static_cast<std::size_t>(k)].vert_offset_m, k < 32 ? 0.21 : 0.11, 1e-3);
  }
  // Points of one firing share it: about as many packets as the real sensor's.
  EXPECT_LT(total.packets, 3u * 2000u / 6u * 13u / 10u);
  EXPECT_TRUE(std::filesystem::exists(report.calibration));
  // No motion to undo: the fit finds none.
  for (const auto& scan : report.scans) EXPECT_LT(scan.motion.T_start_end.translation().norm(), 1e-3);
}

Eigen::Isometry3d known_motion(double scale = 1.0) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();  // ~8 m/s forward, a little sideways and up; roll and pitch
  T.linear() = (Eigen::AngleAxisd(0.0006 * scale, Eigen::Vector3d::UnitX()) * Eigen::AngleAxisd(-0.0011 * scale, Eigen::Vector3d::UnitY()))
                   .toRotationMatrix();
  T.translation() = scale * Eigen::Vector3d(0.83, 0.05, 0.02);
  return T;
}

TEST(Kitti2Pcap, MotionCompensatedScanGivesBackItsMotionAndPoints) {
  const auto dir = temp_dir("moving");
  const Eigen::Isometry3d motion = known_motion();
  write_synthetic_scans(dir, 2, motion);
  ConvertConfig config;
  config.velodyne_dir = dir / "velodyne";
  config.pcap = dir / "moving.pcap";
  const ConvertReport report = convert(config);
  const ScanReport total = report.total();
  ASSERT_EQ(report.scans.size(), 2u);
  for (const auto& scan : report.scans) {
    EXPECT_LT((scan.motion.T_start_end.translation() - motion.translation()).norm(), 0.002) << scan.motion.T_start_end.translation().transpose();
    EXPECT_LT(Eigen::AngleAxisd(scan.motion.T_start_end.rotation().transpose() * motion.rotation()).angle(), 3e-5);
    EXPECT_GT(scan.motion.rms_before_m, 0.005);
    EXPECT_LT(scan.motion.rms_after_m, 0.001);
  }
  // Deskewed with that motion, the decoded points are the compensated ones. Next to the seam
  // behind the sensor a few points cannot be written: compensated as fired at one end of the
  // sweep, their laser (rotational correction) fires them at the other; they are counted.
  const std::size_t seam = total.unplaced[static_cast<std::size_t>(Unplaced::kSeam)];
  EXPECT_EQ(total.decoded + seam, total.points);
  EXPECT_LT(seam, total.points / 2000);
  EXPECT_EQ(total.within_1cm, total.decoded);
  EXPECT_LT(total.worst_m, 0.01);
  EXPECT_LT(total.worst_fraction_error, 1e-6);
  // As decoded they are not: the compensation is up to ~0.4 m.
  EXPECT_GT(total.raw_worst_m, 0.3);
  EXPECT_LT(total.raw_within_2cm, total.points / 2);
  // The motion file holds one line per scan, the fitted T_start_end.
  std::ifstream in(report.motion);
  std::string line;
  int lines = 0;
  while (std::getline(in, line)) lines += !line.empty() && line[0] != '#';
  EXPECT_EQ(lines, 2);
}

TEST(Kitti2Pcap, NoRedistortWritesThePointsAsCompensated) {
  const auto dir = temp_dir("compensated");
  // (A slow sweep: at full speed the compensated floor fits no cone, and the calibration is refused.)
  kitti::write_velodyne_bin(dir / "velodyne" / "000000.bin", synthetic_scan(0, known_motion(0.2)));
  ConvertConfig config;
  config.velodyne_dir = dir / "velodyne";
  config.pcap = dir / "compensated.pcap";
  config.redistort = false;
  const ConvertReport report = convert(config);
  const ScanReport total = report.total();
  // No motion is applied either way, so decoded and deskewed are the same, and the
  // compensated points leave their cones: some cannot share firings or are placed off.
  EXPECT_TRUE(report.motion_fit.scans.empty());
  EXPECT_EQ(total.raw_within_2cm, total.within_2cm);
  EXPECT_DOUBLE_EQ(total.raw_worst_m, total.worst_m);
  EXPECT_TRUE(report.scans[0].motion.T_start_end.isApprox(Eigen::Isometry3d::Identity()));
  EXPECT_LT(total.within_1cm, total.decoded);
}

TEST(Kitti2Pcap, RefusesWhatIsNotAKittiScan) {
  const auto dir = temp_dir("bad");
  ConvertConfig config;
  config.velodyne_dir = dir / "velodyne";
  config.pcap = dir / "bad.pcap";
  EXPECT_THROW(convert(config), std::invalid_argument);  // no scans
  std::vector<kitti::KittiPoint> one_line(500);
  for (std::size_t i = 0; i < one_line.size(); ++i) {
    const double a = 0.01 + 0.7 * static_cast<double>(i) * M_PI / 180.0;
    one_line[i] = {static_cast<float>(10 * std::cos(a)), static_cast<float>(10 * std::sin(a)), -1.0F, 0.5F};
  }
  kitti::write_velodyne_bin(dir / "velodyne" / "000000.bin", one_line);
  try {
    convert(config);
    FAIL() << "a one-line scan was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("64"), std::string::npos) << e.what();
  }
  // A truncated .bin is refused, naming the file.
  {
    std::ofstream out(dir / "velodyne" / "000000.bin", std::ios::binary | std::ios::trunc);
    out << "seventeen bytes!!";
  }
  try {
    convert(config);
    FAIL() << "a truncated scan was accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("000000.bin"), std::string::npos) << e.what();
  }
  // Poses without the calibration that puts them in the LiDAR frame, and too few stamps.
  write_synthetic_scans(dir, 2);
  {
    std::ofstream poses(dir / "poses.txt");
    poses << "1 0 0 0 0 1 0 0 0 0 1 0\n1 0 0 0 0 1 0 0 0 0 1 0.8\n";
    std::ofstream times(dir / "times.txt");
    times << "0.0\n";
  }
  config.poses_file = dir / "poses.txt";
  EXPECT_THROW(convert(config), std::invalid_argument);
  config.poses_file.clear();
  config.times_file = dir / "times.txt";
  try {
    convert(config);
    FAIL() << "a times.txt with one stamp for two scans was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("times.txt"), std::string::npos) << e.what();
  }
}

TEST(Kitti2Pcap, RealSemanticKittiScansRoundTrip) {
  SALOAM_REQUIRE_DATA(sequence, "semantickitti_seq00/sequences/00/velodyne/000000.bin");
  const auto root = sequence.parent_path().parent_path();
  const auto dir = temp_dir("real");
  ConvertConfig config;
  config.velodyne_dir = root / "velodyne";
  config.labels_dir = root / "labels";
  config.times_file = root / "times.txt";
  config.poses_file = root / "poses.txt";
  config.calib_file = root / "calib.txt";
  config.pcap = dir / "seq00.pcap";
  const ConvertReport report = convert(config);
  const ScanReport total = report.total();
  ASSERT_EQ(report.scans.size(), 6u);
  const double share_2cm = static_cast<double>(total.within_2cm) / static_cast<double>(total.points);
  const double share_5cm = static_cast<double>(total.within_5cm) / static_cast<double>(total.points);
  std::printf("real KITTI-00 scans 0-5: %zu points, %zu written, %.2f %% within 2 cm, %.2f %% within 5 cm, worst %.3f m\n",
              total.points, total.written, 100 * share_2cm, 100 * share_5cm, total.worst_m);
  // Every point is written except those far off their laser's beam, and each is reported.
  std::size_t unplaced = 0;
  for (std::size_t n : total.unplaced) unplaced += n;
  EXPECT_EQ(total.written + unplaced, total.points);
  EXPECT_EQ(total.decoded, total.written);
  EXPECT_EQ(total.written + total.unplaced[static_cast<std::size_t>(Unplaced::kSeam)], total.points);
  // The target: at least 99 % within 2 cm once deskewed with the fitted motion. Measured
  // (BENCHMARK.md): 99.993 % of all points (49 not placed at the seam), every decoded point
  // within 2 cm (worst 0.012 m) once the 5 at KITTI's line boundary go to their laser.
  EXPECT_GT(share_2cm, 0.9995);
  EXPECT_GT(share_5cm, 0.9995);
  EXPECT_EQ(total.within_2cm, total.decoded);
  EXPECT_LT(total.worst_m, 0.02);
  EXPECT_LE(report.relined_points, 20u);
  EXPECT_LE(total.unplaced[static_cast<std::size_t>(Unplaced::kSeam)], 100u);
  // Not deskewed, the decoded points are where the sensor saw them: the compensation is
  // ~0.4 m at the seam.
  EXPECT_LT(static_cast<double>(total.raw_within_2cm) / static_cast<double>(total.points), 0.10);
  EXPECT_GT(total.raw_worst_m, 0.35);
  // The sweeps' motion: KITTI's compensation used ~8.3 m/s forward (0.83 m per 0.1 s sweep).
  for (const auto& scan : report.scans) {
    EXPECT_NEAR(scan.motion.T_start_end.translation().x(), 0.828, 0.01);
    // The yaw from poses.txt, scaled as the translation: 0.118 deg per frame -> 0.114 per sweep.
    const Eigen::Matrix3d R = scan.motion.T_start_end.rotation();
    EXPECT_NEAR(std::atan2(R(1, 0), R(0, 0)) * 180.0 / M_PI, 0.114, 0.002);
    EXPECT_LT(scan.motion.rms_after_m, 0.001);
    EXPECT_GT(scan.motion.rms_before_m, 0.02);
  }
  EXPECT_EQ(total.unplaced[0] + total.unplaced[1] + total.unplaced[2], 0u);  // range, residual, extra line
  // The sidecar carries SemanticKITTI's labels for the written points, class by class.
  sim::LabelSidecarReader sidecar(report.sidecar);
  for (std::size_t s = 0; s < 6; ++s) {
    const auto scan = sidecar.next();
    ASSERT_TRUE(scan);
    EXPECT_EQ(scan->labels.size(), report.scans[s].decoded);
    if (!report.scans[s].labelled) continue;
    char name[32];
    std::snprintf(name, sizeof(name), "%06zu", s);
    const auto kitti_labels = kitti::read_label_file(root / "labels" / (std::string(name) + ".label"),
                                                     report.scans[s].points);
    std::map<std::uint32_t, long> balance;
    for (std::uint32_t l : kitti_labels) ++balance[l];
    for (std::uint32_t l : scan->labels) --balance[l];
    long missing = 0;
    for (const auto& [label, n] : balance) {
      EXPECT_GE(n, 0) << "label " << label << " appears more often than in SemanticKITTI";
      missing += n;
    }
    EXPECT_EQ(static_cast<std::size_t>(missing), report.scans[s].points - report.scans[s].decoded);
  }
}

}  // namespace
}  // namespace saloam::kitti2pcap
