#include "tools/kitti2pcap/motion_fit.hpp"

#include <cmath>
#include <memory>
#include <stdexcept>

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include "core/odometry/deskew.hpp"

namespace saloam::kitti2pcap {

namespace {

constexpr int kLasers = 64;

Eigen::Quaterniond rotation_at(const Eigen::Isometry3d& T_start_end, double s) {
  // As core/odometry SweepMotion interpolates.
  return Eigen::Quaterniond::Identity().slerp(s, Eigen::Quaterniond(T_start_end.rotation()));
}

// Distance of a re-distorted point from its laser's cone z = a rho + b (a = tan V,
// b = vo / cos V), measured perpendicular to the cone's generator.
//   p_raw = exp((s_ref - s) r) p + (s_ref - s) exp(-s r) t   (the slerp model, exactly)
struct ConeResidual {
  double x, y, z, s, s_ref;
  template <typename T>
  bool operator()(const T* motion, const T* cone, T* residual) const {
    const T ds = T(s_ref - s);
    const T r_ds[3] = {ds * motion[0], ds * motion[1], ds * motion[2]};
    const T r_back[3] = {T(-s) * motion[0], T(-s) * motion[1], T(-s) * motion[2]};
    const T p[3] = {T(x), T(y), T(z)};
    T rotated[3], t_back[3];
    ceres::AngleAxisRotatePoint(r_ds, p, rotated);
    ceres::AngleAxisRotatePoint(r_back, motion + 3, t_back);
    const T px = rotated[0] + ds * t_back[0], py = rotated[1] + ds * t_back[1], pz = rotated[2] + ds * t_back[2];
    const T rho = ceres::sqrt(px * px + py * py + T(1e-12));
    residual[0] = (pz - cone[0] * rho - cone[1]) / ceres::sqrt(T(1.0) + cone[0] * cone[0]);
    return true;
  }
};

double cone_distance(const Eigen::Vector3d& p, double a, double b) {
  return (p.z() - a * std::hypot(p.x(), p.y()) - b) / std::sqrt(1.0 + a * a);
}

// rms of the distances below 0.1 m (the outliers of any fit left out, as the fit's loss does).
double rms_on_cones(const LinedScan& scan, const std::vector<LaserFit>& lasers) {
  double sum2 = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < scan.points.size(); ++i) {
    const LaserFit& l = lasers[scan.line[i]];
    const auto& q = scan.points[i];
    const double e = cone_distance({q.x_m, q.y_m, q.z_m}, std::tan(l.vert_correction_rad),
                                   l.vert_offset_m / std::cos(l.vert_correction_rad));
    if (std::abs(e) < 0.1) {
      sum2 += e * e;
      ++n;
    }
  }
  return n ? std::sqrt(sum2 / static_cast<double>(n)) : 0.0;
}

}  // namespace

double cone_distance_m(const Eigen::Vector3d& p, const LaserFit& laser) {
  return cone_distance(p, std::tan(laser.vert_correction_rad), laser.vert_offset_m / std::cos(laser.vert_correction_rad));
}

double SweepModel::fraction(double x_m, double y_m, double rot_correction_rad) const {
  const double angle_deg = (std::atan2(y_m, x_m) - rot_correction_rad) * 180.0 / M_PI;  // counter-clockwise
  const double turned = clockwise ? -angle_deg - start_azimuth_deg : angle_deg + start_azimuth_deg;
  double s = std::fmod(turned, 360.0) / 360.0;
  if (s < 0.0) s += 1.0;
  return s;
}

Eigen::Vector3d redistort(const Eigen::Isometry3d& T_start_end, double s_ref, const Eigen::Vector3d& p_ref, double s) {
  const odometry::SweepMotion motion(T_start_end);
  const Eigen::Vector3d p_start = motion.to_start(p_ref, s_ref);
  return rotation_at(T_start_end, s).conjugate() * (p_start - s * T_start_end.translation());
}

Eigen::Vector3d compensate(const Eigen::Isometry3d& T_start_end, double s_ref, const Eigen::Vector3d& p_raw, double s) {
  const odometry::SweepMotion motion(T_start_end);
  const Eigen::Vector3d p_start = motion.to_start(p_raw, s);
  return rotation_at(T_start_end, s_ref).conjugate() * (p_start - s_ref * T_start_end.translation());
}

LinedScan redistort_scan(const LinedScan& scan, const Eigen::Isometry3d& T_start_end, const SweepModel& model,
                         const std::vector<LaserFit>& cones) {
  constexpr double kSeam = 0.02;  // sweep fraction from the seam where both ends are tried
  LinedScan out = scan;
  for (std::size_t i = 0; i < out.points.size(); ++i) {
    auto& q = out.points[i];
    const Eigen::Vector3d p_ref(q.x_m, q.y_m, q.z_m);
    const double rot = out.line[i] < cones.size() ? cones[out.line[i]].rot_correction_rad : 0.0;
    // A fixed point s = fraction(p_raw(s)); `consistent` false if the iteration crossed the seam.
    struct Settled {
      Eigen::Vector3d p;
      bool consistent;
    };
    auto settle = [&](double s) {
      Eigen::Vector3d p = redistort(T_start_end, model.ref_fraction, p_ref, s);
      for (int k = 0; k < 4; ++k) {
        const double next = model.fraction(p.x(), p.y(), rot);
        if (std::abs(next - s) > 0.5) return Settled{p, false};
        s = next;
        p = redistort(T_start_end, model.ref_fraction, p_ref, s);
      }
      return Settled{p, std::abs(model.fraction(p.x(), p.y(), rot) - s) < 1e-3};
    };
    const double s0 = model.fraction(q.x_m, q.y_m, rot);
    Settled best = settle(s0);
    if ((s0 < kSeam || s0 > 1.0 - kSeam) && out.line[i] < cones.size()) {
      const Settled other = settle(s0 < kSeam ? 1.0 - 1e-9 : 0.0);
      const LaserFit& l = cones[out.line[i]];
      const double a = std::tan(l.vert_correction_rad), b = l.vert_offset_m / std::cos(l.vert_correction_rad);
      // The cone decides when it can (an upper laser's points hardly move off it); otherwise
      // the end whose time agrees with the point's azimuth.
      const double d_best = std::abs(cone_distance(best.p, a, b)), d_other = std::abs(cone_distance(other.p, a, b));
      if (std::abs(d_best - d_other) > 0.005 ? d_other < d_best : other.consistent && !best.consistent) {
        best = other;
      }
    }
    const Eigen::Vector3d& p = best.p;
    q.x_m = static_cast<float>(p.x());
    q.y_m = static_cast<float>(p.y());
    q.z_m = static_cast<float>(p.z());
  }
  return out;
}

