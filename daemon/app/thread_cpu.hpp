#pragma once
// CPU time per thread of this process, from /proc/self/task/*/stat (utime + stime), for the
// log at exit and the benchmark figures.

#include <cstdint>
#include <string>
#include <vector>

namespace saloam::app {

struct ThreadCpu {
  int tid = 0;
  std::string name;        ///< comm (pthread_setname_np)
  double cpu_s = 0.0;      ///< user + system time
};

std::vector<ThreadCpu> thread_cpu_times();
/// `earlier` updated with `now` (threads that exited since keep their last figure).
std::vector<ThreadCpu> merge_thread_cpu(const std::vector<ThreadCpu>& earlier, const std::vector<ThreadCpu>& now);
/// "saloam-decode 2.1 % (0.63 s), ..." over `wall_s` seconds of run time.
std::string describe_thread_cpu(const std::vector<ThreadCpu>& threads, double wall_s);
/// Names the calling thread (at most 15 characters).
void name_this_thread(const char* name);

}  // namespace saloam::app
