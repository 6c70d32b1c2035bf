// End to end on loopback: saloam-replay sends a capture as the sensor would -> saloamd (live
// UDP source) -> saloam-listen checks every pose and status datagram (CRC, sequence). Then
// SIGUSR1 saves mapping's map while saloamd runs; SIGTERM: saloamd stops within a second,
// reports as many poses as were received, and saves the map again (map.save_on_shutdown) as a
// PCD that core/map reads back.

#include <gtest/gtest.h>

#include <chrono>
#include <regex>
#include <thread>

#include "core/map/map_export.hpp"
#include "tests/daemon/daemon_test_setup.hpp"

namespace saloam::test {
namespace {

using namespace std::chrono_literals;

std::uint64_t number_after(const std::string& text, const std::string& pattern) {
  std::smatch m;
  if (!std::regex_search(text, m, std::regex(pattern + "([0-9]+)"))) return ~std::uint64_t{0};
  return std::stoull(m[1]);
}

TEST(SaloamdUdp, ReplayThroughTheDaemonToTheListener) {
  const auto folder = test_folder("udp");
  const auto capture = folder / "capture.pcap";
  const SyntheticCapture written = write_synthetic_capture(capture, nominal_calibration(), 20.5);
  const DaemonPorts ports;
  const auto map_file = folder / "map.pcd";
  std::filesystem::remove(map_file);
  const auto config = write_test_config(folder, ports,
                                        "map:\n  path: \"" + map_file.string() + "\"\n  save_on_shutdown: true\n");

  Process listen(bin_file("saloam-listen"),
                 {"--udp", std::to_string(ports.pose), "--status-port", std::to_string(ports.status), "--bind",
                  "127.0.0.1", "--quiet", "--tum", (folder / "poses.tum").string()},
                 folder, "listen");
  for (int i = 0; i < 500 && listen.out().find("listening:") == std::string::npos; ++i) std::this_thread::sleep_for(10ms);
  ASSERT_NE(listen.out().find("listening:"), std::string::npos) << listen.err();

  Process daemon(bin_file("saloamd"), {"--config", config.string()}, folder, "saloamd");
  ASSERT_TRUE(daemon.wait_for_stderr("-> decoder", 20s)) << daemon.err();
  Process replay(bin_file("saloam-replay"),
                 {"--pcap", capture.string(), "--to", "127.0.0.1:" + std::to_string(ports.lidar), "--rate", "capture",
                  "--quiet"},
                 folder, "replay");
  ASSERT_EQ(replay.wait(60s), 0) << replay.err();
  EXPECT_NE(replay.err().find("sent " + std::to_string(written.packets) + " packets"), std::string::npos)
      << replay.err();
  ASSERT_TRUE(daemon.wait_for_stderr("sensor lost", 5s)) << daemon.err();  // 200 ms after the last packet
  std::this_thread::sleep_for(600ms);  // the last scan closes by stall; held poses follow

  // SIGUSR1 while running (mapping idle, the sensor gone): the map is saved without stopping.
  daemon.signal(SIGUSR1);
  ASSERT_TRUE(daemon.wait_for_stderr("SIGUSR1: map saved to " + map_file.string(), 5s)) << daemon.err();
  const std::size_t usr1_points = map::read_map(map_file).size();
  EXPECT_GT(usr1_points, 0U);

  const auto stop_begin = std::chrono::steady_clock::now();
  daemon.signal(SIGTERM);
  const int daemon_status = daemon.wait(5s);
  const auto stop_ms = std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() - stop_begin);
  EXPECT_EQ(daemon_status, 0) << daemon.err();
  EXPECT_LT(stop_ms.count(), 1000) << "SIGTERM to exit";
  std::this_thread::sleep_for(200ms);  // the last status datagram
  listen.signal(SIGINT);
  ASSERT_EQ(listen.wait(10s), 0) << listen.err();

  const std::string log = daemon.err();
  EXPECT_NE(log.find("first scan decoded"), std::string::npos) << log;
  EXPECT_NE(log.find("ready: sockets bound and the first scan decoded"), std::string::npos) << log;
  EXPECT_NE(log.find("stopping: SIGTERM"), std::string::npos) << log;
  const std::uint64_t scans = number_after(log, "packets, ");
  const std::uint64_t published = number_after(log, "scans, ");
  // 20.5 turns from azimuth 0: the partial first half-turn is dropped, 20 whole turns follow.
  EXPECT_GE(scans, 19U) << log;
  EXPECT_LE(scans, 21U) << log;
  // Real time: scans that arrive while odometry is busy (the first ones warm up) are dropped at
  // the pipeline's input and counted; every other scan is published.
  const std::size_t last_status = log.rfind("status: ");
  const std::string final_status = log.substr(last_status, log.find('\n', last_status) - last_status);
  const std::string drops = final_status.substr(final_status.find("drops: "));
  const std::uint64_t odometry_drops = drops.find("odometry ") == std::string::npos ? 0 : number_after(drops, "odometry ");
  EXPECT_EQ(published + odometry_drops, scans) << log;
  EXPECT_GE(published, scans / 2) << log;
  EXPECT_EQ(number_after(log, "stopped in [0-9]+ ms: "), written.packets) << "every packet received";
  // Scan buffers go round, and the warm-up makes as many as the pipeline's queues and stages
  // keep: every scan fills one made before it, none is allocated on the decoder's thread.
  EXPECT_EQ(number_after(log, "lost\\); "), scans) << log;
  EXPECT_NE(log.find("shutdown: map saved to " + map_file.string()), std::string::npos) << log;
  EXPECT_GE(map::read_map(map_file).size(), usr1_points);  // scans still queued may be mapped after it
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    EXPECT_EQ(entry.path().string().find(".tmp"), std::string::npos) << "temporary file left: " << entry.path();
  }

  // After the replay the sensor is lost: the last pose goes out again every 100 ms, flagged held.
  const std::uint64_t held = number_after(log, "poses published \\(and ");
  EXPECT_GE(held, 1U) << log;
  const std::string summary = listen.out();
  EXPECT_EQ(number_after(summary, "summary: poses="), published + held) << summary;
  EXPECT_GE(number_after(summary, " status="), 3U) << summary;
  for (const char* field : {"crc_errors=", "malformed=", "sequence_gaps=", "lost=", "out_of_order="}) {
    EXPECT_EQ(number_after(summary, std::string(" ") + field), 0U) << field << "\n" << summary;
  }
  EXPECT_TRUE(listen.err().empty()) << listen.err();
  // The TUM file takes each stamp once: the held poses repeat the last one.
  EXPECT_EQ(std::count(std::istreambuf_iterator<char>(*std::make_unique<std::ifstream>(folder / "poses.tum")),
                       std::istreambuf_iterator<char>(), '\n'),
            static_cast<long>(published));
}

}  // namespace
}  // namespace saloam::test
