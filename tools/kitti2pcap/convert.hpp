#pragma once
// saloam-kitti2pcap's work: KITTI/SemanticKITTI folders -> a pcap of HDL-64E S2 packets, the
// calibration they were encoded with, the label sidecar, and the round-trip figures (the
// pcap decoded again by our decoder and scan assembler, compared point by point).
//
// KITTI scans are motion-compensated: every point is where it would be seen from the sensor
// at one reference time of the sweep. The conversion undoes that (motion_fit.hpp): it
// estimates each sweep's motion, moves every point back to the sensor pose at its own firing
// time, and writes packets whose per-point times are those firing times, so the pcap is
// motion-distorted like a real capture and is replayed with deskew on. The motion is written
// next to the pcap (<stem>.motion.txt) so that deskewing it returns KITTI's points.

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "tools/kitti2pcap/motion_fit.hpp"
#include "tools/kitti2pcap/scan_packer.hpp"

namespace saloam::kitti2pcap {

struct ConvertConfig {
  std::filesystem::path velodyne_dir;  ///< NNNNNN.bin
  std::filesystem::path labels_dir;    ///< NNNNNN.label (empty: no sidecar)
  std::filesystem::path times_file;    ///< KITTI times.txt (empty: 10 Hz)
  std::filesystem::path poses_file;    ///< KITTI poses (cam0 frame) for the yaw rate the cones cannot see (empty: yaw 0)
  std::filesystem::path calib_file;    ///< KITTI calib.txt (Tr) for poses_file (needed with it)
  std::size_t first = 0;               ///< first scan (index in name order)
  std::size_t count = 0;               ///< scans (0: all from first)
  std::filesystem::path pcap;          ///< output; <stem>.calib.yaml and <stem>.labels next to it
  PackerConfig packer;
  bool redistort = true;               ///< undo KITTI's motion compensation (false: write the points as compensated)
  SweepModel sweep;
  MotionFitConfig motion;
  std::int64_t start_device_ns = 5'000'000'000;  ///< device time of the first scan, ns past the hour
  std::int64_t epoch_hour_ns = 1'704'110'400'000'000'000;  ///< capture time of that hour (UTC)
};

struct ScanReport {
  std::string name;
  std::size_t points = 0, written = 0, decoded = 0, within_1cm = 0, within_2cm = 0, within_5cm = 0;
  /// The same for the decoded points as they are, without deskewing (the size of the compensation).
  std::size_t raw_within_1cm = 0, raw_within_2cm = 0, raw_within_5cm = 0;
  double raw_worst_m = 0.0;
  double pose_step_m = 0.0;           ///< the poses' translation from this scan to the next (0 without poses)
  double worst_fraction_error = 0.0;  ///< |decoded sweep fraction - the one the point was re-distorted at|
  ScanMotion motion;
  std::array<std::size_t, static_cast<std::size_t>(Unplaced::kCount)> unplaced{};
  std::size_t firings = 0, packets = 0;
  double worst_m = 0.0;
  bool labelled = false;
};

struct ConvertReport {
  std::vector<ScanReport> scans;
  std::filesystem::path calibration, sidecar, motion;
  MotionFit motion_fit;  ///< empty without re-distortion
  double firing_step_deg = 0.0;
  std::size_t relined_points = 0;  ///< points at KITTI's line boundary (straight ahead) moved to the neighbouring laser
  std::vector<LaserFit> lasers;
  ScanReport total() const;
};

/// Throws std::invalid_argument / kitti::KittiFileError naming the file on bad input.
ConvertReport convert(const ConvertConfig& config);

}  // namespace saloam::kitti2pcap
