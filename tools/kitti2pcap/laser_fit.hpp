#pragma once
// A calibration derived from KITTI scans themselves, so that their points can be written as
// packets of a sensor whose geometry they fit.
//
// KITTI's .bin stores the points laser by laser (core/kitti split_scan_lines): line k of a
// scan is one laser. Per line, in the vertical plane of each point, a laser's beams form the
// cone z = rho tan V + vo / cos V (rho: horizontal distance from the axis, V: vertical
// correction, vo: vertical offset; the ROS equations with no distance or horizontal offset):
// a robust least-squares line fit gives V and vo. The rotational correction of each line is
// its phase relative to line 0 along the firing sequence (the circular mean of the angle to
// the nearest point of line 0, modulo the firing step), so that the points of one firing of
// the real sensor get one common encoder azimuth again.

#include <cstdint>
#include <vector>

#include "core/kitti/kitti_scan.hpp"
#include "drivers/velodyne/calibration.hpp"

namespace saloam::kitti2pcap {

/// One scan with its lines.
struct LinedScan {
  std::vector<kitti::KittiPoint> points;
  std::vector<std::uint8_t> line;  ///< per point, 0 = top laser
  std::size_t line_count = 0;
};

LinedScan split_lines(std::vector<kitti::KittiPoint> points);

struct LaserFit {
  double vert_correction_rad = 0.0;
  double vert_offset_m = 0.0;
  double rot_correction_rad = 0.0;
  std::size_t points = 0;
  double rms_residual_m = 0.0;  ///< perpendicular distance from the cone, inliers
  double phase_coherence = 1.0;  ///< |mean of exp(i phase)| of the rotational phase: 1 = every point on the firing grid
};

struct CalibrationFit {
  velodyne::Calibration calibration;  ///< 64 lasers: laser k = line k (0-31 upper block, 32-63 lower)
  std::vector<LaserFit> lasers;
  double firing_step_deg = 0.0;        ///< median angle between consecutive points of a line
};

/// One laser's cone (vertical correction, offset, rms) by robust least squares.
void fit_cone(const std::vector<const kitti::KittiPoint*>& points, LaserFit& out);

/// Fits every line of the scans (all must have 64 lines; throws std::invalid_argument
/// naming the scan otherwise).
CalibrationFit fit_calibration(const std::vector<LinedScan>& scans);

}  // namespace saloam::kitti2pcap
