#pragma once
// KITTI's motion compensation, estimated and undone.
//
// KITTI moved every point from the sensor pose at its firing time to the pose at one
// reference time of the sweep, so a laser's points no longer lie on its cone. Model: the
// sweep's motion is T_start_end (the pose at the sweep's last firing in the frame of its first),
// interpolated as our deskew does (core/odometry SweepMotion: slerp of the rotation, linear
// translation, over the sweep fraction s = firing time / sweep duration). KITTI's point p_ref,
// in the frame of the sensor at s_ref, was fired from the pose at s:
//     p_raw = T(s)^-1 T(s_ref) p_ref,    T(s) = (slerp(I, q, s), s t).
// s is a point's azimuth within the sweep (the sensor turns clockwise seen from above,
// from the cut behind the car). The fit chooses T_start_end per scan jointly with each laser's
// cone (z = rho tan V + vo / cos V), so that the re-distorted points lie on their cones.
//
// The yaw rate leaves every cone unchanged (a rotation about the axis only moves points along
// their cones), so the fit cannot see it: it stays as given (MotionFitConfig::yaw_rad_per_sweep,
// from KITTI's poses when the sequence has them, see convert.cpp).

#include <vector>

#include <Eigen/Geometry>

#include "tools/kitti2pcap/laser_fit.hpp"

namespace saloam::kitti2pcap {

/// The sweep model shared by the re-distortion, the fit and the round trip.
struct SweepModel {
  double ref_fraction = 0.5;            ///< KITTI's reference time as a sweep fraction (0.5: facing forward)
  double start_azimuth_deg = 180.0;     ///< where the sweep begins (behind the car), Velodyne azimuth (clockwise)
  bool clockwise = true;                ///< the sensor's turning direction seen from above
  /// Sweep fraction 0..1 of a point from its horizontal angle and its laser's rotational
  /// correction (the encoder azimuth that fires it is rot - angle).
  double fraction(double x_m, double y_m, double rot_correction_rad = 0.0) const;
};

/// Signed distance of a point from a laser's cone, m.
double cone_distance_m(const Eigen::Vector3d& p, const LaserFit& laser);

/// p_raw = T(s)^-1 T(s_ref) p_ref.
Eigen::Vector3d redistort(const Eigen::Isometry3d& T_start_end, double s_ref, const Eigen::Vector3d& p_ref, double s);
/// The inverse, through core/odometry's deskew (SweepMotion::to_start), then into the frame at s_ref.
Eigen::Vector3d compensate(const Eigen::Isometry3d& T_start_end, double s_ref, const Eigen::Vector3d& p_raw, double s);

struct MotionFitConfig {
  std::size_t subsample = 12;          ///< every n-th point of each scan enters the fit
  double loss_scale_m = 0.02;          ///< Cauchy loss scale on the distance from the cone, m
  int max_iterations = 60;             ///< Levenberg-Marquardt iterations
  std::vector<double> yaw_rad_per_sweep;  ///< per scan, the yaw over its sweep, kept as given (empty: 0)
  double seed_fraction = 0.125;        ///< cones are seeded from points within this sweep fraction of the reference
};

struct ScanMotion {
  Eigen::Isometry3d T_start_end = Eigen::Isometry3d::Identity();
  double rms_before_m = 0.0;  ///< rms distance from the seed cones, compensated points, inliers (< 0.1 m)
  double rms_after_m = 0.0;   ///< the same after re-distortion
};

struct MotionFit {
  std::vector<ScanMotion> scans;
  std::vector<LaserFit> lasers;  ///< cones of the joint fit (rotational phase not fitted here)
  int iterations = 0;
  double final_cost = 0.0;
};

/// Joint Ceres fit (needs 64-line scans). The cones are seeded from the points fired within
/// `seed_fraction` of the reference time, which the compensation hardly moved.
MotionFit fit_motion(const std::vector<LinedScan>& scans, const SweepModel& model, const MotionFitConfig& config);

/// The scan with every point re-distorted at the sweep fraction of its own re-distorted
/// azimuth (a fixed point: the compensation turns points near the sensor by degrees). Near the
/// seam a point may be taken as fired at the sweep's start or end: the one that puts it on
/// its laser's cone wins. The cones' rotational corrections enter the sweep fraction.
LinedScan redistort_scan(const LinedScan& scan, const Eigen::Isometry3d& T_start_end, const SweepModel& model,
                         const std::vector<LaserFit>& cones);

}  // namespace saloam::kitti2pcap
