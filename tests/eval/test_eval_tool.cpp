// saloam-eval end to end: the binary on trajectory files, its JSON (every key, same figures as
// the library), its PNG (signature and size), and its refusals.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <fstream>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/eval/evaluation.hpp"
#include "core/trajectory/kitti_io.hpp"
#include "core/trajectory/tum_io.hpp"
#include "tests/support/child_process.hpp"
#include "tests/support/test_data.hpp"

namespace saloam::eval {
namespace {

using nlohmann::json;
using trajectory::Trajectory;

using ToolRun = test::ShellResult;

ToolRun run_tool(const std::string& arguments) {
  return test::run_shell(fmt::format("'{}' {}", test::bin_file("saloam-eval").string(), arguments));
}

// Width and height from a PNG's IHDR chunk (bytes 16..23, big endian); 0 x 0 if not a PNG.
std::pair<std::uint32_t, std::uint32_t> png_size(const std::filesystem::path& path) {
  std::ifstream file(path, std::ios::binary);
  unsigned char header[24] = {};
  file.read(reinterpret_cast<char*>(header), sizeof header);
  static constexpr unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (!file || !std::equal(kSignature, kSignature + 8, header)) return {0, 0};
  const auto be32 = [&](int at) {
    return (std::uint32_t{header[at]} << 24) | (std::uint32_t{header[at + 1]} << 16) |
           (std::uint32_t{header[at + 2]} << 8) | std::uint32_t{header[at + 3]};
  };
  return {be32(16), be32(20)};
}

class EvalTool : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           (std::string("saloam_eval_tool_") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    // A 1.3 km loop-ish drive in the camera frame (forward = z), and an estimate drifting in
    // yaw and scale, 10 Hz.
    ref_.frame = est_.frame = trajectory::SensorFrame::kCamera;
    ref_.has_stamps = est_.has_stamps = true;
    Eigen::Isometry3d T_ref = Eigen::Isometry3d::Identity(), T_est = Eigen::Isometry3d::Identity();
    for (int i = 0; i < 1300; ++i) {
      ref_.poses.push_back({i * 100'000'000LL, T_ref});
      est_.poses.push_back({i * 100'000'000LL, T_est});
      Eigen::Isometry3d step = Eigen::Isometry3d::Identity();
      step.translation() = Eigen::Vector3d(0.0, 0.0, 1.0);
      step.linear() = Eigen::AngleAxisd(0.006 * std::sin(0.004 * i), Eigen::Vector3d::UnitY()).toRotationMatrix();
      T_ref = T_ref * step;
      step.translation() *= 1.004;
      step.linear() = step.linear() * Eigen::AngleAxisd(1e-4, Eigen::Vector3d::UnitY()).toRotationMatrix();
      T_est = T_est * step;
    }
    trajectory::write_kitti_poses(ref_, dir_ / "gt.txt");
    trajectory::write_kitti_poses(est_, dir_ / "est.txt");
    trajectory::write_kitti_times(ref_, dir_ / "times.txt");
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string path(const char* name) const { return fmt::format("'{}'", (dir_ / name).string()); }

  std::filesystem::path dir_;
  Trajectory ref_, est_;
};

TEST_F(EvalTool, WritesTableJsonAndPlot) {
  const ToolRun run =
      run_tool(fmt::format("--ref {} --est {} --align se3 --rpe-delta 10 --all-pairs --json {} --plot {} "
                           "--plot-size 900x500",
                           path("gt.txt"), path("est.txt"), path("out.json"), path("out.png")));
  ASSERT_EQ(run.status, 0) << run.output;
  for (const char* part : {"APE translation (m)", "RPE rotation (deg)", "KITTI relative error", "t_err"}) {
    EXPECT_NE(run.output.find(part), std::string::npos) << part << "\n" << run.output;
  }
  std::ifstream json_file(dir_ / "out.json");
  const json out = json::parse(json_file);
  for (const char* key : {"reference", "estimate", "association", "alignment", "ape", "rpe", "kitti", "runtime_s"}) {
    EXPECT_TRUE(out.contains(key)) << key;
  }
  for (const char* part : {"translation_m", "rotation_deg"}) {
    for (const char* stat : {"rmse", "mean", "median", "std", "min", "max", "sse", "count"}) {
      EXPECT_TRUE(out["ape"][part].contains(stat)) << part << " " << stat;
      EXPECT_TRUE(out["rpe"][part].contains(stat)) << part << " " << stat;
    }
  }
  for (const char* key : {"t_err_percent", "r_err_deg_per_100m", "segments", "per_length"}) {
    EXPECT_TRUE(out["kitti"].contains(key)) << key;
  }
  EXPECT_EQ(out["alignment"]["rotation"].size(), 3U);
  EXPECT_EQ(out["rpe"]["pairs"].get<std::size_t>(), 1290U);  // all pairs (i, i + 10) of 1300 poses

  // The figures are the library's for the same files and options.
  EvaluationConfig config;
  config.alignment = Alignment::kSE3;
  config.rpe.delta = 10;
  config.rpe.all_pairs = true;
  const Evaluation expected =
      evaluate(trajectory::read_kitti_poses(dir_ / "gt.txt"), trajectory::read_kitti_poses(dir_ / "est.txt"), config);
  EXPECT_DOUBLE_EQ(out["ape"]["translation_m"]["rmse"].get<double>(), expected.ape.translation_m.rmse);
  EXPECT_DOUBLE_EQ(out["rpe"]["rotation_deg"]["max"].get<double>(), expected.rpe.rotation_deg.max);
  EXPECT_DOUBLE_EQ(out["kitti"]["t_err_percent"].get<double>(), expected.kitti->t_err_percent);
  EXPECT_GT(expected.kitti->t_err_percent, 0.1);  // the estimate really drifts

  EXPECT_GT(std::filesystem::file_size(dir_ / "out.png"), 10'000U);
  EXPECT_EQ(png_size(dir_ / "out.png"), (std::pair<std::uint32_t, std::uint32_t>{900, 500}));
}

TEST_F(EvalTool, ConvertsFramesAndAssociatesTumByTime) {
  // The estimate as a LiDAR-frame TUM file; with --calib it is brought back to the camera frame.
  const std::string calib =
      "Tr: 4.276802385584e-04 -9.999672484946e-01 -8.084491683471e-03 -1.198459927713e-02 -7.210626507497e-03 "
      "8.081198471645e-03 -9.999413164504e-01 -5.403984729748e-02 9.999738645903e-01 4.859485810390e-04 "
      "-7.206933692422e-03 -2.921968648686e-01\n";
  std::ofstream(dir_ / "calib.txt") << calib;
  const auto T_cam_lidar = trajectory::read_kitti_calib(dir_ / "calib.txt");
  trajectory::write_tum(trajectory::to_frame(est_, trajectory::SensorFrame::kLidar, T_cam_lidar), dir_ / "est.tum");

  ToolRun run = run_tool(fmt::format("--ref {} --est {} --json {}", path("gt.txt"), path("est.tum"), path("out.json")));
  EXPECT_NE(run.status, 0);
  EXPECT_NE(run.output.find("--calib"), std::string::npos) << run.output;
  // Without the reference's times.txt only index association is possible (auto picks it) ...
  run = run_tool(fmt::format("--ref {} --est {} --calib {}", path("gt.txt"), path("est.tum"), path("calib.txt")));
  EXPECT_EQ(run.status, 0) << run.output;
  EXPECT_NE(run.output.find("by index"), std::string::npos) << run.output;
  run = run_tool(
      fmt::format("--ref {} --est {} --calib {} --associate time", path("gt.txt"), path("est.tum"), path("calib.txt")));
  EXPECT_EQ(run.status, 1);
  EXPECT_NE(run.output.find("times.txt"), std::string::npos) << run.output;
  // ... with it, auto associates by time.
  run = run_tool(fmt::format("--ref {} --ref-times {} --est {} --calib {} --json {}", path("gt.txt"), path("times.txt"),
                             path("est.tum"), path("calib.txt"), path("out.json")));
  ASSERT_EQ(run.status, 0) << run.output;
  std::ifstream json_file(dir_ / "out.json");
  const json out = json::parse(json_file);
  EXPECT_EQ(out["association"]["method"], "time");
  EXPECT_EQ(out["association"]["pairs"].get<std::size_t>(), 1300U);
  EXPECT_EQ(out["estimate"]["format"], "tum");
  // The TUM quaternion keeps only the rotation part of Tr E Tr^-1 (KITTI's Tr is orthonormal to
  // ~1e-7), so the figures agree to about 1e-7 relative, not to the last bit.
  const Evaluation direct = evaluate(ref_, est_, {});
  const double rmse = direct.ape.translation_m.rmse;
  EXPECT_NEAR(out["ape"]["translation_m"]["rmse"].get<double>(), rmse, 1e-6 * rmse);
  EXPECT_NEAR(out["kitti"]["t_err_percent"].get<double>(), direct.kitti->t_err_percent,
              1e-6 * direct.kitti->t_err_percent);
}

TEST_F(EvalTool, RefusesBadInputWithAReason) {
  EXPECT_EQ(run_tool("--help").status, 0);
  EXPECT_NE(run_tool("--help").output.find("--rpe-unit"), std::string::npos);
  EXPECT_NE(run_tool(fmt::format("--est {}", path("est.txt"))).status, 0);  // no --ref
  std::ofstream(dir_ / "bad.txt") << "1 0 0 0 0 1 0 0 0 0 1 0\n1 0 0 0 0 1 0 0 0 0 1\n";
  ToolRun run = run_tool(fmt::format("--ref {} --est {}", path("gt.txt"), path("bad.txt")));
  EXPECT_EQ(run.status, 1);
  EXPECT_NE(run.output.find("bad.txt:2"), std::string::npos) << run.output;
  run = run_tool(fmt::format("--ref {} --est {} --format kitti", path("gt.txt"), path("bad.txt")));
  EXPECT_NE(run.output.find("found 11"), std::string::npos) << run.output;
  std::ofstream(dir_ / "short.txt") << "1 0 0 0 0 1 0 0 0 0 1 0\n1 0 0 0 0 1 0 0 0 0 1 0\n";
  run = run_tool(fmt::format("--ref {} --est {}", path("gt.txt"), path("short.txt")));
  EXPECT_EQ(run.status, 1);
  EXPECT_NE(run.output.find("as many estimated as reference poses"), std::string::npos) << run.output;
  run = run_tool(fmt::format("--ref {} --est {} --rpe-delta 5000 --rpe-unit m", path("gt.txt"), path("est.txt")));
  EXPECT_EQ(run.status, 1);
  EXPECT_NE(run.output.find("no pose pairs"), std::string::npos) << run.output;
  run = run_tool(fmt::format("--ref {} --est {} --align bogus", path("gt.txt"), path("est.txt")));
  EXPECT_NE(run.status, 0);
  // A malformed or unusable --plot-size is refused by name, before any file is written.
  for (const char* size : {"900x500junk", "0x0", "-900x500", "900", "100000x500"}) {
    run = run_tool(fmt::format("--ref {} --est {} --plot {} --plot-size {}", path("gt.txt"), path("est.txt"),
                               path("bad.png"), size));
    EXPECT_EQ(run.status, 1) << size << "\n" << run.output;
    EXPECT_NE(run.output.find("--plot-size"), std::string::npos) << size << "\n" << run.output;
    EXPECT_FALSE(std::filesystem::exists(dir_ / "bad.png")) << size;
  }
  // A JSON that cannot be written (full disk) is an error, not a silent loss.
  if (std::filesystem::exists("/dev/full")) {
    run = run_tool(fmt::format("--ref {} --est {} --json /dev/full", path("gt.txt"), path("est.txt")));
    EXPECT_EQ(run.status, 1) << run.output;
    EXPECT_NE(run.output.find("cannot write the JSON"), std::string::npos) << run.output;
  }
}

TEST_F(EvalTool, RealKittiSeq00) {
  SALOAM_REQUIRE_DATA(gt, "kitti_odometry_seq00_trajectories/KITTI_00_gt.txt");
  SALOAM_REQUIRE_DATA(orb, "kitti_odometry_seq00_trajectories/KITTI_00_ORB.txt");
  const ToolRun run = run_tool(
      fmt::format("--ref '{}' --est '{}' --align sim3 --json {}", gt.string(), orb.string(), path("orb.json")));
  ASSERT_EQ(run.status, 0) << run.output;
  std::ifstream json_file(dir_ / "orb.json");
  const json out = json::parse(json_file);
  EXPECT_EQ(out["reference"]["poses"].get<std::size_t>(), 4541U);
  EXPECT_NEAR(out["reference"]["length_m"].get<double>(), 3724.0, 1.0);
  // Stereo ORB-SLAM2 on KITTI 00: about 0.7 % and 0.25 deg/100 m (its paper's figures).
  EXPECT_NEAR(out["kitti"]["t_err_percent"].get<double>(), 0.70, 0.05);
  EXPECT_NEAR(out["kitti"]["r_err_deg_per_100m"].get<double>(), 0.25, 0.03);
}

}  // namespace
}  // namespace saloam::eval
