// `cmake --install` puts every file in its usual place (binaries, the unit, /etc/saloam, the DBC
// and calibrations in share/saloam), and the .deb from CPack holds exactly the same files, with
// the config as a conffile.

#include <gtest/gtest.h>

#include <algorithm>
#include <regex>
#include <set>
#include <sstream>

#include "tests/support/test_data.hpp"
#include "tests/systemd/command.hpp"

namespace saloam::test {
namespace {

std::string cache_value(const std::string& key) {
  std::istringstream cache(read_file(env_path("SALOAM_BUILD_DIR") / "CMakeCache.txt"));
  std::string line;
  while (std::getline(cache, line)) {
    if (line.rfind(key + ":", 0) == 0) return line.substr(line.find('=') + 1);
  }
  return {};
}

// a + b without operator+ (GCC 12's -Wrestrict misfires on "literal" + std::string at -O3).
std::string join(const std::string& a, const std::string& b) {
  std::string out = a;
  out.append(b);
  return out;
}

std::set<std::string> files_below(const std::filesystem::path& root) {
  std::set<std::string> out;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(root)) {
    if (!entry.is_directory()) out.insert(join("/", std::filesystem::relative(entry.path(), root).string()));
  }
  return out;
}

TEST(InstallPackage, InstallTreeAndDebHaveTheSameFilesInTheUsualPlaces) {
  const auto build = env_path("SALOAM_BUILD_DIR");
  const auto work = build / "tests" / "install-package";
  std::filesystem::remove_all(work);
  std::filesystem::create_directories(work);
  const std::string prefix = cache_value("CMAKE_INSTALL_PREFIX");
  const std::string etc = prefix == "/usr" ? std::string("/etc") : join(prefix, "/etc");

  const auto install = run_command("DESTDIR=" + (work / "root").string() + " cmake --install " + build.string(), "install");
  ASSERT_EQ(install.status, 0) << install.output;
  const std::set<std::string> installed = files_below(work / "root");
  for (const char* under_prefix :
       {"/bin/saloamd", "/bin/saloam-listen", "/bin/saloam-replay", "/lib/systemd/system/saloamd.service",
        "/share/saloam/saloam.dbc", "/share/saloam/calibration/hdl64e_s2_nominal.yaml",
        "/share/saloam/calibration/hdl64e_s3_nominal.yaml", "/share/doc/saloam/README.md"}) {
    EXPECT_TRUE(installed.contains(join(prefix, under_prefix))) << under_prefix;
  }
  const std::string config = join(etc, "/saloam/saloamd.yaml");
  EXPECT_TRUE(installed.contains(config)) << config;
  EXPECT_EQ(read_file(join((work / "root").string(), config)),
            read_file(env_path("SALOAM_SOURCE_DIR") / "config/saloamd.yaml"));

  const auto pack = run_command("cd " + build.string() + " && cpack -G DEB -B " + (work / "deb").string(), "cpack");
  ASSERT_EQ(pack.status, 0) << pack.output;
  std::string deb;
  for (const auto& entry : std::filesystem::directory_iterator(work / "deb")) {
    if (entry.path().extension() == ".deb") deb = entry.path().string();
  }
  ASSERT_FALSE(deb.empty()) << pack.output;
  const auto listing = run_command("dpkg-deb -c " + deb, "dpkg-deb-c");
  ASSERT_EQ(listing.status, 0) << listing.output;
  std::set<std::string> packaged;
  std::istringstream lines(listing.output);
  std::string line;
  while (std::getline(lines, line)) {
    if (line.empty() || line[0] == 'd') continue;  // folders
    const auto path = line.substr(line.find("./") + 1);
    packaged.insert(path.substr(0, path.find(" -> ")));
  }
  EXPECT_EQ(packaged, installed);
  const auto conffiles = run_command("dpkg-deb -I " + deb + " conffiles", "dpkg-deb-conffiles");
  EXPECT_EQ(conffiles.output, join(config, "\n"));
  const auto info = run_command("dpkg-deb -f " + deb + " Package Depends", "dpkg-deb-f");
  EXPECT_NE(info.output.find("Package: saloam"), std::string::npos) << info.output;
  EXPECT_NE(info.output.find("libsystemd0"), std::string::npos) << "shlibdeps ran: " << info.output;
  std::cout << "package: " << deb << "\n" << listing.output;
}

}  // namespace
}  // namespace saloam::test
