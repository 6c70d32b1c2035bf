// saloamd on a real Linux CAN stack: tests/vm/vm-run.sh boots Debian's kernel under QEMU, and
// daemon_vm_guest.sh replays a short simulated drive (saloam-sim, 0.8 s of its default urban
// drive, odometry only: mapping off) through saloamd twice, CAN to vcan0 (classic) and
// vcan1 (FD), UDP to saloam-listen (CRC, sequence, TUM) and udp_tap (JSON lines) while candump -L
// records. On the host: the frames are decoded by saloam-listen --candump and by canmatrix
// through the DBC (tests/can/check_can_log.py) and compared with the poses saloamd sent over UDP.
// The CAN accounting is exact: frames in the log == frames the publisher counted as sent, and
// sent + dropped (ENOBUFS etc., counted) == frames per pose x poses.
// Logs and decoded tables: build/tests/vm/run-daemon_vm_guest/out/ (paths printed).

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <regex>
#include <sstream>

#include "drivers/can/pose_frames.hpp"
#include "tests/can/scripted_poses.hpp"
#include "tests/daemon/daemon_test_setup.hpp"
#include "tests/systemd/command.hpp"

namespace saloam::test {
namespace {

// 7 whole scans: the guest is emulated (TCG, one CPU), where one scan of odometry takes seconds.
constexpr double kDriveSeconds = 0.8;

// The number after the last match of `pattern` (the final status line wins).
std::uint64_t number_after(const std::string& text, const std::string& pattern) {
  const std::regex re(pattern + "([0-9]+)");
  std::uint64_t value = ~std::uint64_t{0};
  for (auto it = std::sregex_iterator(text.begin(), text.end(), re); it != std::sregex_iterator(); ++it) {
    value = std::stoull((*it)[1]);
  }
  return value;
}

LabelSource label_source_named(const std::string& name) {
  if (name == "rules") return LabelSource::kRules;
  if (name == "sidecar") return LabelSource::kSidecar;
  return LabelSource::kNone;
}

// The poses of a JSON-lines file (udp_tap's record of saloamd's json_port), with the
// roll/pitch/yaw check_can_log.py expects.
std::vector<ScriptedPose> json_poses(const std::filesystem::path& path) {
  std::vector<ScriptedPose> out;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    const auto j = nlohmann::json::parse(line);
    if (j["type"] != "pose") continue;
    ScriptedPose s;
    PoseEstimate& p = s.pose;
    p.scan_sequence = j["scan"];
    p.sensor_stamp_ns = j["sensor_stamp_ns"];
    p.host_stamp_ns = j["host_stamp_ns"];
    const auto& q = j["q_wxyz"];
    p.T_world_lidar.linear() = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
    p.T_world_lidar.translation() = Eigen::Vector3d(j["p_m"][0], j["p_m"][1], j["p_m"][2]);
    p.v_world_mps = Eigen::Vector3d(j["v_mps"][0], j["v_mps"][1], j["v_mps"][2]);
    p.w_lidar_radps = Eigen::Vector3d(j["w_radps"][0], j["w_radps"][1], j["w_radps"][2]);
    for (std::size_t i = 0; i < 6; ++i) p.covariance_diag[i] = j["cov_diag"][i];
    p.status = j["status"];
    p.degenerate_axes = j["degenerate_axes"];
    p.label_source = label_source_named(j["label_source"]);
    const Eigen::Vector3d rpy = can::roll_pitch_yaw(p.T_world_lidar.rotation()) * (180.0 / M_PI);
    s.roll_deg = rpy.x();
    s.pitch_deg = rpy.y();
    s.yaw_deg = rpy.z();
    out.push_back(s);
  }
  return out;
}

struct TumPose {
  double t = 0;
  Eigen::Vector3d p;
  Eigen::Quaterniond q;
};

std::vector<TumPose> read_tum(const std::filesystem::path& path) {
  std::vector<TumPose> out;
  std::ifstream in(path);
  TumPose pose;
  double qx, qy, qz, qw;
  while (in >> pose.t >> pose.p.x() >> pose.p.y() >> pose.p.z() >> qx >> qy >> qz >> qw) {
    pose.q = Eigen::Quaterniond(qw, qx, qy, qz);
    out.push_back(pose);
  }
  return out;
}

class SaloamdVm : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const auto source = env_path("SALOAM_SOURCE_DIR");
    const auto build = env_path("SALOAM_BUILD_DIR");
    const auto inputs = test_folder("vm-inputs");
    const auto sim = run_command(bin_file("saloam-sim").string() + " --output " + (inputs / "capture.pcap").string() +
                                     " --duration " + std::to_string(kDriveSeconds) + " --quiet",
                                 "daemon-vm-sim");
    if (sim.status != 0) {
      vm_output_ = "saloam-sim failed:\n" + sim.output;
      return;
    }
    for (const std::string run : {"classic", "fd"}) {
      std::ofstream(inputs / (run + ".yaml"))
          << "can:\n  interface: " << (run == "classic" ? "vcan0" : "vcan1") << "\n  format: " << run
          << "\nudp:\n  pose_port: 5600\n  status_port: 5601\n  json_port: 5602\nstatus:\n  log_every_reports: 1\n"
          // The CAN and UDP outputs are under test, not the method: mapping off keeps the emulated
          // guest within its timeout, and a scan taking seconds there is no stall.
          << "mapping:\n  enabled: false\nsupervisor:\n  stall_timeout_ms: 20000\n"
          // Locked, every thread's stack and heap would be resident: most of the 256 MB guest.
          << "process:\n  lock_memory: false\n";
    }
    const std::string command =
        (source / "tests/vm/vm-run.sh").string() + " --work " + (build / "tests/vm").string() + " --script " +
        (source / "tests/daemon/daemon_vm_guest.sh").string() + " --bin " + bin_file("saloamd").string() + " --bin " +
        bin_file("saloam-listen").string() + " --bin " + (build / "tests/udp_tap").string() + " --file " +
        (inputs / "capture.pcap").string() + "=/data/capture.pcap --file " + (inputs / "classic.yaml").string() +
        "=/data/classic.yaml --file " + (inputs / "fd.yaml").string() + "=/data/fd.yaml --timeout 90";
    const auto result = run_command(command, "daemon-vm-run");
    vm_status_ = result.status;
    vm_output_ = result.output;
    std::cout << vm_output_ << std::flush;
  }
  static std::filesystem::path out() { return env_path("SALOAM_BUILD_DIR") / "tests/vm/run-daemon_vm_guest/out"; }
  static std::string log_of(const std::string& run) { return read_file(out() / ("saloamd-" + run + ".log")); }
  /// Poses saloamd sent: one per scan, plus the held ones while the "sensor" was lost.
  static std::uint64_t poses_sent(const std::string& run) {
    const auto log = log_of(run);
    return number_after(log, "scans, ") + number_after(log, "poses published \\(and ");
  }

  static inline int vm_status_ = -1;
  static inline std::string vm_output_;
};

