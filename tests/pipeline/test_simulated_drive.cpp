// A short simulated drive (saloam-sim's default urban scene with traffic, 3 s) through
// saloam-run: the trajectory error stays under the recorded bounds in semantic mode (ground-truth
// labels from the label sidecar) and geometric mode, ghosts of moving traffic are counted against
// the sidecar's truth, both modes start at highway speed, runs are deterministic, a saloamd
// config (--config) sets the method, and a sidecar that does not fit is refused.

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/eval/evaluation.hpp"
#include "core/trajectory/tum_io.hpp"
#include "tests/support/child_process.hpp"
#include "tests/support/test_data.hpp"

namespace saloam {
namespace {

using Command = test::ShellResult;

Command run(const std::string& command_line) { return test::run_shell(command_line); }

std::string slurp(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class SimulatedDrive : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = std::filesystem::temp_directory_path() / ("saloam_test_simdrive_" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    sim_ = run(test::bin_file("saloam-sim").string() + " -o " + (dir_ / "drive.pcap").string() +
               " --duration 3 --quiet");
  }
  static void TearDownTestSuite() { std::filesystem::remove_all(dir_); }

  // Runs saloam-run on the capture `drive`.pcap into dir_ / name, whatever its exit status.
  static Command run_saloam_run(const std::string& name, const std::string& options, const std::string& drive = "drive") {
    const std::string calib = (env_source() / "config/calibration/hdl64e_s2_nominal.yaml").string();
    return run(test::bin_file("saloam-run").string() + " --pcap " + (dir_ / (drive + ".pcap")).string() + " --calib " +
               calib + " --model hdl64e-s2 --quiet --out " + (dir_ / name).string() + " " + options);
  }
  // The same, expected to succeed; returns its output folder.
  static std::filesystem::path run_pipeline(const std::string& name, const std::string& options, Command* out = nullptr,
                                            const std::string& drive = "drive") {
    const Command c = run_saloam_run(name, options, drive);
    if (out) *out = c;
    EXPECT_EQ(c.status, 0) << c.output;
    return dir_ / name;
  }
  static std::filesystem::path env_source() { return test::env_path("SALOAM_SOURCE_DIR"); }

  static eval::Evaluation evaluate(const std::filesystem::path& run_dir, const std::string& drive = "drive") {
    const auto ref = trajectory::read_tum(dir_ / (drive + ".gt_tum.txt"));
    const auto est = trajectory::read_tum(run_dir / "poses.tum");
    eval::EvaluationConfig config;
    config.association_method = eval::AssociationMethod::kTime;
    config.kitti_error = false;
    return eval::evaluate(ref, est, config);
  }
  static nlohmann::json summary(const std::filesystem::path& run_dir) {
    return nlohmann::json::parse(slurp(run_dir / "summary.json"));
  }
  // The odometry_rounds column of timings.csv, one entry per scan.
  static std::vector<int> odometry_rounds(const std::filesystem::path& run_dir) {
    std::ifstream in(run_dir / "timings.csv");
    std::string line;
    std::getline(in, line);
    std::stringstream header(line);
    int column = -1;
    std::string name;
    for (int i = 0; std::getline(header, name, ','); ++i) {
      if (name == "odometry_rounds") column = i;
    }
    EXPECT_GE(column, 0) << "timings.csv has no odometry_rounds column: " << line;
    std::vector<int> rounds;
    while (column >= 0 && std::getline(in, line)) {
      std::stringstream fields(line);
      std::string field;
      for (int i = 0; i <= column; ++i) std::getline(fields, field, ',');
      rounds.push_back(std::stoi(field));
    }
    return rounds;
  }

  static inline std::filesystem::path dir_;
  static inline Command sim_;
};

TEST_F(SimulatedDrive, SemanticModeWithGroundTruthLabelsStaysUnderItsBound) {
  ASSERT_EQ(sim_.status, 0) << sim_.output;
  const auto out = run_pipeline("semantic", "--mode semantic --labels " + (dir_ / "drive.labels").string());
  const eval::Evaluation e = evaluate(out);
  EXPECT_GE(e.association.ref.size(), 28U);
  std::printf("semantic: APE %.3f m rmse, %.3f m max; RPE %.3f m\n", e.ape.translation_m.rmse, e.ape.translation_m.max,
              e.rpe.translation_m.rmse);
  // Recorded: 0.023 m rmse, 0.032 m max (default seed).
  EXPECT_LT(e.ape.translation_m.rmse, 0.06);
  EXPECT_LT(e.ape.translation_m.max, 0.10);
  const auto s = summary(out);
  EXPECT_EQ(s["ghost_points"], 0);  // labels that carry motion: filter 1 drops every moving point
  EXPECT_EQ(s["held_poses"], 0);
  // The first solve (no velocity) runs its four rounds at least; later ones A-LOAM's two
  // (reassociate_step_m 0, the default; tests/odometry/test_solve_rounds.cpp sets it).
  const std::vector<int> rounds = odometry_rounds(out);
  ASSERT_EQ(rounds.size(), e.association.ref.size());
  EXPECT_EQ(rounds[0], 0);
  EXPECT_GE(rounds[1], 4);
  for (std::size_t k = 2; k < rounds.size(); ++k) EXPECT_EQ(rounds[k], 2) << "scan " << k;
}

TEST_F(SimulatedDrive, GeometricModeStaysUnderItsBoundAndFilter2RemovesGhosts) {
  ASSERT_EQ(sim_.status, 0) << sim_.output;
  const auto filtered = run_pipeline("geometric", "--mode geometric");
  const eval::Evaluation e = evaluate(filtered);
  std::printf("geometric: APE %.3f m rmse, %.3f m max\n", e.ape.translation_m.rmse, e.ape.translation_m.max);
  // Recorded: 0.105 m rmse, 0.31 m max.
  EXPECT_LT(e.ape.translation_m.rmse, 0.25);
  const auto unfiltered = run_pipeline("geometric_unfiltered", "--mode geometric --no-dynamic-filter --map-format none");
  const std::size_t ghosts = summary(filtered)["ghost_points"];
  const std::size_t ghosts_unfiltered = summary(unfiltered)["ghost_points"];
  std::printf("ghost points: %zu with dynamic filter 2, %zu without\n", ghosts, ghosts_unfiltered);
  EXPECT_GT(ghosts_unfiltered, 1000U);
  EXPECT_LT(ghosts, ghosts_unfiltered);
}

// The highway drive starts at 25 m/s (2.5 m a scan): the daemon restarted on the move. The first
// solve has no velocity to start from; in geometric mode, where little pins the motion along the
// road, four rounds left it 2.3 m short, and the velocity learnt from it kept the next twenty
// scans behind (23 m). It now runs until a round no longer moves the estimate.
TEST_F(SimulatedDrive, BothModesStartAtSpeedOnTheHighway) {
  const Command sim = run(test::bin_file("saloam-sim").string() + " -o " + (dir_ / "highway.pcap").string() +
                          " --scene highway --path highway --duration 2 --traffic 0 --quiet");
  ASSERT_EQ(sim.status, 0) << sim.output;
  for (const std::string mode : {"geometric", "semantic"}) {
    const std::string labels = mode == "semantic" ? " --labels " + (dir_ / "highway.labels").string() : "";
    const auto out = run_pipeline("highway_" + mode, "--mode " + mode + " --map-format none" + labels, nullptr, "highway");
    const eval::Evaluation e = evaluate(out, "highway");
    std::printf("%s, highway from 25 m/s: APE %.3f m rmse, %.3f m max over %zu poses\n", mode.c_str(),
                e.ape.translation_m.rmse, e.ape.translation_m.max, e.association.ref.size());
    EXPECT_GE(e.association.ref.size(), 18U);
    // Recorded: geometric 0.087 m max (14 m before), semantic 0.024 m.
    EXPECT_LT(e.ape.translation_m.max, 0.3) << mode;
  }
}

// The outputs' folders are made when missing; bad options are refused with the value as given.
TEST_F(SimulatedDrive, TheSimulatorMakesItsOutputFolders) {
  const auto nested = dir_ / "new" / "folder";
  const Command sim = run(test::bin_file("saloam-sim").string() + " -o " + (nested / "short.pcap").string() +
                          " --duration 0.3 --quiet");
  ASSERT_EQ(sim.status, 0) << sim.output;
  for (const char* file : {"short.pcap", "short.labels", "short.gt_kitti.txt", "short.gt_tum.txt"}) {
    EXPECT_TRUE(std::filesystem::exists(nested / file)) << file;
  }
  const Command rpm = run(test::bin_file("saloam-sim").string() + " -o " + (dir_ / "rpm.pcap").string() +
                          " --rpm 10 --duration 0.3 --quiet");
  EXPECT_NE(rpm.status, 0);
  EXPECT_NE(rpm.output.find("rpm 10 is outside the HDL-64E's 300..1200"), std::string::npos) << rpm.output;
}

TEST_F(SimulatedDrive, TwoRunsGiveTheSamePoses) {
  ASSERT_EQ(sim_.status, 0) << sim_.output;
  const std::string options = "--mode semantic --map-format none --labels " + (dir_ / "drive.labels").string();
  const auto a = run_pipeline("same_a", options);
  const auto b = run_pipeline("same_b", options);
  EXPECT_EQ(slurp(a / "poses.tum"), slurp(b / "poses.tum"));
  EXPECT_EQ(slurp(a / "mapped.tum"), slurp(b / "mapped.tum"));
}

// saloam-run --config takes a saloamd config's method settings: here one solve round where the
// prediction is right (odometry.frame_to_frame.reassociate_step_m), which the default does not do.
// A bad value is refused naming the key.
TEST_F(SimulatedDrive, RunsWithADaemonConfig) {
  ASSERT_EQ(sim_.status, 0) << sim_.output;
  const auto config = dir_ / "one_round.yaml";
  std::ofstream(config) << "odometry:\n  frame_to_frame:\n    reassociate_step_m: 0.03\n";
  const auto out = run_pipeline("one_round", "--map-format none --config " + config.string() + " --labels " +
                                                 (dir_ / "drive.labels").string());
  const std::vector<int> rounds = odometry_rounds(out);
  ASSERT_GT(rounds.size(), 20U);
  int one = 0;
  for (std::size_t k = 2; k < rounds.size(); ++k) one += rounds[k] == 1;
  // Recorded: all 27 after one round.
  EXPECT_GE(one, static_cast<int>(rounds.size() - 2) * 3 / 4);
  const eval::Evaluation e = evaluate(out);
  EXPECT_LT(e.ape.translation_m.rmse, 0.06);  // the bound of the default's semantic run

  const auto bad = dir_ / "bad.yaml";
  std::ofstream(bad) << "odometry:\n  frame_to_frame:\n    reassociate_step_m: -1\n";
  const Command c = run_saloam_run("bad", "--map-format none --config " + bad.string());
  EXPECT_NE(c.status, 0);
  EXPECT_NE(c.output.find("odometry.frame_to_frame.reassociate_step_m"), std::string::npos) << c.output;
}

TEST_F(SimulatedDrive, RefusesASidecarThatDoesNotFit) {
  ASSERT_EQ(sim_.status, 0) << sim_.output;
  // The same sidecar cut after its first scans: the run stops naming the file.
  const auto cut = dir_ / "cut.labels";
  std::filesystem::copy_file(dir_ / "drive.labels", cut);
  std::filesystem::resize_file(cut, std::filesystem::file_size(cut) / 3);
  const Command c = run_saloam_run("cut", "--map-format none --labels " + cut.string());
  EXPECT_NE(c.status, 0);
  EXPECT_NE(c.output.find("cut.labels"), std::string::npos) << c.output;
}

// A capture cut off in the middle of a record (a recorder killed, a disk full): the scans before
// the cut are run and written, and the run warns naming the file and the frame.
TEST_F(SimulatedDrive, RunsACaptureCutShortUpToTheCut) {
  ASSERT_EQ(sim_.status, 0) << sim_.output;
  const auto cut = dir_ / "cut_short.pcap";
  std::filesystem::copy_file(dir_ / "drive.pcap", cut);
  std::filesystem::resize_file(cut, std::filesystem::file_size(cut) / 2 + 700);  // mid-record, most likely
  Command c;
  const auto out = run_pipeline("cut_short", "--mode geometric --labels none --map-format none", &c, "cut_short");
  EXPECT_NE(c.output.find("warning: " + cut.string() + ": the capture is cut short at frame "), std::string::npos)
      << c.output;
  const auto poses = trajectory::read_tum(out / "poses.tum");
  EXPECT_GE(poses.size(), 10U);  // half of a 3 s drive: about 15 scans
  EXPECT_LE(poses.size(), 16U);
  EXPECT_NE(summary(out).value("input_warning", "").find("cut short at frame"), std::string::npos);
}

}  // namespace
}  // namespace saloam
