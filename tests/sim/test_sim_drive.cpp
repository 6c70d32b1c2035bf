// Whole simulated drives, decoded again by the pipeline's own pcap source, decoder and scan
// assembler: the output is a function of the seed and options (bytes, whatever the thread
// count), every decoded point has a label, road users carry moving ids exactly while they
// move, and the ground-truth pose at each point's own firing time puts a pole back where
// it stands (the motion distortion in the packets is the path's), while one pose per scan
// does not.

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iterator>
#include <map>

#include "core/kitti/kitti_scan.hpp"
#include "core/trajectory/kitti_io.hpp"
#include "core/trajectory/tum_io.hpp"
#include "drivers/source/pcap_source.hpp"
#include "drivers/velodyne/decoder.hpp"
#include "drivers/velodyne/scan_assembler.hpp"
#include "tools/sim/output/label_sidecar.hpp"
#include "tools/sim/simulator.hpp"

namespace saloam::sim {
namespace {

struct SimRun {
  std::filesystem::path dir;
  OutputConfig output;
  SimulationSummary summary;
};

SimRun simulate(const SimulatorConfig& config, const std::string& name, bool semantic_kitti = false) {
  SimRun run;
  run.dir = std::filesystem::temp_directory_path() / ("saloam_sim_drive_" + name);
  std::filesystem::remove_all(run.dir);
  std::filesystem::create_directories(run.dir);
  run.output.pcap = run.dir / "drive.pcap";
  run.output.scans.labels = run.dir / "drive.labels";
  run.output.scans.gt_kitti = run.dir / "gt_kitti.txt";
  run.output.scans.gt_tum = run.dir / "gt_tum.txt";
  if (semantic_kitti) run.output.scans.semantic_kitti_dir = run.dir / "semantic_kitti";
  run.summary = DriveSimulator(config).run(run.output);
  return run;
}

std::string bytes_of(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

struct DecodedDrive {
  std::vector<Scan> scans;
  std::vector<std::int64_t> capture_minus_stamp_ns;  // per packet
};

DecodedDrive decode(const SimRun& run, const SimulatorConfig& config) {
  DecodedDrive out;
  velodyne::PacketCounters counters;
  source::PcapSourceConfig pcap_config;
  pcap_config.path = run.output.pcap;
  source::PcapSource source(pcap_config, counters);
  const Sensor sensor(config.sensor);
  velodyne::Decoder decoder(config.sensor.model, config.sensor.return_mode, sensor.calibration());
  velodyne::ScanAssemblerConfig assembler_config;
  assembler_config.cut_azimuth_cdeg = config.cut_azimuth_cdeg;
  velodyne::ScanAssembler assembler(assembler_config, [&](Scan&& s) { out.scans.push_back(std::move(s)); });
  velodyne::RawPacket raw;
  auto decoded = std::make_unique<velodyne::DecodedPacket>();
  std::int64_t hours = 0;
  std::uint32_t last_us = 0;
  while (source.read(raw, std::chrono::milliseconds(0)) == source::ReadResult::kPacket) {
    EXPECT_EQ(decoder.decode(raw, *decoded, counters), velodyne::PacketStatus::kAccepted);
    if (decoded->device_stamp_us < last_us) ++hours;
    last_us = decoded->device_stamp_us;
    const std::int64_t device_ns = (hours * 3'600'000'000LL + decoded->device_stamp_us) * 1000;
    out.capture_minus_stamp_ns.push_back(raw.host_stamp_ns - run.output.epoch_hour_ns - device_ns);
    assembler.push(*decoded, counters);
  }
  assembler.finish();
  return out;
}

SimulatorConfig short_demo() {
  SimulatorConfig config;
  config.scene.duration_s = 2.6;
  return config;
}

TEST(SimDrive, SameSeedAndOptionsGiveTheSameBytesWithAnyThreadCount) {
  const SimulatorConfig config = short_demo();
  const SimRun a = simulate(config, "det_a");
  const SimRun b = simulate(config, "det_b");
  SimulatorConfig one_thread = config;
  one_thread.threads = 1;
  const SimRun c = simulate(one_thread, "det_c");
  for (const auto& file : {"drive.pcap", "drive.labels", "gt_kitti.txt", "gt_tum.txt"}) {
    const std::string reference = bytes_of(a.dir / file);
    EXPECT_GT(reference.size(), 100u) << file;
    EXPECT_EQ(reference, bytes_of(b.dir / file)) << file << " differs between two runs";
    EXPECT_EQ(reference, bytes_of(c.dir / file)) << file << " differs with one thread";
  }
  SimulatorConfig other = config;
  other.scene.seed = 2;
  const SimRun d = simulate(other, "det_d");
  EXPECT_NE(bytes_of(a.dir / "drive.labels"), bytes_of(d.dir / "drive.labels"));
}

TEST(SimDrive, EveryDecodedPointHasItsLabelAndMovingUsersCarryMovingIds) {
  const SimulatorConfig config = short_demo();
  const SimRun run = simulate(config, "labels", true);
  const DecodedDrive drive = decode(run, config);
  // Capture time = the packet's device timestamp.
  ASSERT_EQ(drive.capture_minus_stamp_ns.size(), run.summary.packets);
  for (std::int64_t d : drive.capture_minus_stamp_ns) ASSERT_EQ(d, 0);
  LabelSidecarReader sidecar(run.output.scans.labels);
  EXPECT_EQ(sidecar.header().cut_azimuth_cdeg, config.cut_azimuth_cdeg);
  ASSERT_GE(drive.scans.size(), 20u);
  const Scene scene(config.scene);
  const Sensor sensor(config.sensor);
  std::map<std::uint16_t, const Actor*> by_instance;
  for (const auto& a : scene.actors()) by_instance[a.instance] = &a;
  std::uint64_t moving = 0, actor_points = 0;
  for (const Scan& scan : drive.scans) {
    const auto labels = sidecar.next();
    ASSERT_TRUE(labels) << "the sidecar ends before scan " << scan.sequence;
    ASSERT_EQ(labels->sequence, scan.sequence);
    ASSERT_EQ(labels->labels.size(), scan.points.size()) << "scan " << scan.sequence;
    for (std::size_t i = 0; i < scan.points.size(); ++i) {
      const std::uint32_t label = labels->labels[i];
      ASSERT_NE(label::semantic_of(label), label::kUnlabeled) << "scan " << scan.sequence << " point " << i;
      const auto it = by_instance.find(label::instance_of(label));
      if (it == by_instance.end()) {
        ASSERT_FALSE(label::is_moving(label::semantic_of(label)));
        continue;
      }
      // A road user's point: moving id exactly while it moves at the point's firing time.
      const double t = scene.start_s() + 1e-9 * static_cast<double>(scan.device_stamp_ns + scan.points[i].time_offset_ns -
                                                                   sensor.firing_ns(0, 0));
      const double speed = it->second->speed(t);
      if (std::abs(speed - 0.15) < 0.05) continue;  // at the threshold
      ++actor_points;
      const std::uint16_t semantic = label::semantic_of(label);
      EXPECT_EQ(label::is_moving(semantic), speed > 0.15) << it->second->role << " at " << speed << " m/s";
      moving += label::is_moving(semantic);
    }
  }
  EXPECT_FALSE(sidecar.next()) << "the sidecar has more scans than the capture";
  EXPECT_GT(moving, 1000u);
  EXPECT_GT(actor_points, moving);  // parked cars and the waiting queue are static
  // Ground truth: one pose per scan at its last firing, the first one the identity.
  const auto tum = trajectory::read_tum(run.output.scans.gt_tum);
  ASSERT_EQ(tum.size(), drive.scans.size());
  for (std::size_t i = 0; i < tum.size(); ++i) {
    EXPECT_EQ(tum.poses[i].stamp_ns, drive.scans[i].device_stamp_ns + drive.scans[i].duration_ns);
  }
  EXPECT_LT((tum.poses.front().T_world_sensor.matrix() - Eigen::Matrix4d::Identity()).norm(), 1e-9);
  EXPECT_EQ(trajectory::read_kitti_poses(run.output.scans.gt_kitti).size(), tum.size());
  // The SemanticKITTI folders hold the same decoded points and labels, scan by scan.
  const auto kitti_dir = run.output.scans.semantic_kitti_dir;
  EXPECT_EQ(trajectory::read_kitti_poses(kitti_dir / "poses.txt", kitti_dir / "times.txt").size(), drive.scans.size());
  LabelSidecarReader again(run.output.scans.labels);
  for (std::size_t k = 0; k < drive.scans.size(); ++k) {
    char name[32];
    std::snprintf(name, sizeof(name), "%06zu", k);
    const auto points = kitti::read_velodyne_bin(kitti_dir / "velodyne" / (std::string(name) + ".bin"));
    ASSERT_EQ(points.size(), drive.scans[k].points.size());
    EXPECT_EQ(points.front().x_m, drive.scans[k].points.front().x_m);
    EXPECT_EQ(kitti::read_label_file(kitti_dir / "labels" / (std::string(name) + ".label"), points.size()), again.next()->labels);
  }
}

// Every scan of a capture lines up with the sidecar and has labels everywhere.
void expect_aligned(const SimRun& run, const SimulatorConfig& config, const DecodedDrive& drive) {
  LabelSidecarReader sidecar(run.output.scans.labels);
  for (const Scan& scan : drive.scans) {
    const auto labels = sidecar.next();
    ASSERT_TRUE(labels);
    ASSERT_EQ(labels->sequence, scan.sequence);
    ASSERT_EQ(labels->labels.size(), scan.points.size());
    for (std::uint32_t l : labels->labels) ASSERT_NE(label::semantic_of(l), label::kUnlabeled);
  }
  EXPECT_FALSE(sidecar.next());
  EXPECT_EQ(sidecar.header().flags, config.sensor.return_mode == velodyne::ReturnMode::kDual ? kSidecarFlagDualReturn : 0u);
}

TEST(SimDrive, DeviceTimeRollsOverTheHour) {
  SimulatorConfig config;
  config.scene.duration_s = 2.0;
  config.sensor.start_device_ns = 3'599'000'000'000;  // one second before the top of the hour
  const SimRun run = simulate(config, "hour");
  const DecodedDrive drive = decode(run, config);
  ASSERT_GE(drive.scans.size(), 15u);
  expect_aligned(run, config, drive);
  for (std::int64_t d : drive.capture_minus_stamp_ns) ASSERT_EQ(d, 0);
  // Stamps go on past 3600 s (unwrapped, as the assembler counts them) and stay 100 ms apart.
  const auto tum = trajectory::read_tum(run.output.scans.gt_tum);
  EXPECT_GT(tum.poses.back().stamp_ns, 3'600'000'000'000);
  for (std::size_t i = 1; i < tum.size(); ++i) EXPECT_NEAR(tum.poses[i].stamp_ns - tum.poses[i - 1].stamp_ns, 1e8, 1e6);
}

TEST(SimDrive, S3DualReturnCarriesBothReturns) {
  SimulatorConfig config;
  config.scene.duration_s = 1.5;
  config.sensor.model = velodyne::Model::kHdl64eS3;
  config.sensor.return_mode = velodyne::ReturnMode::kDual;
  const SimRun run = simulate(config, "dual");
  EXPECT_NEAR(static_cast<double>(run.summary.packets) / run.summary.simulated_s, 5787.0, 60.0);  // S3 dual: 5787 packets/s
  const DecodedDrive drive = decode(run, config);
  ASSERT_GE(drive.scans.size(), 10u);
  expect_aligned(run, config, drive);
  std::size_t last = 0, strongest = 0, duplicates = 0;
  for (const Scan& scan : drive.scans) {
    for (const auto& p : scan.points) {
      last += p.return_id == ReturnId::kLast;
      strongest += p.return_id == ReturnId::kStrongest;
      duplicates += (p.flags & kPointDuplicateReturn) != 0;
    }
  }
  EXPECT_GT(last, 100000u);
  // Most firings have one surface (the sensor repeats it); leaves and glass give two.
  EXPECT_GT(duplicates, strongest / 2);
  EXPECT_LT(duplicates, strongest);
}

TEST(SimDrive, GroundTruthAtEachFiringPutsAPoleBackWhereItStands) {
  // A winding drive past street lights, nothing else that moves.
  SimulatorConfig config;
  config.scene.path.preset = "curves";
  config.scene.duration_s = 16.0;
  config.scene.traffic_density = 0.0;
  config.scene.parked_density = 0.0;
  config.scene.tree_density = 0.0;
  const SimRun run = simulate(config, "pole");
  const DecodedDrive drive = decode(run, config);
  const Scene scene(config.scene);
  const Sensor sensor(config.sensor);
  LabelSidecarReader sidecar(run.output.scans.labels);
  // Street lights with no other pole (sign, traffic light) within 2 m: lone poles.
  std::vector<Eigen::Vector2d> poles, others;
  for (const auto& o : scene.plan().objects) {
    if (o.kind == ObjectKind::kStreetLight) poles.push_back(o.xy);
    if (o.kind == ObjectKind::kSignPost || o.kind == ObjectKind::kTrafficLight) others.push_back(o.xy);
  }
  std::erase_if(poles, [&](const Eigen::Vector2d& p) {
    return std::any_of(others.begin(), others.end(), [&](const Eigen::Vector2d& q) { return (p - q).norm() < 2.0; });
  });
  ASSERT_FALSE(poles.empty());
  const auto device_to_time = [&](std::int64_t ns) {
    return scene.start_s() + 1e-9 * static_cast<double>(ns - sensor.firing_ns(0, 0));
  };
  double sum_own = 0.0, sum_end = 0.0, worst_own = 0.0;
  std::size_t n = 0, scans_seen = 0;
  for (const Scan& scan : drive.scans) {
    const auto labels = sidecar.next();
    ASSERT_TRUE(labels);
    const Eigen::Isometry3d T_end = scene.path().pose(device_to_time(scan.device_stamp_ns + scan.duration_ns));
    std::size_t in_scan = 0;
    for (std::size_t i = 0; i < scan.points.size(); ++i) {
      const LidarPoint& p = scan.points[i];
      if (label::semantic_of(labels->labels[i]) != label::kPole || p.range_m > 40.0F) continue;
      const Eigen::Vector3d local(p.x_m, p.y_m, p.z_m);
      const Eigen::Vector3d own = scene.path().pose(device_to_time(scan.device_stamp_ns + p.time_offset_ns)) * local;
      // The pole shaft (radius 9 cm), not the arm.
      const Eigen::Vector2d* pole = nullptr;
      for (const auto& q : poles) {
        if ((own.head<2>() - q).norm() < 0.4) pole = &q;
      }
      if (!pole || own.z() - scene.roads().ground_height_m(*pole) > 5.0) continue;
      const double e_own = std::abs((own.head<2>() - *pole).norm() - 0.09);
      const double e_end = std::abs(((T_end * local).head<2>() - *pole).norm() - 0.09);
      sum_own += e_own * e_own;
      sum_end += e_end * e_end;
      worst_own = std::max(worst_own, e_own);
      ++n;
      ++in_scan;
    }
    scans_seen += in_scan > 0;
  }
  ASSERT_GT(n, 500u);
  EXPECT_GT(scans_seen, 30u);  // the poles are seen over many scans
  const double rms_own = std::sqrt(sum_own / n), rms_end = std::sqrt(sum_end / n);
  EXPECT_LT(rms_own, 0.03) << "per-firing ground truth should reproject within the 2 cm range noise";
  EXPECT_LT(worst_own, 0.15);
  EXPECT_GT(rms_end, 5.0 * rms_own) << "one pose per scan should smear the pole (motion distortion is real)";
  RecordProperty("rms_own_m", std::to_string(rms_own));
  RecordProperty("rms_scan_end_m", std::to_string(rms_end));
  std::printf("pole: %zu points in %zu scans, RMS %.4f m with the pose at each firing, %.3f m with the scan-end pose\n", n,
              scans_seen, rms_own, rms_end);
}

}  // namespace
}  // namespace saloam::sim
