#include "tools/listen/listen_output.hpp"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

#include "drivers/can/pose_frames.hpp"
#include "core/trajectory/tum_io.hpp"
#include "drivers/udp_pose/status_report.hpp"

namespace saloam::listen {

std::uint64_t SequenceTracker::observe(std::uint64_t value) {
  std::uint64_t skipped = 0;
  if (last_) {
    const std::uint64_t step = (value + modulo_ - *last_) % modulo_;
    if (step == 0 || step > modulo_ / 2) {
      ++out_of_order_;
      return 0;  // keep the highest value seen as the reference
    }
    skipped = step - 1;
    lost_ += skipped;
  }
  last_ = value;
  return skipped;
}

ListenOutput::ListenOutput(bool quiet, const std::filesystem::path& tum_path) : quiet_(quiet), tum_path_(tum_path) {
  if (!tum_path.empty()) {
    tum_ = std::fopen(tum_path.c_str(), "w");
    if (!tum_) throw std::runtime_error(fmt::format("--tum {}: cannot write: {}", tum_path.string(), std::strerror(errno)));
  }
}

ListenOutput::~ListenOutput() {
  if (tum_) std::fclose(tum_);
}

void ListenOutput::pose(const char* source, std::uint64_t sequence, const PoseEstimate& pose) {
  ++totals.poses;
  const Eigen::Vector3d p = pose.T_world_lidar.translation();
  if (tum_ && (!last_tum_stamp_ns_ || pose.sensor_stamp_ns > *last_tum_stamp_ns_)) {
    // TUM: time (s) tx ty tz qx qy qz qw, time = the sensor time of validity.
    std::fputs(trajectory::tum_line({pose.sensor_stamp_ns, pose.T_world_lidar}).c_str(), tum_);
    last_tum_stamp_ns_ = pose.sensor_stamp_ns;
  }
  if (quiet_) return;
  const Eigen::Vector3d rpy = can::roll_pitch_yaw(pose.T_world_lidar.rotation()) * (180.0 / std::numbers::pi);
  fmt::print("{} pose seq={} scan={} t={:.6f} p=({:.3f}, {:.3f}, {:.3f}) rpy_deg=({:.3f}, {:.3f}, {:.3f}) "
             "v=({:.2f}, {:.2f}, {:.2f}) status=0x{:02X} degenerate=0x{:02X} labels={}\n",
             source, sequence, pose.scan_sequence, static_cast<double>(pose.sensor_stamp_ns) * 1e-9, p.x(), p.y(),
             p.z(), rpy.x(), rpy.y(), rpy.z(), pose.v_world_mps.x(), pose.v_world_mps.y(), pose.v_world_mps.z(),
             pose.status, pose.degenerate_axes, udp_pose::to_string(pose.label_source));
}

void ListenOutput::line(const std::string& text) {
  if (!quiet_) fmt::print("{}\n", text);
}

void ListenOutput::problem(const std::string& text) {
  if (problems_printed_++ < 100) fmt::print(stderr, "problem: {}\n", text);
}

bool ListenOutput::finish() {
  bool ok = true;
  if (tum_) {
    // A full disk shows at the flush: check it, or the trajectory is silently cut short.
    const bool written = std::ferror(tum_) == 0 && std::fflush(tum_) == 0;
    const int error = errno;
    ok = std::fclose(tum_) == 0 && written;
    tum_ = nullptr;
    if (!ok) fmt::print(stderr, "saloam-listen: error: --tum {}: write failed: {}\n", tum_path_.string(), std::strerror(error));
  }
  const auto& t = totals;
  fmt::print("summary: poses={} status={} crc_errors={} malformed={} sequence_gaps={} lost={} out_of_order={} "
             "foreign={} incomplete={}\n",
             t.poses, t.status, t.crc_errors, t.malformed, t.sequence_gaps, t.lost, t.out_of_order, t.foreign,
             t.incomplete);
  std::fflush(stdout);
  return ok;
}

}  // namespace saloam::listen
