#pragma once
// One KITTI scan as HDL-64E firings: each point goes to its own laser (its KITTI line), in a
// firing whose encoder azimuth reproduces its horizontal angle (through the fitted rotational
// correction), at the raw distance whose decoded point is nearest it. Points share a
// firing when its one azimuth reproduces each within max_angle_error (2 mm); a point it does
// not reproduce opens another firing, so that no point is moved by more than that. (KITTI's
// re-distorted points lie on their cones but mostly not on one firing grid: a scan takes
// ~13x the sensor's firings, docs/simulator.md.)
//
// Firings run clockwise from the cut azimuth (KITTI's sweeps begin and end behind the car,
// where its motion compensation has its seam), 6 to a packet (single return).

#include <cstdint>
#include <vector>

#include "drivers/velodyne/encoder.hpp"
#include "tools/kitti2pcap/laser_fit.hpp"
#include "tools/sim/sensor/beam_table.hpp"

namespace saloam::kitti2pcap {

/// Why a point was not written.
enum class Unplaced : std::uint8_t { kRange, kResidual, kExtraLine, kSeam, kCount };
const char* to_string(Unplaced reason);

struct PackerConfig {
  double max_residual_m = 0.25;   ///< points farther than this from their laser's beam are not written
  double max_angle_error_m = 0.002;  ///< a point may share a firing if its azimuth moves it by less
  std::uint16_t cut_azimuth_cdeg = 18000;
  float min_range_m = 0.9F;       ///< the decoder's minimum range
  double max_rewrite_growth_m = 0.01;  ///< rewrite: a point moved farther off its beam than this is taken out (kSeam)
};

/// Where one written point is: packet within the scan, block, channel.
struct Slot {
  std::uint32_t packet = 0;
  std::uint8_t block = 0, channel = 0;
};

struct PackedScan {
  std::vector<velodyne::FiringData> firings;  ///< a multiple of 6 (padded with empty firings)
  std::vector<std::int64_t> point_slot;       ///< per KITTI point: packet * 384 + block * 32 + channel, or -1
  std::vector<std::int32_t> point_firing;     ///< per KITTI point: its firing, or -1
  std::vector<double> residual_m;             ///< per point: distance from its laser's beam
  std::array<std::size_t, static_cast<std::size_t>(Unplaced::kCount)> unplaced{};
};

class ScanPacker {
 public:
  ScanPacker(const velodyne::SensorGeometry& geometry, const velodyne::FiringSchedule& schedule, const PackerConfig& config);
  /// `seam`: per point, non-zero to leave it out (counted as kSeam); empty: none.
  PackedScan pack(const LinedScan& scan, const std::vector<std::uint8_t>& seam = {}) const;
  /// Writes the points again into the slots `pack` gave them (the same firings and azimuths),
  /// from their final positions (`scan`: the same points, moved by a millimetre or so); a
  /// point that no longer fits its laser's beam or range is taken out and counted, and so is
  /// one that moved off its beam by more than `max_rewrite_growth_m` (kSeam: next to the seam,
  /// a point KITTI took as fired at one end of the sweep that its laser can only fire at the other).
  /// Points flagged in `seam` are taken out (kSeam).
  void rewrite(const LinedScan& scan, const std::vector<std::uint8_t>& seam, PackedScan& packed) const;

 private:
  // Point i into firing f at its laser's channel; false (counted) if it does not fit.
  bool write(const LinedScan& scan, std::size_t i, std::size_t f, PackedScan& out) const;

  const velodyne::SensorGeometry& geometry_;
  const velodyne::FiringSchedule& schedule_;
  sim::BeamTable beams_;
  PackerConfig config_;
};

}  // namespace saloam::kitti2pcap
