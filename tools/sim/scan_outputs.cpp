#include "tools/sim/scan_outputs.hpp"

#include <stdexcept>
#include <string>

#include "core/trajectory/kitti_io.hpp"
#include "core/trajectory/tum_io.hpp"
#include "tools/sim/output/preview.hpp"
#include "tools/sim/world/surface.hpp"

namespace saloam::sim {

ScanOutputs::ScanOutputs(const ScanOutputConfig& config, const Sensor& sensor,
                         std::function<Eigen::Isometry3d(std::int64_t)> pose_at_device_ns)
    : config_(config),
      sensor_(sensor),
      pose_at_(std::move(pose_at_device_ns)),
      sidecar_(config.labels, {config.cut_azimuth_cdeg, config.dual_return ? kSidecarFlagDualReturn : 0u}) {
  if (!config.semantic_kitti_dir.empty()) kitti_ = std::make_unique<SemanticKittiWriter>(config.semantic_kitti_dir);
  gt_.frame = trajectory::SensorFrame::kLidar;
  gt_.has_stamps = true;
}

void ScanOutputs::add_packet(std::uint64_t index, const PacketLabels& labels) {
  if (packets_.empty()) first_packet_ = index;
  if (index != first_packet_ + packets_.size()) throw std::logic_error("scan outputs: packets out of order");
  packets_.push_back(labels);
}

std::uint64_t ScanOutputs::last_packet_of(const Scan& scan) const {
  // The scan closed while the current packet was pushed: its last firing is in that packet
  // or, when the cut fell on the packet's first firing, in the one before.
  const std::int64_t last_firing = scan.device_stamp_ns + scan.duration_ns;
  const int firings = sensor_.schedule().firings_per_packet();
  for (std::uint64_t back = 0; back <= 1 && back <= current_packet_; ++back) {
    const std::uint64_t p = current_packet_ - back;
    if (last_firing >= sensor_.firing_ns(p, 0) && last_firing <= sensor_.firing_ns(p, firings - 1)) return p;
  }
  throw std::logic_error("scan outputs: scan " + std::to_string(scan.sequence) + " does not end near packet " +
                         std::to_string(current_packet_));
}

void ScanOutputs::on_scan(Scan&& scan) {
  const std::uint64_t last = last_packet_of(scan);
  const std::uint64_t first = last + 1 - scan.packet_count;
  if (first < first_packet_) throw std::logic_error("scan outputs: labels of the scan's first packet were dropped");
  scan_labels_.resize(scan.points.size());
  for (std::size_t i = 0; i < scan.points.size(); ++i) {
    const LidarPoint& p = scan.points[i];
    const PacketLabels& labels = packets_[first + p.packet - first_packet_];
    const std::uint32_t label = labels[p.block][p.channel];
    scan_labels_[i] = label;
    const std::uint16_t semantic = label::semantic_of(label);
    ++stats_.points_by_class[semantic];
    if (label::is_moving(semantic)) {
      ++stats_.moving_points;
      stats_.moving_instances.insert(label::instance_of(label));
    }
  }
  sidecar_.write_scan(static_cast<std::uint32_t>(scan.sequence), scan_labels_);
  // Ground truth at the scan's last firing: the pipeline reports each pose at scan end.
  const std::int64_t end_ns = scan.device_stamp_ns + scan.duration_ns;
  Eigen::Isometry3d T = pose_at_(end_ns);
  if (gt_.empty()) T_first_inverse_ = config_.gt_in_path_world ? Eigen::Isometry3d::Identity() : T.inverse();
  gt_.poses.push_back({end_ns, T_first_inverse_ * T});
  if (kitti_) kitti_->write_scan(scan, scan_labels_);
  if (!config_.preview_png.empty() && !preview_written_ && scan.sequence <= config_.preview_scan) {
    // Keep the newest scan up to the chosen one: a short drive still gets a preview.
    preview_points_.clear();
    for (const auto& p : scan.points) preview_points_.emplace_back(p.x_m, p.y_m, p.z_m);
    preview_labels_ = scan_labels_;
    if (scan.sequence == config_.preview_scan) write_preview();
  }
  if (!config_.map_png.empty() && scan.sequence % 5 == 0) {
    // Each point with the pose at its own firing time: a sharp map means the motion
    // distortion in the packets matches the ground truth. Every 3rd point of the first 200
    // map scans, then every 6th, 12th, ...: a long drive stays within ~5 M points.
    const std::size_t stride = std::size_t{3} << std::min<std::uint64_t>(scan.sequence / 1000, 16);
    for (std::size_t i = 0; i < scan.points.size(); i += stride) {
      const LidarPoint& p = scan.points[i];
      const Eigen::Vector3d world = pose_at_(scan.device_stamp_ns + p.time_offset_ns) * Eigen::Vector3d(p.x_m, p.y_m, p.z_m);
      map_points_.push_back(world.cast<float>());
      map_labels_.push_back(scan_labels_[i]);
    }
  }
  ++stats_.scans;
  stats_.points += scan.points.size();
  // Packets before this scan's last one are no longer needed (the next scan starts there).
  while (first_packet_ < last && !packets_.empty()) {
    packets_.pop_front();
    ++first_packet_;
  }
}

void ScanOutputs::write_preview() {
  write_preview_png(config_.preview_png, preview_points_, preview_labels_, Eigen::Vector2f::Zero());
  preview_written_ = true;
}

void ScanOutputs::finish() {
  if (!config_.preview_png.empty() && !preview_written_ && !preview_points_.empty()) write_preview();
  if (!config_.map_png.empty() && !map_points_.empty()) {
    Eigen::AlignedBox2f box;
    for (const auto& p : map_points_) box.extend(p.head<2>());
    PreviewConfig map;
    map.size_px = 2000;
    map.half_extent_m = 0.5 * static_cast<double>(box.sizes().maxCoeff()) + 5.0;
    write_preview_png(config_.map_png, map_points_, map_labels_, box.center(), map);
  }
  sidecar_.close();
  if (!config_.gt_kitti.empty()) trajectory::write_kitti_poses(gt_, config_.gt_kitti);
  if (!config_.gt_tum.empty()) trajectory::write_tum(gt_, config_.gt_tum);
  if (kitti_) kitti_->close(gt_);
}

}  // namespace saloam::sim
