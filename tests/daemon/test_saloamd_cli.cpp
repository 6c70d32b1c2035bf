// saloamd's command line: --help, --version, --print-default-config (the shipped file),
// --check-config, and the exit status 2 with a message naming the key for bad input.

#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <regex>
#include <string>

#include "tests/daemon/daemon_process.hpp"

namespace saloam::test {
namespace {

using namespace std::chrono_literals;

struct Run {
  int status;
  std::string out;
  std::string err;
};

Run saloamd(const std::vector<std::string>& args, const std::string& name) {
  const auto folder = test_folder("cli-" + name);
  Process p(bin_file("saloamd"), args, folder, "saloamd");
  const int status = p.wait(30s);
  return {status, p.out(), p.err()};
}

// A replay's config in its own folder: CAN off, poses and status to free loopback ports, and
// `extra` (more sections).
std::filesystem::path replay_config(const std::string& name, const std::string& extra = "") {
  const auto config = test_folder("cli-" + name + "-input") / "saloamd.yaml";
  std::ofstream(config) << "can:\n  enabled: false\nudp:\n  destination: \"127.0.0.1\"\n  pose_port: " << free_udp_port()
                        << "\n  status_port: " << free_udp_port() << "\n"
                        << extra;
  return config;
}

TEST(SaloamdCli, HelpAndVersion) {
  const auto help = saloamd({"--help"}, "help");
  EXPECT_EQ(help.status, 0);
  for (const char* option : {"--config", "--pcap", "--rate", "--labels", "--check-config", "--version"}) {
    EXPECT_NE(help.out.find(option), std::string::npos) << option;
  }
  const auto version = saloamd({"--version"}, "version");
  EXPECT_EQ(version.status, 0);
  EXPECT_EQ(version.out.rfind("saloamd ", 0), 0U) << version.out;
}

TEST(SaloamdCli, PrintDefaultConfigIsTheShippedFile) {
  const auto printed = saloamd({"--print-default-config"}, "print");
  EXPECT_EQ(printed.status, 0);
  EXPECT_EQ(printed.out, read_text(env_path("SALOAM_SOURCE_DIR") / "config/saloamd.yaml"));
}

TEST(SaloamdCli, CheckConfigAcceptsTheShippedFileWithoutLabels) {
  const auto shipped = (env_path("SALOAM_SOURCE_DIR") / "config/saloamd.yaml").string();
  const auto check = saloamd({"--config", shipped, "--labels", "none", "--check-config"}, "check");
  EXPECT_EQ(check.status, 0) << check.err;
  EXPECT_NE(check.out.find("saloamd: config OK"), std::string::npos);
  EXPECT_NE(check.out.find("can.interface: \"can0\""), std::string::npos) << check.out;
}

TEST(SaloamdCli, BadInputExitsTwoNamingTheKey) {
  const auto folder = test_folder("cli-bad-input");
  const auto bad = folder / "bad.yaml";
  std::ofstream(bad) << "udp:\n  pose_prot: 5600\n";
  const auto unknown = saloamd({"--config", bad.string(), "--check-config"}, "unknown");
  EXPECT_EQ(unknown.status, 2);
  EXPECT_NE(unknown.err.find("udp.pose_prot (line 2): unknown key"), std::string::npos) << unknown.err;

  const auto missing = saloamd({"--config", (folder / "absent.yaml").string()}, "missing");
  EXPECT_EQ(missing.status, 2);
  EXPECT_NE(missing.err.find("cannot open the config file"), std::string::npos) << missing.err;

  const auto rate = saloamd({"--rate", "slow", "--labels", "none", "--check-config"}, "rate");
  EXPECT_EQ(rate.status, 2);
  EXPECT_NE(rate.err.find("--rate 'slow'"), std::string::npos) << rate.err;

  const auto sidecar = saloamd({"--labels", (folder / "absent.labels").string(), "--check-config"}, "sidecar");
  EXPECT_EQ(sidecar.status, 2);
  EXPECT_NE(sidecar.err.find("labels.sidecar: '"), std::string::npos) << sidecar.err;

  const auto pcap = saloamd({"--pcap", (folder / "absent.pcap").string()}, "pcap");
  EXPECT_NE(pcap.status, 0);
  EXPECT_NE(pcap.err.find("absent.pcap"), std::string::npos) << pcap.err;
}

TEST(SaloamdCli, AnAddressThatCannotBeBoundIsARuntimeErrorNamingIt) {
  const auto folder = test_folder("cli-port-input");
  const auto config = folder / "saloamd.yaml";
  std::ofstream(config) << "input:\n  udp:\n    bind_address: \"192.0.2.1\"\nlabels:\n  source: none\n"
                        << "odometry:\n  features:\n    mode: geometric\ncan:\n  enabled: false\n";
  const auto run = saloamd({"--config", config.string()}, "port-run");
  EXPECT_EQ(run.status, 1) << run.err;  // 192.0.2.1 (TEST-NET-1) is no local address
  EXPECT_NE(run.err.find("192.0.2.1"), std::string::npos) << run.err;
}

// Packets of another sensor than the configured one are counted and skipped, and the warning
// says that none decoded and points at sensor.model (a real HDL-32E capture read as an HDL-64E).
TEST(SaloamdCli, AnotherSensorsPacketsPointAtTheModel) {
  SALOAM_REQUIRE_DATA(capture, "pcap_hdl32e_veloview/monterey-first-100-packets.pcap");
  const auto config = replay_config("other-sensor");
  const auto run = saloamd({"--config", config.string(), "--pcap", capture.string(), "--rate", "max"}, "other-sensor");
  EXPECT_EQ(run.status, 0) << run.err;
  // The count is the one at the first warning (later ones are rate-limited): not checked.
  EXPECT_NE(run.err.find("packets rejected so far: wrong size 0, bad bank id "), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("none decoded as hdl64e-s2: is sensor.model the sensor's?"), std::string::npos) << run.err;
}

// A lossless replay of a capture too short to outlast the daemon's first look at the receiver
// (a real HDL-32E capture of 18 turns, read in a few milliseconds) still saw a sensor: no status
// says it was lost, and no status flags the poses sensor-lost (0x10).
TEST(SaloamdCli, AShortLosslessReplayHadASensor) {
  SALOAM_REQUIRE_DATA(capture, "pcap_hdl32e_veloview/monterey-first-100-packets.pcap");
  SALOAM_REQUIRE_DATA(calibration, "calib_ros_velodyne/32db.yaml");
  const auto config =
      replay_config("short-replay", "sensor:\n  model: hdl32e\n  calibration: \"" + calibration.string() + "\"\n");
  const auto run = saloamd({"--config", config.string(), "--pcap", capture.string(), "--rate", "max"}, "short-replay");
  EXPECT_EQ(run.status, 0) << run.err;
  EXPECT_NE(run.err.find("status: sensor present"), std::string::npos) << run.err;
  EXPECT_EQ(run.err.find("sensor LOST"), std::string::npos) << run.err;
  EXPECT_EQ(run.err.find("pose status 0x1"), std::string::npos) << run.err;
  EXPECT_EQ(run.err.find(" 0 poses published"), std::string::npos) << run.err;
}

// Rule labels in real time: the decoder hands each scan's points to the labeller twice while
// the scan arrives (at 170 and 330 deg), and none is lost on an idle labeller. Lossless, nothing
// is handed over (the parts are labelled at each scan's end: the same labels).
TEST(SaloamdCli, RuleLabelsArePartlyDoneWhileAPacedReplayArrives) {
  SALOAM_REQUIRE_DATA(capture, "pcap_vlp16_veloview/vlp-16-test-90deg-1-50-frames.pcap");
  SALOAM_REQUIRE_DATA(calibration, "calib_ros_velodyne/VLP16db.yaml");
  const auto config = replay_config(
      "parts", "sensor:\n  model: vlp16\n  calibration: \"" + calibration.string() + "\"\nlabels:\n  source: rules\n");
  const auto paced = saloamd({"--config", config.string(), "--pcap", capture.string(), "--rate", "capture"}, "parts");
  EXPECT_EQ(paced.status, 0) << paced.err;
  const std::regex handed(R"(labels thread while a scan arrives, per hand-over \(wall time, ([0-9]+) handed over, 0 lost\))");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(paced.err, m, handed)) << paced.err;
  EXPECT_GE(std::stoul(m[1].str()), 90U) << paced.err;  // 50 scans, the first partial
  const auto lossless = saloamd({"--config", config.string(), "--pcap", capture.string(), "--rate", "max"}, "parts-max");
  EXPECT_EQ(lossless.status, 0) << lossless.err;
  EXPECT_NE(lossless.err.find("labels thread per scan"), std::string::npos) << lossless.err;
  EXPECT_EQ(lossless.err.find("while a scan arrives"), std::string::npos) << lossless.err;
}

// A map folder that does not exist is reported at start-up, not when the map is asked for.
TEST(SaloamdCli, AMapFolderThatDoesNotExistIsReportedAtStartUp) {
  SALOAM_REQUIRE_DATA(capture, "pcap_hdl32e_veloview/monterey-first-100-packets.pcap");
  const auto missing = test_folder("cli-map-folder-input") / "no-such-folder";
  const auto config =
      replay_config("map-folder", "map:\n  path: \"" + (missing / "map.pcd").string() + "\"\n  save_on_shutdown: true\n");
  const auto run = saloamd({"--config", config.string(), "--pcap", capture.string(), "--rate", "max"}, "map-folder");
  EXPECT_EQ(run.status, 0) << run.err;
  EXPECT_NE(run.err.find("map.path: the folder " + missing.string() + " does not exist"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("shutdown: map not saved"), std::string::npos) << run.err;
}

// A CAN interface that cannot be opened is logged at start-up with the step that failed and
// why, and the daemon runs on (here: no CAN in the kernel, or no such interface). Later failed
// re-opens are the publisher thread's events (rate-limited).
TEST(SaloamdCli, ACanInterfaceThatCannotBeOpenedIsLoggedWithWhy) {
  SALOAM_REQUIRE_DATA(capture, "pcap_hdl32e_veloview/monterey-first-100-packets.pcap");
  const auto folder = test_folder("cli-can-input");
  const auto config = folder / "saloamd.yaml";
  std::ofstream(config) << "can:\n  enabled: true\n  interface: saloamnope0\nudp:\n  destination: \"127.0.0.1\"\n"
                        << "  pose_port: " << free_udp_port() << "\n  status_port: " << free_udp_port() << "\n";
  const auto run = saloamd({"--config", config.string(), "--pcap", capture.string(), "--rate", "max"}, "can");
  EXPECT_EQ(run.status, 0) << run.err;
  EXPECT_NE(run.err.find("CAN interface 'saloamnope0': "), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("saloamd runs on without CAN and tries again every 1000 ms"), std::string::npos) << run.err;
}

}  // namespace
}  // namespace saloam::test
