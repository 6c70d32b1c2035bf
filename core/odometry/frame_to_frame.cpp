#include "core/odometry/frame_to_frame.hpp"

#include <algorithm>
#include <chrono>

#include <ceres/solver.h>

#include "core/odometry/deskew.hpp"
#include "core/odometry/se3.hpp"
#include "core/residuals/solver_options.hpp"

namespace saloam::odometry {
namespace {

using Clock = std::chrono::steady_clock;

double elapsed_ms(Clock::time_point since) {
  return std::chrono::duration<double, std::milli>(Clock::now() - since).count();
}

Eigen::Vector3d position(const features::FeaturePoint& p) { return {p.x_m, p.y_m, p.z_m}; }

// How far a round moved the estimate: the translation's change plus the arc the rotation's
// change sweeps at 10 m, about the range of the features that pin it.
double step_m(const Eigen::Isometry3d& before, const Eigen::Isometry3d& after) {
  constexpr double kLeverM = 10.0;
  const Eigen::Isometry3d change = before.inverse() * after;
  return change.translation().norm() + kLeverM * Eigen::AngleAxisd(change.rotation()).angle();
}

}  // namespace

FrameToFrame::FrameToFrame(OdometryConfig config, parallel::HelperThread* helper)
    : config_(config), helper_(helper), huber_(config.huber_m) {}

std::size_t FrameToFrame::group_of(const features::FeaturePoint& p, features::FeatureMode mode) {
  return mode == features::FeatureMode::kSemantic ? static_cast<std::size_t>(p.group)
                                                  : static_cast<std::size_t>(semantic::LabelGroup::kInvalid);
}

Eigen::Isometry3d FrameToFrame::motion() const {
  return make_isometry(motion_.rotation(), motion_.translation());
}

void FrameToFrame::reset() {
  has_reference_ = false;
  has_velocity_ = false;
  held_since_used_ = 0;
  velocity_ = Eigen::Isometry3d::Identity();
  for (auto& index : edge_reference_) index.build({});
  for (auto& index : plane_reference_) index.build({});
}

void FrameToFrame::restart() {
  reset();
  started_ = false;
  sweep_ = Eigen::Isometry3d::Identity();
  T_odom_lidar_ = Eigen::Isometry3d::Identity();
}

void FrameToFrame::hold(std::uint32_t reason, std::int64_t scan_end_stamp_ns, OdometryOutput& out) {
  out.scan_end_stamp_ns = scan_end_stamp_ns;
  out.status = reason | kOdometryHeld;
  out.T_odom_lidar = T_odom_lidar_;
  out.T_prev_curr = Eigen::Isometry3d::Identity();
  out.degeneracy = Degeneracy{};
  out.correspondences = CorrespondenceCounts{};
  out.features.clear();
  // The next usable scan is more than one interval from this reference: it starts afresh
  // from the prediction rather than matching across the gap.
  has_reference_ = false;
  ++held_since_used_;
}

void FrameToFrame::process(const features::FeatureSet& current, std::int64_t scan_end_stamp_ns, OdometryOutput& out) {
  if (register_scan(current, scan_end_stamp_ns, out)) update_reference(current, out);
}

bool FrameToFrame::register_scan(const features::FeatureSet& current, std::int64_t scan_end_stamp_ns,
                                 OdometryOutput& out) {
  if (current.sharp_edges.size() + current.flat_planes.size() < config_.min_features ||
      current.edges.size() + current.planes.size() < config_.min_features) {
    hold(kOdometryTooFewFeatures, scan_end_stamp_ns, out);
    return false;
  }
  out.scan_end_stamp_ns = scan_end_stamp_ns;
  out.status = 0;
  out.degeneracy = Degeneracy{};
  out.correspondences = CorrespondenceCounts{};
  out.timings.association_ms = out.timings.solve_ms = out.timings.degeneracy_ms = out.timings.deskew_ms = 0.0;
  out.timings.reference_ms = 0.0;

  sweep_ = velocity_;  // motion within this sweep, for deskew
  if (has_reference_) {
    motion_.set(velocity_);  // constant velocity: the initial guess
    if (!config_.deskew) {
      associate_and_solve(current, false, out);
    } else if (config_.deskew_model == DeskewModel::kJointAloam) {
      associate_and_solve(current, true, out);
    } else {
      const auto deskew_start = Clock::now();
      predicted_.clear();
      predicted_.mode = current.mode;
      reproject_to_sweep_end(current.sharp_edges, velocity_, true, predicted_.sharp_edges);
      reproject_to_sweep_end(current.flat_planes, velocity_, true, predicted_.flat_planes);
      out.timings.deskew_ms += elapsed_ms(deskew_start);
      associate_and_solve(predicted_, false, out);
    }
    sweep_ = motion();
    if ((out.status & kOdometryPredicted) == 0) {
      velocity_ = sweep_;
      has_velocity_ = true;
    }
  } else if (!started_) {
    out.status |= kOdometryFirstScan;  // the odometry frame is this scan's end
    motion_.set(Eigen::Isometry3d::Identity());
  } else {
    out.status |= kOdometryPredicted;  // after held scans: predict across the gap
    motion_.set(scale_motion(velocity_, static_cast<double>(held_since_used_ + 1)));
  }
  out.T_prev_curr = motion();
  T_odom_lidar_ = T_odom_lidar_ * out.T_prev_curr;
  out.T_odom_lidar = T_odom_lidar_;
  return true;
}

void FrameToFrame::update_reference(const features::FeatureSet& current, OdometryOutput& out) {
  const auto start = Clock::now();  // the final estimate re-projects the reference
  out.features.clear();
  out.features.scan_sequence = current.scan_sequence;
  out.features.mode = current.mode;
  reproject_to_sweep_end(current.edges, sweep_, config_.deskew, out.features.edges);
  reproject_to_sweep_end(current.planes, sweep_, config_.deskew, out.features.planes);
  build_reference(out.features);
  out.timings.reference_ms = elapsed_ms(start);
  started_ = true;
  has_reference_ = true;
  held_since_used_ = 0;
}

void FrameToFrame::build_reference(const features::FeatureSet& deskewed) {
  const auto split_build = [this, &deskewed](const std::vector<features::FeaturePoint>& points,
                                             std::array<FeatureIndex, kGroups>& reference) {
    for (auto& group : split_) group.clear();
    for (const auto& p : points) split_[group_of(p, deskewed.mode)].push_back(p);  // stays ring-sorted
    for (std::size_t g = 0; g < kGroups; ++g) reference[g].build(split_[g]);
  };
  split_build(deskewed.edges, edge_reference_);
  split_build(deskewed.planes, plane_reference_);
}

void FrameToFrame::search(const features::FeatureSet& query, bool per_point_time, std::size_t begin,
                          std::size_t end) {
  const SearchGates gates{config_.max_squared_distance_m2, config_.nearby_rings};
  const SweepMotion estimate(motion());
  const std::size_t edges = query.sharp_edges.size();
  for (std::size_t k = begin; k < end; ++k) {
    Match& m = matches_[k];
    m.found = false;
    const bool edge = k < edges;
    const features::FeaturePoint& p = edge ? query.sharp_edges[k] : query.flat_planes[k - edges];
    const FeatureIndex& reference = (edge ? edge_reference_ : plane_reference_)[group_of(p, query.mode)];
    if (reference.size() == 0) continue;
    const double s = per_point_time ? p.sweep_fraction : 1.0;
    const Eigen::Vector3f at_start = estimate.to_start(position(p), s).cast<float>();
    if (edge) {
      m.found = reference.find_line(at_start, gates, m.a, m.b) && (m.a - m.b).squaredNorm() >= 1e-12;
    } else {
      m.found = reference.find_plane(at_start, gates, m.a, m.b, m.c) &&
                (m.a - m.b).cross(m.a - m.c).squaredNorm() >= 1e-12;  // collinear: no plane
    }
  }
}

void FrameToFrame::associate_and_solve(const features::FeatureSet& query, bool per_point_time, OdometryOutput& out) {
  const Eigen::Isometry3d initial_guess = motion();
  // With a velocity, the prediction is usually right to a centimetre or two: a round that
  // moved the estimate by less than reassociate_step_m (when set) would find almost the same
  // correspondences again, so the solve may stop there. Without one, until converged_step_m.
  const std::uint32_t min_rounds = has_velocity_ ? 1 : std::max(config_.rounds, config_.rounds_without_velocity);
  const std::uint32_t max_rounds =
      has_velocity_ ? config_.rounds : std::max(min_rounds, config_.max_rounds_without_velocity);
  const double enough_step_m = has_velocity_ ? config_.reassociate_step_m : config_.converged_step_m;
  for (std::uint32_t round = 0; round < max_rounds; ++round) {
    out.solve_rounds = round + 1;
    const auto association_start = Clock::now();
    residuals_.clear();  // the last round's problem is gone
    ceres::Problem problem(residuals::pooled_problem_options());
    motion_.add_to(problem);

    // The searches only read the reference and the estimate: in two halves, on two threads.
    // The residuals are then added in query order, so the problem is the same either way.
    const std::size_t edges = query.sharp_edges.size();
    matches_.resize(edges + query.flat_planes.size());
    parallel::for_halves(helper_, matches_.size(), [&](std::size_t begin, std::size_t end) {
      search(query, per_point_time, begin, end);
    });
    CorrespondenceCounts counts;
    for (std::size_t k = 0; k < matches_.size(); ++k) {
      const Match& m = matches_[k];
      if (!m.found) continue;
      const bool edge = k < edges;
      const features::FeaturePoint& p = edge ? query.sharp_edges[k] : query.flat_planes[k - edges];
      const double s = per_point_time ? p.sweep_fraction : 1.0;
      problem.AddResidualBlock(edge ? residuals_.edge(position(p), m.a, m.b, s)
                                    : residuals_.plane(position(p), m.a, m.b, m.c, s),
                               &huber_, motion_.q(), motion_.t());
      ++(edge ? counts.edges : counts.planes);
      ++counts.per_group[group_of(p, query.mode)];
    }
    out.correspondences = counts;
    out.timings.association_ms += elapsed_ms(association_start);

    if (counts.total() == 0) {
      if (round == 0) {
        out.status |= kOdometryNoCorrespondences | kOdometryPredicted;
        out.degeneracy.axes = kAxisX | kAxisY | kAxisZ | kAxisRoll | kAxisPitch | kAxisYaw;
        out.status |= kOdometryDegenerate;
      }
      return;  // keep the estimate of the previous round (or the prediction)
    }
    if (counts.total() < config_.warn_below_correspondences) out.status |= kOdometryFewCorrespondences;

    const Eigen::Isometry3d before_round = motion();
    const auto solve_start = Clock::now();
    const ceres::Solver::Options options =
        residuals::quiet_deterministic_options(ceres::DENSE_QR, config_.iterations_per_round);
    ceres::Solver::Summary summary;
    ceres::Solve(options, &problem, &summary);
    out.timings.solve_ms += elapsed_ms(solve_start);
    if (!summary.IsSolutionUsable()) {
      out.status |= kOdometrySolverFailed | kOdometryPredicted;
      motion_.set(initial_guess);
      return;
    }

    const bool last_round = round + 1 == max_rounds ||
                            (round + 1 >= min_rounds && step_m(before_round, motion()) < enough_step_m);
    if (last_round) {
      const auto degeneracy_start = Clock::now();
      const auto information = scaled_information(problem, motion_.q(), motion_.t(), config_.degeneracy.rotation_lever_m);
      out.degeneracy = analyse_degeneracy(information, config_.degeneracy);
      if (out.degeneracy.axes != 0) out.status |= kOdometryDegenerate;
      out.timings.degeneracy_ms = elapsed_ms(degeneracy_start);
      return;
    }
  }
}

}  // namespace saloam::odometry
