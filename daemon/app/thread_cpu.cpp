#include "daemon/app/thread_cpu.hpp"

#include <pthread.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

namespace saloam::app {

std::vector<ThreadCpu> thread_cpu_times() {
  std::vector<ThreadCpu> out;
  const double ticks = static_cast<double>(::sysconf(_SC_CLK_TCK));
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator("/proc/self/task", error)) {
    std::ifstream in(entry.path() / "stat");
    std::string line;
    if (!std::getline(in, line)) continue;
    // pid (comm) state ppid ... : comm may hold spaces, so split after the last ')'.
    const auto open = line.find('(');
    const auto close = line.rfind(')');
    if (open == std::string::npos || close == std::string::npos) continue;
    ThreadCpu t;
    t.tid = std::stoi(line.substr(0, open));
    t.name = line.substr(open + 1, close - open - 1);
    std::istringstream fields(line.substr(close + 2));
    std::string field;
    unsigned long long utime = 0, stime = 0;
    for (int i = 3; fields >> field; ++i) {  // field 3 is the state
      if (i == 14) utime = std::stoull(field);
      if (i == 15) {
        stime = std::stoull(field);
        break;
      }
    }
    t.cpu_s = static_cast<double>(utime + stime) / ticks;
    out.push_back(t);
  }
  std::sort(out.begin(), out.end(), [](const ThreadCpu& a, const ThreadCpu& b) { return a.tid < b.tid; });
  return out;
}

std::vector<ThreadCpu> merge_thread_cpu(const std::vector<ThreadCpu>& earlier, const std::vector<ThreadCpu>& now) {
  std::vector<ThreadCpu> out = now;
  for (const auto& old : earlier) {
    const auto same = std::find_if(out.begin(), out.end(), [&](const ThreadCpu& t) { return t.tid == old.tid; });
    if (same == out.end()) out.push_back(old);
  }
  std::sort(out.begin(), out.end(), [](const ThreadCpu& a, const ThreadCpu& b) { return a.tid < b.tid; });
  return out;
}

std::string describe_thread_cpu(const std::vector<ThreadCpu>& threads, double wall_s) {
  std::string text;
  for (const auto& t : threads) {
    text += fmt::format("{}{} {:.1f} % ({:.2f} s)", text.empty() ? "" : ", ", t.name,
                        wall_s > 0 ? 100.0 * t.cpu_s / wall_s : 0.0, t.cpu_s);
  }
  return text;
}

void name_this_thread(const char* name) { pthread_setname_np(pthread_self(), name); }

}  // namespace saloam::app
