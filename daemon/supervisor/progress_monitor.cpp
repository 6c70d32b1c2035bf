#include "daemon/supervisor/progress_monitor.hpp"

#include <fmt/format.h>

namespace saloam::supervisor {

const std::vector<Stall>& ProgressMonitor::check(std::int64_t now_ns, std::span<const StageProbe> probes) {
  if (tracks_.size() != probes.size()) {
    tracks_.assign(probes.size(), Track{});
    for (std::size_t i = 0; i < probes.size(); ++i) {
      tracks_[i] = {probes[i].heartbeat, probes[i].finished, now_ns, now_ns};
    }
  }
  stalls_.clear();
  for (std::size_t i = 0; i < probes.size(); ++i) {
    const StageProbe& p = probes[i];
    Track& t = tracks_[i];
    if (p.heartbeat != t.heartbeat) {
      t.heartbeat = p.heartbeat;
      t.heartbeat_ns = now_ns;
    }
    const std::uint64_t pending = p.accepted > p.finished ? p.accepted - p.finished : 0;
    if (p.finished != t.finished || pending == 0) {
      t.finished = p.finished;
      t.progress_ns = now_ns;
    }
    const double loop_age_s = static_cast<double>(now_ns - t.heartbeat_ns) * 1e-9;
    const double work_age_s = static_cast<double>(now_ns - t.progress_ns) * 1e-9;
    if (p.has_loop && now_ns - t.heartbeat_ns > stall_timeout_ns_) {
      stalls_.push_back({std::string(p.name), fmt::format("its loop stopped {:.1f} s ago", loop_age_s)});
    } else if (now_ns - t.progress_ns > stall_timeout_ns_) {
      stalls_.push_back(
          {std::string(p.name), fmt::format("{} items pending, none finished for {:.1f} s", pending, work_age_s)});
    }
  }
  return stalls_;
}

}  // namespace saloam::supervisor
