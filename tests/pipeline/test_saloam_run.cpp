// saloam-run end to end on the six real KITTI scans: outputs, per-frame motion against the
// stereo trajectories (loose: the KITTI ground truth there is an interpolation), determinism,
// and clear refusals of bad input.

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "core/map/map_export.hpp"
#include "core/trajectory/kitti_io.hpp"
#include "core/trajectory/tum_io.hpp"
#include "tests/support/child_process.hpp"
#include "tests/support/test_data.hpp"

namespace saloam {
namespace {

const char* kSequence = "semantickitti_seq00/sequences/00";

using Command = test::ShellResult;

Command run(const std::string& arguments) { return test::run_shell(test::bin_file("saloam-run").string() + " " + arguments); }

std::filesystem::path out_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("saloam_test_run_" + std::to_string(::getpid()) + "_" + name);
  std::filesystem::remove_all(dir);
  return dir;
}

std::string slurp(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The six frames' steps: stereo VO (ORB-SLAM2, S-PTAM) and LiDAR ICP give 0.67-0.76 m and
// 0.16-0.27 deg per frame here.
void expect_stereo_like_steps(const std::filesystem::path& tum) {
  const auto poses = trajectory::read_tum(tum);
  ASSERT_EQ(poses.size(), 6U);
  for (std::size_t k = 1; k < poses.size(); ++k) {
    const Eigen::Isometry3d step = poses.poses[k - 1].T_world_sensor.inverse() * poses.poses[k].T_world_sensor;
    EXPECT_GT(step.translation().x(), 0.60) << "frame " << k;
    EXPECT_LT(step.translation().x(), 0.82) << "frame " << k;
    EXPECT_LT(Eigen::AngleAxisd(step.rotation()).angle() * 180.0 / 3.14159265358979, 0.45) << "frame " << k;
  }
}

TEST(SaloamRun, GeometricModeOnTheRealScans) {
  SALOAM_REQUIRE_DATA(dir, kSequence);
  const auto out = out_dir("geometric");
  const Command c = run("--kitti " + dir.string() + " --mode geometric --labels none --quiet --out " + out.string());
  ASSERT_EQ(c.status, 0) << c.output;
  EXPECT_NE(c.output.find("6 scans"), std::string::npos) << c.output;
  EXPECT_NE(c.output.find("scans/s"), std::string::npos);
  EXPECT_NE(c.output.find("RSS"), std::string::npos);
  // What filter 1 kept and why it dropped the rest: KITTI's returns within 5 m of the sensor
  // (the ego-vehicle gate) and none for labels (there are none).
  EXPECT_NE(c.output.find("filter 1: kept "), std::string::npos) << c.output;
  EXPECT_NE(c.output.find("; dropped too close "), std::string::npos) << c.output;
  EXPECT_EQ(c.output.find("unlabeled"), std::string::npos) << c.output;
  EXPECT_EQ(c.output.find("most poses are degenerate"), std::string::npos) << c.output;
  const auto summary = nlohmann::json::parse(std::ifstream(out / "summary.json"));
  EXPECT_GT(summary["filter_kept_percent"].get<double>(), 50.0);
  EXPECT_LT(summary["filter_kept_percent"].get<double>(), 100.0);
  EXPECT_GT(summary["filter_dropped_percent"]["too close"].get<double>(), 0.0);
  EXPECT_EQ(summary["filter_dropped_percent"]["unlabeled"].get<double>(), 0.0);
  for (const char* file : {"poses.tum", "mapped.tum", "poses_kitti.txt", "mapped_kitti.txt", "timings.csv",
                           "summary.json", "map.pcd", "map.ply"}) {
    EXPECT_TRUE(std::filesystem::exists(out / file)) << file;
  }
  expect_stereo_like_steps(out / "mapped.tum");
  // The camera-frame file is the same trajectory seen through calib.txt's Tr: z forward.
  const auto camera = trajectory::read_kitti_poses(out / "mapped_kitti.txt");
  ASSERT_EQ(camera.size(), 6U);
  EXPECT_GT(camera.poses.back().T_world_sensor.translation().z(), 3.0);
  // 6 scans plus the header line; the map has points with the geometric mode's single group.
  std::ifstream timings(out / "timings.csv");
  std::size_t lines = 0;
  for (std::string line; std::getline(timings, line);) ++lines;
  EXPECT_EQ(lines, 7U);
  const auto map = map::read_map(out / "map.ply");
  EXPECT_GT(map.size(), 5000U);
  for (const auto& p : map) EXPECT_EQ(p.point.group, semantic::LabelGroup::kInvalid);
  std::filesystem::remove_all(out);
}

TEST(SaloamRun, SemanticModeWithGroundTruthLabelsIsDeterministic) {
  SALOAM_REQUIRE_DATA(dir, kSequence);
  const auto a = out_dir("semantic_a");
  const auto b = out_dir("semantic_b");
  // Frames 0-1 have ground-truth labels.
  const std::string args = "--kitti " + dir.string() + " --mode semantic --labels gt --count 2 --quiet --out ";
  const Command first = run(args + a.string());
  const Command second = run(args + b.string());
  ASSERT_EQ(first.status, 0) << first.output;
  ASSERT_EQ(second.status, 0) << second.output;
  EXPECT_EQ(slurp(a / "poses.tum"), slurp(b / "poses.tum"));
  EXPECT_EQ(slurp(a / "mapped.tum"), slurp(b / "mapped.tum"));
  EXPECT_EQ(slurp(a / "map.pcd"), slurp(b / "map.pcd"));
  EXPECT_NE(first.output.find("ghost points"), std::string::npos);  // ground truth was given
  const auto poses = trajectory::read_tum(a / "mapped.tum");
  ASSERT_EQ(poses.size(), 2U);
  EXPECT_NEAR(poses.poses[1].T_world_sensor.translation().x(), 0.7, 0.1);
  std::filesystem::remove_all(a);
  std::filesystem::remove_all(b);
}

TEST(SaloamRun, SemanticModeWithRuleLabelsOnTheRealScans) {
  SALOAM_REQUIRE_DATA(dir, kSequence);
  const auto out = out_dir("rules");
  const Command c = run("--kitti " + dir.string() + " --mode semantic --labels rules --quiet --out " + out.string());
  ASSERT_EQ(c.status, 0) << c.output;
  EXPECT_NE(c.output.find("labels rules"), std::string::npos) << c.output;
  // Frames 0-1 have ground truth, so ghosts are counted even though the labeller labels.
  EXPECT_NE(c.output.find("ghost points"), std::string::npos) << c.output;
  expect_stereo_like_steps(out / "mapped.tum");
  // The labeller ran on every scan (its time is a stage) and the map holds several label groups.
  std::ifstream timings(out / "timings.csv");
  std::string line;
  std::getline(timings, line);
  ASSERT_EQ(line.rfind("index,sequence,stamp_ns,pose_status,odometry_status,mapping_status,degenerate_axes,labels_ms", 0), 0U);
  std::size_t labelled = 0;
  while (std::getline(timings, line)) {
    std::stringstream fields(line);
    std::string field;
    for (int i = 0; i < 8; ++i) std::getline(fields, field, ',');
    labelled += std::stod(field) > 0.0;
  }
  EXPECT_EQ(labelled, 6U);
  const auto map = map::read_map(out / "map.ply");
  std::set<semantic::LabelGroup> groups;
  for (const auto& p : map) groups.insert(p.point.group);
  EXPECT_GE(groups.size(), 3U);
  EXPECT_EQ(groups.count(semantic::LabelGroup::kInvalid), 0U);
  std::filesystem::remove_all(out);
}

TEST(SaloamRun, RefusesBadInputWithAClearMessage) {
  SALOAM_REQUIRE_DATA(dir, kSequence);
  SALOAM_REQUIRE_DATA(hdl32e, "pcap_hdl32e_veloview/monterey-first-100-packets.pcap");
  SALOAM_REQUIRE_DATA(calib64, "calib_ros_velodyne/64e_utexas.yaml");
  const auto out = out_dir("bad");
  const struct {
    std::string args;
    std::string message;
  } cases[] = {
      // Another sensor's capture (an HDL-32E read as an HDL-64E): no scan, and why.
      {"--pcap " + hdl32e.string() + " --calib " + calib64.string() + " --model hdl64e-s2 --quiet --out " +
           out.string(),
       "gave no scans: none decoded as hdl64e-s2: is --model the sensor's?"},
      {"--out " + out.string(), "exactly one of --kitti and --pcap"},
      {"--kitti " + dir.string() + " --mode fancy --out " + out.string(), "'fancy' is not semantic or geometric"},
      {"--kitti " + dir.string() + " --labels learned --out " + out.string(), "'learned' is not gt, rules or none"},
      {"--kitti " + dir.string() + " --pipeline fast --out " + out.string(), "'fast' is not lockstep or realtime"},
      {"--kitti " + dir.string() + " --labels gt --quiet --out " + out.string(),
       "4 of the 6 scans have no label file, the first " + (dir / "labels" / "000002.label").string()},
      {"--kitti " + dir.string() + " --first 9 --out " + out.string(), "--first 9 but the sequence has 6 scans"},
      {"--kitti " + (dir / "velodyne").string() + " --out " + out.string(), "no velodyne/ folder"},
      {"--kitti " + dir.string() + " --map-format xyz --out " + out.string(), "'xyz' is not pcd, ply, both or none"},
  };
  for (const auto& c : cases) {
    const Command result = run(c.args);
    EXPECT_NE(result.status, 0) << c.args;
    EXPECT_NE(result.output.find(c.message), std::string::npos) << c.args << "\n" << result.output;
  }
  const Command help = run("--help");
  EXPECT_EQ(help.status, 0);
  EXPECT_NE(help.output.find("--kitti"), std::string::npos);
  std::filesystem::remove_all(out);
}

}  // namespace
}  // namespace saloam
