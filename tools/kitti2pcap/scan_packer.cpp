#include "tools/kitti2pcap/scan_packer.hpp"

#include <algorithm>
#include <bitset>
#include <cmath>
#include <numeric>

namespace saloam::kitti2pcap {

const char* to_string(Unplaced reason) {
  switch (reason) {
    case Unplaced::kRange: return "range outside the encoder's span";
    case Unplaced::kResidual: return "too far from its laser's beam";
    case Unplaced::kExtraLine: return "beyond the 64th laser line";
    case Unplaced::kSeam: return "at the seam, fired at the other end of the sweep than its laser allows";
    default: return "?";
  }
}

ScanPacker::ScanPacker(const velodyne::SensorGeometry& geometry, const velodyne::FiringSchedule& schedule,
                       const PackerConfig& config)
    : geometry_(geometry), schedule_(schedule), beams_(geometry), config_(config) {}

PackedScan ScanPacker::pack(const LinedScan& scan, const std::vector<std::uint8_t>& seam) const {
  PackedScan out;
  const std::size_t n = scan.points.size();
  out.point_slot.assign(n, -1);
  out.residual_m.assign(n, 0.0);
  out.point_firing.assign(n, -1);
  // Encoder azimuth each point needs (continuous, 0.01 deg), from its angle and its laser's
  // rotational correction: the decoder's angle is rot_correction - azimuth.
  std::vector<double> azimuth(n, 0.0);
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < n; ++i) {
    if (scan.line[i] >= 64) {
      ++out.unplaced[static_cast<std::size_t>(Unplaced::kExtraLine)];
      continue;
    }
    if (i < seam.size() && seam[i]) {
      ++out.unplaced[static_cast<std::size_t>(Unplaced::kSeam)];
      continue;
    }
    const auto& p = scan.points[i];
    const double phi_cdeg = std::atan2(p.y_m, p.x_m) * 18000.0 / M_PI;
    const double rot_cdeg = geometry_.calibration().lasers[scan.line[i]].rot_correction_rad * 18000.0 / M_PI;
    azimuth[i] = std::fmod(rot_cdeg - phi_cdeg + 72000.0, 36000.0);
    order.push_back(i);
  }
  // Clockwise from the cut.
  auto key = [&](std::size_t i) { return std::fmod(azimuth[i] - config_.cut_azimuth_cdeg + 36000.0, 36000.0); };
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return key(a) < key(b); });

  // Greedy firings: a point joins the open firing if its laser is free there and the
  // firing's azimuth moves it by less than max_angle_error; otherwise it opens one.
  std::bitset<64> used;
  double firing_key = -1e9;
  for (std::size_t i : order) {
    const auto& p = scan.points[i];
    const double rho = std::max(0.1, static_cast<double>(std::hypot(p.x_m, p.y_m)));
    const double tolerance_cdeg = std::min(2.0, config_.max_angle_error_m / rho * 18000.0 / M_PI);
    const int laser = scan.line[i];
    if (out.firings.empty() || used[static_cast<std::size_t>(laser)] || std::abs(key(i) - firing_key) > tolerance_cdeg) {
      velodyne::FiringData firing;
      firing_key = std::min(std::round(key(i)), 35999.0);  // 36000 would be the next scan's cut
      firing.azimuth_cdeg = static_cast<std::uint16_t>(std::fmod(firing_key + config_.cut_azimuth_cdeg, 36000.0));
      out.firings.push_back(firing);
      used.reset();
    }
    if (write(scan, i, out.firings.size() - 1, out)) used[static_cast<std::size_t>(laser)] = true;
  }
  // Whole packets: pad with empty firings continuing the last azimuth.
  const auto per_packet = static_cast<std::size_t>(schedule_.firings_per_packet());
  while (out.firings.empty() || out.firings.size() % per_packet != 0) {
    velodyne::FiringData firing;
    firing.azimuth_cdeg = out.firings.empty() ? config_.cut_azimuth_cdeg : out.firings.back().azimuth_cdeg;
    out.firings.push_back(firing);
  }
  return out;
}

bool ScanPacker::write(const LinedScan& scan, std::size_t i, std::size_t f, PackedScan& out) const {
  const auto& p = scan.points[i];
  const int laser = scan.line[i];
  const std::uint16_t az = out.firings[f].azimuth_cdeg;
  const velodyne::Beam beam = beams_.beam(laser, az);
  const Eigen::Vector3d q(p.x_m, p.y_m, p.z_m);
  const double along = (q - beam.origin_m).dot(beam.direction);
  out.residual_m[i] = (q - beam.origin_m - along * beam.direction).norm();
  if (out.residual_m[i] > config_.max_residual_m) {
    ++out.unplaced[static_cast<std::size_t>(Unplaced::kResidual)];
    return false;
  }
  const auto raw = beams_.raw_distance(laser, az, beam, along);
  if (!raw || along < config_.min_range_m) {
    ++out.unplaced[static_cast<std::size_t>(Unplaced::kRange)];
    return false;
  }
  // Laser k is channel k % 32 of the upper (k < 32) or lower block of the firing.
  const int block_in_firing = laser < 32 ? 0 : 1;
  const int channel = laser % 32;
  const float remission = std::clamp(p.remission, 0.0F, 1.0F);
  out.firings[f].blocks[static_cast<std::size_t>(block_in_firing)][static_cast<std::size_t>(channel)] = {
      *raw, static_cast<std::uint8_t>(std::lround(remission * 255.0F))};
  const int per_packet = schedule_.firings_per_packet();
  const auto packet = static_cast<std::int64_t>(f / static_cast<std::size_t>(per_packet));
  const int block = schedule_.block_index(static_cast<int>(f % static_cast<std::size_t>(per_packet)), block_in_firing);
  out.point_slot[i] = packet * 384 + block * 32 + channel;
  out.point_firing[i] = static_cast<std::int32_t>(f);
  return true;
}

void ScanPacker::rewrite(const LinedScan& scan, const std::vector<std::uint8_t>& seam, PackedScan& packed) const {
  for (std::size_t i = 0; i < packed.point_firing.size(); ++i) {
    if (packed.point_firing[i] < 0) continue;
    const auto f = static_cast<std::size_t>(packed.point_firing[i]);
    const double before_m = packed.residual_m[i];
    const bool flagged = i < seam.size() && seam[i];
    bool placed = !flagged && write(scan, i, f, packed);
    if (flagged || (placed && packed.residual_m[i] > before_m + config_.max_rewrite_growth_m)) {
      ++packed.unplaced[static_cast<std::size_t>(Unplaced::kSeam)];
      placed = false;
    }
    if (!placed) {
      const int laser = scan.line[i];
      packed.firings[f].blocks[laser < 32 ? 0u : 1u][static_cast<std::size_t>(laser % 32)] = {};
      packed.point_slot[i] = -1;
      packed.point_firing[i] = -1;
    }
  }
}

}  // namespace saloam::kitti2pcap