TEST_F(SaloamdVm, BothReplaysRunInTheGuest) {
  ASSERT_EQ(vm_status_, 0) << vm_output_;
  EXPECT_NE(vm_output_.find("saloamd (classic) exit status 0"), std::string::npos);
  EXPECT_NE(vm_output_.find("saloamd (fd) exit status 0"), std::string::npos);
  for (const std::string run : {"classic", "fd"}) {
    const auto log = log_of(run);
    EXPECT_NE(log.find("stopping: the end of the capture"), std::string::npos) << log;
    EXPECT_NE(log.find("lockstep pipeline"), std::string::npos) << log;
  }
}

TEST_F(SaloamdVm, EveryUdpDatagramPassedItsChecks) {
  ASSERT_EQ(vm_status_, 0) << "no logs without a passing guest";
  for (const std::string run : {"classic", "fd"}) {
    const auto listen = read_file(out() / ("listen-" + run + ".txt"));
    const auto poses = json_poses(out() / ("json-" + run + ".jsonl"));
    const std::uint64_t published = poses_sent(run);
    EXPECT_GE(poses.size(), 1U);
    EXPECT_EQ(poses.size(), published) << run;
    EXPECT_EQ(number_after(listen, "summary: poses="), published) << listen;
    for (const char* field : {"crc_errors=", "malformed=", "sequence_gaps=", "lost=", "out_of_order="}) {
      EXPECT_EQ(number_after(listen, std::string(" ") + field), 0U) << field << "\n" << listen;
    }
    EXPECT_GE(number_after(listen, " status="), 1U) << listen;
  }
}

