// The service unit: `systemd-analyze verify --man=no` prints nothing (it exits 0 even on unknown
// keys, so any output is a failure), and `systemd-analyze security --offline=true` scores at
// most 1.5. verify checks the build-tree copy, whose ExecStart binary exists.

#include <gtest/gtest.h>

#include <regex>

#include "tests/support/test_data.hpp"
#include "tests/systemd/command.hpp"

namespace saloam::test {
namespace {

std::filesystem::path unit(bool build_tree) {
  const auto dir = env_path("SALOAM_BUILD_DIR") / "systemd";
  return build_tree ? dir / "build-tree" / "saloamd.service" : dir / "saloamd.service";
}

TEST(SystemdUnit, VerifyPrintsNothing) {
  ASSERT_TRUE(std::filesystem::exists(bin_file("saloamd"))) << "build saloamd first";
  const auto result = run_command("systemd-analyze verify --man=no " + unit(true).string(), "systemd-verify");
  EXPECT_EQ(result.status, 0) << result.output;
  EXPECT_EQ(result.output, "") << "systemd-analyze verify printed warnings";
}

TEST(SystemdUnit, VerifyNoticesAMistake) {
  // The check itself can fail: a misspelt key in a copy is reported.
  const auto broken = env_path("SALOAM_BUILD_DIR") / "tests" / "broken-unit" / "saloamd.service";
  std::filesystem::create_directories(broken.parent_path());
  std::string text = read_file(unit(true));
  text.replace(text.find("NoNewPrivileges="), 16, "NoNewPrivilege=");
  std::ofstream(broken) << text;
  const auto result = run_command("systemd-analyze verify --man=no " + broken.string(), "systemd-verify-broken");
  EXPECT_NE(result.output.find("NoNewPrivilege"), std::string::npos) << result.output;
}

TEST(SystemdUnit, ExposureAtMostOnePointFive) {
  for (const bool build_tree : {false, true}) {
    const auto result =
        run_command("systemd-analyze security --offline=true --threshold=15 " + unit(build_tree).string(), "systemd-security");
    EXPECT_EQ(result.status, 0) << result.output;
    std::smatch m;
    ASSERT_TRUE(std::regex_search(result.output, m, std::regex("Overall exposure level for saloamd.service: ([0-9.]+)")))
        << result.output;
    EXPECT_LE(std::stod(m[1]), 1.5) << result.output;
    std::cout << "exposure " << m[1] << " (" << unit(build_tree).string() << ")\n";
  }
}

TEST(SystemdUnit, IsANotifyServiceWithAWatchdogStartingTheInstalledBinary) {
  const std::string text = read_file(unit(false));
  for (const char* line : {"Type=notify\n", "NotifyAccess=main\n", "WatchdogSec=", "DynamicUser=yes\n",
                           "ProtectSystem=strict\n", "CapabilityBoundingSet=\n", "StateDirectory=saloam\n",
                           "RestrictAddressFamilies=AF_INET AF_UNIX AF_CAN\n", "SystemCallFilter=@system-service\n"}) {
    EXPECT_NE(text.find(line), std::string::npos) << line;
  }
  EXPECT_NE(text.find("/saloamd --config /"), std::string::npos);
  EXPECT_EQ(text.find('@'), text.find("@system-service")) << "an unsubstituted @VARIABLE@";
}

}  // namespace
}  // namespace saloam::test