MotionFit fit_motion(const std::vector<LinedScan>& scans, const SweepModel& model, const MotionFitConfig& config) {
  std::vector<std::vector<const kitti::KittiPoint*>> front(kLasers);
  for (const LinedScan& scan : scans) {
    for (std::size_t i = 0; i < scan.points.size(); ++i) {
      const auto& q = scan.points[i];
      if (scan.line[i] < kLasers && std::abs(model.fraction(q.x_m, q.y_m) - model.ref_fraction) < config.seed_fraction) {
        front[scan.line[i]].push_back(&q);
      }
    }
  }
  CalibrationFit cones;
  cones.lasers.resize(kLasers);
  for (int k = 0; k < kLasers; ++k) fit_cone(front[static_cast<std::size_t>(k)], cones.lasers[static_cast<std::size_t>(k)]);
  std::vector<std::array<double, 6>> motion(scans.size(), std::array<double, 6>{});
  for (std::size_t s = 0; s < scans.size() && s < config.yaw_rad_per_sweep.size(); ++s) motion[s][2] = config.yaw_rad_per_sweep[s];
  std::vector<std::array<double, 2>> cone(kLasers);
  for (int k = 0; k < kLasers; ++k) {
    const LaserFit& l = cones.lasers[static_cast<std::size_t>(k)];
    cone[static_cast<std::size_t>(k)] = {std::tan(l.vert_correction_rad), l.vert_offset_m / std::cos(l.vert_correction_rad)};
  }
  auto isometry = [](const std::array<double, 6>& m) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    const Eigen::Vector3d r(m[0], m[1], m[2]);
    if (r.norm() > 0) T.linear() = Eigen::AngleAxisd(r.norm(), r.normalized()).toRotationMatrix();
    T.translation() = Eigen::Vector3d(m[3], m[4], m[5]);
    return T;
  };
  MotionFit fit;
  fit.lasers = cones.lasers;
  auto take_cones = [&] {
    for (int k = 0; k < kLasers; ++k) {
      LaserFit& l = fit.lasers[static_cast<std::size_t>(k)];
      l.vert_correction_rad = std::atan(cone[static_cast<std::size_t>(k)][0]);
      l.vert_offset_m = cone[static_cast<std::size_t>(k)][1] * std::cos(l.vert_correction_rad);
    }
  };
  // Two rounds: the first takes each point's sweep fraction from its compensated azimuth, the
  // second from its azimuth re-distorted by the first round's motion (the compensation turns
  // points near the car by degrees, which biases the first round).
  ceres::CauchyLoss loss(config.loss_scale_m);
  const std::size_t step = std::max<std::size_t>(config.subsample, 1);
  for (int round = 0; round < 2; ++round) {
    ceres::Problem::Options options;
    options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    ceres::Problem problem(options);
    for (std::size_t s = 0; s < scans.size(); ++s) {
      const LinedScan& scan = scans[s];
      const LinedScan moved = round == 0 ? LinedScan{} : redistort_scan(scan, isometry(motion[s]), model, fit.lasers);
      for (std::size_t i = s % step; i < scan.points.size(); i += step) {
        const auto& q = scan.points[i];
        if (scan.line[i] >= kLasers) continue;
        const auto& at = round == 0 ? q : moved.points[i];
        auto* cost = new ceres::AutoDiffCostFunction<ConeResidual, 1, 6, 2>(
            new ConeResidual{q.x_m, q.y_m, q.z_m, model.fraction(at.x_m, at.y_m), model.ref_fraction});
        problem.AddResidualBlock(cost, &loss, motion[s].data(), cone[scan.line[i]].data());
      }
      // The cones cannot see the yaw rate: it stays as configured.
      problem.SetManifold(motion[s].data(), new ceres::SubsetManifold(6, {2}));
    }
    ceres::Solver::Options solver;
    solver.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
    solver.max_num_iterations = config.max_iterations;
    solver.num_threads = 1;  // deterministic
    solver.function_tolerance = 1e-10;
    solver.parameter_tolerance = 1e-10;
    ceres::Solver::Summary summary;
    ceres::Solve(solver, &problem, &summary);
    fit.iterations += static_cast<int>(summary.iterations.size());
    fit.final_cost = summary.final_cost;
    take_cones();
  }
  for (std::size_t s = 0; s < scans.size(); ++s) {
    ScanMotion m;
    m.T_start_end = isometry(motion[s]);
    m.rms_before_m = rms_on_cones(scans[s], cones.lasers);
    m.rms_after_m = rms_on_cones(redistort_scan(scans[s], m.T_start_end, model, fit.lasers), fit.lasers);
    fit.scans.push_back(m);
  }
  return fit;
}

}  // namespace saloam::kitti2pcap