// saloam-listen decodes the candump log; its poses are the UDP poses within one resolution step.
TEST_F(SaloamdVm, CanFramesCarryTheUdpPoses) {
  ASSERT_EQ(vm_status_, 0) << "no logs without a passing guest";
  for (const std::string run : {"classic", "fd"}) {
    const bool fd = run == "fd";
    const auto candump = out() / (fd ? "vcan1.log" : "vcan0.log");
    const auto log = log_of(run);
    const std::uint64_t poses = poses_sent(run);
    const std::uint64_t sent = number_after(log, "CAN open \\(");
    const std::uint64_t dropped = number_after(log, "CAN open \\([0-9]+ sent, ");
    const std::uint64_t per_pose = fd ? 1 : can::kClassicMessageCount;
    ASSERT_NE(sent, ~std::uint64_t{0}) << log;
    EXPECT_EQ(sent + dropped, per_pose * poses) << "every frame is sent or counted as dropped";
    const std::string frames = read_file(candump);
    EXPECT_EQ(static_cast<std::uint64_t>(std::count(frames.begin(), frames.end(), '\n')), sent)
        << "the log holds exactly the frames the publisher sent";

    const auto can_tum = out() / ("can-" + run + ".tum");
    const auto checked = run_command(bin_file("saloam-listen").string() + " --candump " + candump.string() +
                                         " --quiet --tum " + can_tum.string() + (dropped == 0 ? " --strict" : ""),
                                     "daemon-vm-listen-" + run);
    EXPECT_EQ(checked.status, 0) << checked.output;
    EXPECT_EQ(number_after(checked.output, "crc_errors="), 0U) << checked.output;
    const auto from_can = read_tum(can_tum);
    const auto from_udp = read_tum(out() / ("udp-" + run + ".tum"));
    ASSERT_EQ(from_udp.size(), poses);
    if (dropped == 0) {
      ASSERT_EQ(from_can.size(), poses) << checked.output;
    }
    const double angle_step_rad = (fd ? can::kFdAngleResolution_deg : can::kAngleResolution_deg) * M_PI / 180.0;
    std::size_t u = 0;
    for (const auto& c : from_can) {  // CAN poses are a subsequence of the UDP ones (dropped frames)
      while (u < from_udp.size() && from_udp[u].t < c.t - 1e-6) ++u;
      ASSERT_LT(u, from_udp.size()) << "a CAN pose at t=" << c.t << " that UDP did not send";
      const auto& p = from_udp[u];
      EXPECT_NEAR(c.t, p.t, 1e-6);
      EXPECT_LE((c.p - p.p).cwiseAbs().maxCoeff(), 0.5 * can::kPositionResolution_m + 2e-6) << "t=" << p.t;
      EXPECT_LE(c.q.angularDistance(p.q), 1.5 * angle_step_rad + 1e-8) << "t=" << p.t;
    }
    std::cout << "candump log (" << run << "): " << candump.string() << "\ndecoded (saloam-listen, TUM): "
              << can_tum.string() << "\nUDP poses (TUM): " << (out() / ("udp-" + run + ".tum")).string() << "\n";
  }
}

// The independent decoder: canmatrix through config/saloam.dbc, E2E re-implemented in Python,
// every signal within one resolution step of the pose saloamd sent over UDP.
TEST_F(SaloamdVm, CanmatrixDecodesTheFramesAsTheUdpPoses) {
  ASSERT_EQ(vm_status_, 0) << "no logs without a passing guest";
  const auto source = env_path("SALOAM_SOURCE_DIR");
  for (const std::string run : {"classic", "fd"}) {
    if (number_after(log_of(run), "CAN open \\([0-9]+ sent, ") != 0) {
      GTEST_SKIP() << run << ": the publisher counted dropped frames; the accounting test covers them";
    }
    const auto expected = out() / ("expected-" + run + ".csv");
    const auto poses = json_poses(out() / ("json-" + run + ".jsonl"));
    write_expected_csv(expected, poses);
    const auto candump = out() / (run == "fd" ? "vcan1.log" : "vcan0.log");
    const auto decoded = out() / ("decoded-" + run + ".csv");
    const auto result = run_command("/usr/bin/python3 " + (source / "tests/can/check_can_log.py").string() + " --dbc " +
                                        (source / "config/saloam.dbc").string() + " --log " + candump.string() +
                                        " --expected " + expected.string() + " --format " + run + " --decoded " +
                                        decoded.string(),
                                    "daemon-vm-canmatrix-" + run);
    EXPECT_EQ(result.status, 0) << result.output;
    EXPECT_NE(result.output.find(std::to_string(poses.size()) + " poses, 0 errors"), std::string::npos) << result.output;
    std::cout << "decoded table (canmatrix, " << run << "): " << decoded.string() << "\n";
  }
}

}  // namespace
}  // namespace saloam::test
