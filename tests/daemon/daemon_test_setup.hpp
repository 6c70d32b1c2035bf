#pragma once
// Shared set-up of the daemon's process tests: a synthetic capture and a config file with
// free loopback ports.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "drivers/velodyne/calibration.hpp"
#include "tests/daemon/daemon_process.hpp"
#include "tests/daemon/synthetic_capture.hpp"

namespace saloam::test {

struct DaemonPorts {
  std::uint16_t lidar = free_udp_port();
  std::uint16_t pose = free_udp_port();
  std::uint16_t status = free_udp_port();
};

inline velodyne::Calibration nominal_calibration() {
  return velodyne::load_calibration(env_path("SALOAM_SOURCE_DIR") / "config/calibration/hdl64e_s2_nominal.yaml");
}

/// A config for loopback tests: live UDP on 127.0.0.1, no CAN, no labels (geometric features),
/// every status logged;
/// `extra` is appended (more sections).
inline std::filesystem::path write_test_config(const std::filesystem::path& folder, const DaemonPorts& ports,
                                               const std::string& extra = "") {
  const auto path = folder / "saloamd.yaml";
  std::ofstream(path) << "input:\n  udp:\n    bind_address: \"127.0.0.1\"\n    port: " << ports.lidar
                      << "\nlabels:\n  source: none\nodometry:\n  features:\n    mode: geometric\ncan:\n  enabled: false\nudp:\n  pose_port: " << ports.pose
                      << "\n  status_port: " << ports.status << "\nstatus:\n  log_every_reports: 1\n"
                      << extra;
  return path;
}

}  // namespace saloam::test
