#pragma once
// Runs a shell command for the systemd and packaging tests; returns its exit status and output.

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>

#include "tests/support/test_data.hpp"

namespace saloam::test {

struct CommandResult {
  int status = -1;
  std::string output;  ///< stdout and stderr
};

inline std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

inline CommandResult run_command(const std::string& command, const std::string& log_name) {
  const auto log = env_path("SALOAM_BUILD_DIR") / "tests" / (log_name + ".log");
  const int raw = std::system((command + " > " + log.string() + " 2>&1").c_str());
  std::ifstream in(log);
  std::ostringstream text;
  text << in.rdbuf();
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, text.str()};
}

}  // namespace saloam::test
