#pragma once
// The daemon's tests' processes (tests/support/child_process.hpp: saloamd, saloam-replay,
// saloam-listen), their folder below the build tree, and free loopback ports.

#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "tests/support/child_process.hpp"
#include "tests/support/test_data.hpp"

namespace saloam::test {

/// A folder for one test's files, below the build tree, emptied first.
inline std::filesystem::path test_folder(const std::string& name) {
  const auto build = env_path("SALOAM_BUILD_DIR");
  // Unset outside ctest: the folders would land in the working directory (the source tree).
  if (build.empty()) throw std::runtime_error("SALOAM_BUILD_DIR is not set: run the daemon's tests through ctest");
  const auto dir = build / "tests" / "daemon" / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

/// A UDP port that was free a moment ago (the kernel's choice for port 0).
inline std::uint16_t free_udp_port() {
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ::bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof address);
  socklen_t length = sizeof address;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&address), &length);
  ::close(fd);
  return ntohs(address.sin_port);
}

}  // namespace saloam::test
