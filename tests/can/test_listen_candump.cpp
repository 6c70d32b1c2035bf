// saloam-listen --candump on logs with problems: a corrupted byte, a lost frame, a lost pose,
// foreign frames and a broken line are each counted; --strict turns them into exit 1.

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sys/wait.h>

#include "drivers/can/candump_log.hpp"
#include "drivers/can/e2e.hpp"
#include "drivers/can/pose_frames.hpp"
#include "core/trajectory/tum_io.hpp"
#include "tests/can/scripted_poses.hpp"
#include "tests/support/child_process.hpp"
#include "tests/support/test_data.hpp"

namespace saloam::can {
namespace {

test::ShellResult listen(const std::string& name, const std::vector<std::string>& lines, const std::string& extra = "") {
  const auto dir = test::env_path("SALOAM_BUILD_DIR") / "tests" / "can" / "listen";
  std::filesystem::create_directories(dir);
  const auto log = dir / (name + ".log");
  std::ofstream(log) << [&] {
    std::string text;
    for (const auto& l : lines) text += l + "\n";
    return text;
  }();
  return test::run_shell(test::bin_file("saloam-listen").string() + " --candump " + log.string() + " --strict --quiet " +
                         extra);
}

std::vector<std::string> classic_log(int poses) {
  std::vector<std::string> lines;
  for (int i = 0; i < poses; ++i) {
    std::array<CanFrame, kClassicMessageCount> frames;
    pack_classic(test::scripted_pose(i).pose, FrameIds{}, static_cast<std::uint8_t>(i % kP01CounterModulo), frames);
    for (const auto& f : frames) lines.push_back(format_candump_line(f, 100.0 + 0.1 * i, "vcan0"));
  }
  return lines;
}

std::string summary(const test::ShellResult& r) {
  const auto at = r.output.find("summary:");
  return at == std::string::npos ? r.output : r.output.substr(at, r.output.find('\n', at) - at);
}

TEST(ListenCandump, CleanLogPasses) {
  const auto r = listen("clean", classic_log(20));
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(summary(r), "summary: poses=20 status=0 crc_errors=0 malformed=0 sequence_gaps=0 lost=0 out_of_order=0 "
                        "foreign=0 incomplete=0");
}

TEST(ListenCandump, EveryProblemIsCounted) {
  auto lines = classic_log(20);
  lines[3 * 7 + 2][30] = lines[3 * 7 + 2][30] == '0' ? '1' : '0';  // a payload digit of pose 3
  lines.erase(lines.begin() + 5 * 7 + 4);                          // one frame of pose 5
  lines.erase(lines.begin() + 8 * 7 - 1, lines.begin() + 9 * 7 - 1);  // all of pose 8
  lines.insert(lines.begin() + 10, "(100.5) vcan0 7FF#0102");           // foreign id
  lines.insert(lines.begin() + 11, "(100.5) vcan0 300#01");             // ours, wrong length
  lines.insert(lines.begin() + 12, "garbage");
  const auto r = listen("problems", lines);
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_EQ(summary(r), "summary: poses=18 status=0 crc_errors=1 malformed=2 sequence_gaps=8 lost=8 out_of_order=0 "
                        "foreign=1 incomplete=1")
      << r.output;
}

// The TUM file must be one our own reader (and saloam-eval) accepts: a pose sent twice may
// not repeat its stamp there. And a TUM file that cannot be written is a failure, not a
// silently short trajectory.
TEST(ListenCandump, TumTrajectoryIsReadableAndWriteErrorsFail) {
  auto lines = classic_log(10);
  const std::vector<std::string> pose4(lines.begin() + 4 * 7, lines.begin() + 5 * 7);
  lines.insert(lines.begin() + 5 * 7, pose4.begin(), pose4.end());  // pose 4 logged twice
  const auto tum = test::env_path("SALOAM_BUILD_DIR") / "tests" / "can" / "listen" / "twice.tum";
  const auto r = listen("twice", lines, "--tum " + tum.string());
  EXPECT_EQ(r.status, 1) << r.output;  // the copy is an out-of-order counter
  const trajectory::Trajectory read = trajectory::read_tum(tum);
  ASSERT_EQ(read.size(), 10U);
  for (std::size_t i = 0; i < read.size(); ++i) {
    const PoseEstimate& sent = test::scripted_pose(static_cast<int>(i)).pose;
    // Classic CAN carries microseconds and millimetres.
    EXPECT_NEAR(static_cast<double>(read.poses[i].stamp_ns - sent.sensor_stamp_ns), 0.0, 500.0) << i;
    EXPECT_LT((read.poses[i].T_world_sensor.translation() - sent.T_world_lidar.translation()).norm(), 0.001) << i;
  }
  if (std::filesystem::exists("/dev/full")) {
    const auto full = listen("full", classic_log(10), "--tum /dev/full");
    EXPECT_EQ(full.status, 1) << full.output;
    EXPECT_NE(full.output.find("--tum /dev/full: write failed"), std::string::npos) << full.output;
  }
}

}  // namespace
}  // namespace saloam::can
