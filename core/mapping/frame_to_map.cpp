#include "core/mapping/frame_to_map.hpp"

#include <chrono>
#include <numeric>

#include <ceres/problem.h>
#include <ceres/solver.h>

#include "core/odometry/se3.hpp"
#include "core/residuals/solver_options.hpp"

namespace saloam::mapping {
namespace {

using Clock = std::chrono::steady_clock;

double elapsed_ms(Clock::time_point since) {
  return std::chrono::duration<double, std::milli>(Clock::now() - since).count();
}

constexpr std::uint8_t kAllAxes = odometry::kAxisX | odometry::kAxisY | odometry::kAxisZ | odometry::kAxisRoll |
                                  odometry::kAxisPitch | odometry::kAxisYaw;

Eigen::Vector3d position(const features::FeaturePoint& p) { return {p.x_m, p.y_m, p.z_m}; }

bool is_movable(const features::FeaturePoint& p) {
  return p.group == semantic::LabelGroup::kVehicle || p.group == semantic::LabelGroup::kHuman ||
         (p.flags & preprocess::kMovableUndecided) != 0;
}

// The information of a solve in world-frame tangents (Ceres: q on the left, t) expressed in
// the LiDAR frame: delta_world = R delta_lidar for both the translation and the rotation (the
// left rotation perturbation turns the scan about the sensor), so I_lidar = B^T I_world B with
// B = diag(R, R).
Eigen::Matrix<double, 6, 6> to_lidar_frame(const Eigen::Matrix<double, 6, 6>& information_world,
                                           const Eigen::Matrix3d& R_world_lidar) {
  Eigen::Matrix<double, 6, 6> B = Eigen::Matrix<double, 6, 6>::Zero();
  B.topLeftCorner<3, 3>() = R_world_lidar;
  B.bottomRightCorner<3, 3>() = R_world_lidar;
  return B.transpose() * information_world * B;
}

}  // namespace

FrameToMap::FrameToMap(MappingConfig config)
    : config_(config),
      helper_(config.threads >= 2 ? std::make_unique<parallel::HelperThread>("saloam-mapping2", true) : nullptr),
      map_(config.map),
      filter_(config.dynamic),
      huber_(config.huber_m) {}

Eigen::Isometry3d FrameToMap::pose() const {
  return odometry::make_isometry(pose_.rotation().normalized(), pose_.translation());
}

void FrameToMap::process(const MappingInput& input, MappingOutput& out) {
  const auto start = Clock::now();
  const odometry::OdometryOutput& odometry = input.odometry;
  out.index = input.index;
  out.scan_sequence = odometry.scan_sequence;
  out.scan_end_stamp_ns = odometry.scan_end_stamp_ns;
  out.status = 0;
  out.solved = false;
  out.degeneracy = odometry::Degeneracy{};
  out.information.setZero();
  out.correspondences = odometry::CorrespondenceCounts{};
  out.dynamic = DynamicFilterCounters{};
  out.map = MapCounts{};
  out.timings = MappingTimings{};

  // 1. Predict: the correction carries the odometry pose into the map.
  Eigen::Isometry3d T_world_lidar = T_world_odom_ * odometry.T_odom_lidar;
  const features::FeatureSet& features = odometry.features;
  if (features.edges.empty() && features.planes.empty()) {
    out.status = kMappingSkipped;
    out.degeneracy.axes = kAllAxes;
  } else {
    const bool semantic = features.mode == features::FeatureMode::kSemantic;
    // Steps 2-3 here; what the scan saw (filter 2's range image, which they do not read) on the
    // helper meanwhile, when there is one. Then steps 4-5, their searches on both threads.
    bool first = false;
    parallel::fork_join(
        helper_.get(), [&] { first = prepare(features, semantic, T_world_lidar, out); },
        [&] { build_visibility(input, out.timings.visibility_ms); });
    register_scan(input, semantic, first, T_world_lidar, out);
    // 6. Dynamic filter 2: score the map against what this scan saw, decide the pending
    //    clusters, gate the scan's movable features.
    auto stage = Clock::now();
    filter_.update_map(map_, slots_, T_world_lidar, visibility_, out.dynamic);
    for (auto& points : insert_) points.clear();
    filter_.decide_pending(T_world_lidar, visibility_, insert_, out.dynamic);
    build_candidates(input, T_world_lidar, semantic);
    filter_.gate(candidates_, insert_, out.dynamic);
    out.timings.filter_ms = elapsed_ms(stage);
    // 7. Insert; the touched cubes are re-voxelised.
    stage = Clock::now();
    if (!input.sweep_motion_known) {
      out.status |= kMappingNotInserted;
      for (auto& points : insert_) points.clear();
    }
    for (const auto kind : {map::FeatureKind::kEdge, map::FeatureKind::kPlane}) {
      const map::InsertCounts counts = map_.insert(kind, insert_[static_cast<std::size_t>(kind)], 0.0F,
                                                   config_.dynamic.max_log_odds);
      out.map.created += counts.created;
      out.map.merged += counts.merged;
      out.map.outside_window += counts.outside_window;
    }
    out.timings.insert_ms = elapsed_ms(stage);
    out.map.local_edges = static_cast<std::uint32_t>(local_.size(map::FeatureKind::kEdge));
    out.map.local_planes = static_cast<std::uint32_t>(local_.size(map::FeatureKind::kPlane));
  }
  out.T_world_lidar = T_world_lidar;
  out.T_world_odom = T_world_odom_;
  out.map.edges = static_cast<std::uint32_t>(map_.point_count(map::FeatureKind::kEdge));
  out.map.planes = static_cast<std::uint32_t>(map_.point_count(map::FeatureKind::kPlane));
  out.map.cubes = static_cast<std::uint32_t>(map_.allocated_cubes());
  out.timings.total_ms = elapsed_ms(start);
}

// Steps 2-3 of the method (docs/mapping.md): the scan's features down-sampled and the local map
// around the predicted pose. True when the map was empty (the first scan).
bool FrameToMap::prepare(const features::FeatureSet& features, bool semantic, const Eigen::Isometry3d& T_world_lidar,
                         MappingOutput& out) {
  // 3. (first, so that the local map can be cut to where they are) Down-sample the scan's
  //    features.
  auto stage = Clock::now();
  downsample(features, semantic);
  out.timings.downsample_ms = elapsed_ms(stage);
  // 2. The window follows the sensor; the local map around it, one k-d tree per group and kind.
  stage = Clock::now();
  const bool first = map_.allocated_cubes() == 0;
  out.map.cubes_freed = static_cast<std::uint32_t>(map_.recentre(T_world_lidar.translation()));
  map_.local_slots(T_world_lidar.translation(), slots_);
  build_local_map(T_world_lidar, semantic);
  out.timings.prepare_ms = elapsed_ms(stage);
  return first;
}

// Steps 4-5: match and solve, the new correction.
void FrameToMap::register_scan(const MappingInput& input, bool semantic, bool first, Eigen::Isometry3d& T_world_lidar,
                               MappingOutput& out) {
  const odometry::OdometryOutput& odometry = input.odometry;
  // 4. Match and solve.
  edge_supported_.assign(edges_.size(), 0);
  plane_supported_.assign(planes_.size(), 0);
  if (first && !input.sweep_motion_known) {
    // Nothing to register against and a sweep that would enter the map distorted: wait.
    out.status |= kMappingNotInserted;
  } else if (first) {
    out.status |= kMappingFirstScan;
  } else if (local_.size(map::FeatureKind::kEdge) > config_.min_local_edges &&
             local_.size(map::FeatureKind::kPlane) > config_.min_local_planes) {
    solve(T_world_lidar, semantic, out);
  } else {
    out.status |= kMappingMapTooSmall;
    out.degeneracy.axes = kAllAxes;
  }
  // 5. Update the correction.
  T_world_odom_ = T_world_lidar * odometry.T_odom_lidar.inverse();
  T_world_odom_ = odometry::make_isometry(Eigen::Quaterniond(T_world_odom_.rotation()).normalized(),
                                          T_world_odom_.translation());
}

// What the scan saw, for filter 2; reads only `input` and writes only the image (and `ms`).
void FrameToMap::build_visibility(const MappingInput& input, double& ms) {
  const auto start = Clock::now();
  if (config_.dynamic.enabled) {
    visibility_.build(input.scan, input.labels, input.odometry.T_prev_curr, input.use_firing_times,
                      config_.visibility);
  } else {
    visibility_.clear();
  }
  ms = elapsed_ms(start);
}

void FrameToMap::build_local_map(const Eigen::Isometry3d& T_world_lidar, bool semantic) {
  if (config_.footprint_margin_m < 0.0F) {
    local_.build(map_, slots_, semantic);
    return;
  }
  predicted_.clear();
  for (const auto* points : {&edges_, &planes_}) {
    for (const auto& p : *points) predicted_.push_back((T_world_lidar * position(p)).cast<float>());
  }
  // The box of the local cubes.
  const map::CubeMapConfig& c = config_.map;
  const Eigen::Vector3d center = map_.cube_of(T_world_lidar.translation()).cast<double>() * c.cube_m;
  const Eigen::Vector3d half(c.cube_m * (c.local_half_width + 0.5), c.cube_m * (c.local_half_height + 0.5),
                             c.cube_m * (c.local_half_depth + 0.5));
  footprint_.build(center - half, center + half, std::sqrt(config_.max_fifth_squared_m2) + config_.footprint_margin_m,
                   predicted_);
  local_.build(map_, slots_, semantic, &footprint_);
}

void FrameToMap::downsample(const features::FeatureSet& features, bool semantic) {
  edges_.clear();
  planes_.clear();
  const std::size_t n = std::max(features.edges.size(), features.planes.size());
  if (all_.size() < n) {
    all_.resize(n);
    std::iota(all_.begin(), all_.end(), 0U);
  }
  features::VoxelFilter::GroupVoxels edge_voxel{};
  features::VoxelFilter::GroupVoxels plane_voxel{};
  edge_voxel.fill(config_.edge_voxel_m);
  plane_voxel.fill(config_.plane_voxel_m);
  const std::span<const std::uint32_t> all(all_);
  voxel_filter_.run(features.edges, all.first(features.edges.size()), edge_voxel, semantic, edges_);
  voxel_filter_.run(features.planes, all.first(features.planes.size()), plane_voxel, semantic, planes_);
}

void FrameToMap::match(std::vector<Correspondence>& matches, std::size_t i, const Eigen::Vector3f& query, bool edge,
                       semantic::LabelGroup group, const Eigen::Vector3d& sensor) {
  Correspondence& c = matches[i];
  if (c.searched && (query - c.query).squaredNorm() < config_.research_distance_m * config_.research_distance_m) return;
  c = Correspondence{};
  c.searched = true;
  c.query = query;
  c.edge = edge;
  FitPoints neighbours;
  const auto kind = edge ? map::FeatureKind::kEdge : map::FeatureKind::kPlane;
  if (!local_.nearest5(kind, group, query, config_.max_fifth_squared_m2, neighbours)) return;
  if (edge) {
    if (const auto line = fit_line(neighbours, config_.fit)) {
      c.found = true;
      c.line = *line;
    }
  } else if (const auto plane = fit_plane(neighbours, sensor, config_.fit)) {
    c.found = true;
    c.plane = *plane;
  }
}

std::uint32_t FrameToMap::associate(const Eigen::Isometry3d& T_world_lidar, bool semantic, ceres::Problem& problem,
                                    odometry::CorrespondenceCounts& counts) {
  const Eigen::Vector3d sensor = T_world_lidar.translation();
  const auto group_index = [semantic](const features::FeaturePoint& p) {
    return static_cast<std::size_t>(semantic ? p.group : semantic::LabelGroup::kInvalid);
  };
  // The searches read only the local map and write their own match: in two halves, on two
  // threads (edges first, then planes). The residuals are then added in that order, so the
  // problem is the same either way.
  const std::size_t edges = edges_.size();
  parallel::for_halves(helper_.get(), edges + planes_.size(), [&](std::size_t begin, std::size_t end) {
    for (std::size_t k = begin; k < end; ++k) {
      const bool edge = k < edges;
      const std::size_t i = edge ? k : k - edges;
      const features::FeaturePoint& p = edge ? edges_[i] : planes_[i];
      match(edge ? edge_matches_ : plane_matches_, i, (T_world_lidar * position(p)).cast<float>(), edge, p.group, sensor);
    }
  });
  for (const bool edge : {true, false}) {
    const std::vector<features::FeaturePoint>& points = edge ? edges_ : planes_;
    const std::vector<Correspondence>& matches = edge ? edge_matches_ : plane_matches_;
    for (std::size_t i = 0; i < points.size(); ++i) {
      const Correspondence& c = matches[i];
      if (!c.found) continue;
      const features::FeaturePoint& p = points[i];
      const Eigen::Vector3d p_lidar = position(p);
      problem.AddResidualBlock(edge ? residuals_.edge(p_lidar, c.line.a, c.line.b)
                                    : residuals_.plane(p_lidar, c.plane.n, c.plane.d),
                               &huber_, pose_.q(), pose_.t());
      ++(edge ? counts.edges : counts.planes);
      ++counts.per_group[group_index(p)];
    }
  }
  return counts.total();
}

void FrameToMap::solve(Eigen::Isometry3d& T_world_lidar, bool semantic, MappingOutput& out) {
  pose_.set(T_world_lidar);
  edge_matches_.assign(edges_.size(), Correspondence{});
  plane_matches_.assign(planes_.size(), Correspondence{});
  for (std::uint32_t round = 0; round < config_.rounds; ++round) {
    auto stage = Clock::now();
    residuals_.clear();  // the last round's problem is gone
    ceres::Problem problem(residuals::pooled_problem_options());
    pose_.add_to(problem);
    odometry::CorrespondenceCounts counts;
    const std::uint32_t found = associate(pose(), semantic, problem, counts);
    out.correspondences = counts;
    out.timings.association_ms += elapsed_ms(stage);
    if (found == 0) {
      out.status |= kMappingNoCorrespondences;
      out.degeneracy.axes = kAllAxes;
      if (round == 0) pose_.set(T_world_lidar);  // later rounds keep the previous estimate
      break;
    }
    if (found < config_.warn_below_correspondences) out.status |= kMappingFewCorrespondences;

    stage = Clock::now();
    // Thousands of residuals, 6 unknowns: the normal equations are 6 x 6 and well conditioned
    // (rotations and translations of the scan against metres of structure).
    const ceres::Solver::Options options =
        residuals::quiet_deterministic_options(ceres::DENSE_NORMAL_CHOLESKY, config_.iterations_per_round);
    ceres::Solver::Summary summary;
    ceres::Solve(options, &problem, &summary);
    out.timings.solve_ms += elapsed_ms(stage);
    if (!summary.IsSolutionUsable()) {
      out.status |= kMappingSolverFailed;
      out.degeneracy.axes = kAllAxes;
      out.solved = false;
      pose_.set(T_world_lidar);
      break;
    }
    out.solved = true;
    if (round + 1 == config_.rounds) {
      stage = Clock::now();
      const auto information_world =
          odometry::scaled_information(problem, pose_.q(), pose_.t(), config_.degeneracy.rotation_lever_m);
      out.information = to_lidar_frame(information_world, pose().rotation());
      out.degeneracy = odometry::analyse_degeneracy(out.information, config_.degeneracy);
      if (out.degeneracy.axes != 0) out.status |= kMappingDegenerate;
      out.timings.degeneracy_ms = elapsed_ms(stage);
    }
  }
  T_world_lidar = pose();
  mark_support(T_world_lidar);
}

// Support for the insertion gate: a correspondence of the last round whose residual at the
// final pose is small.
void FrameToMap::mark_support(const Eigen::Isometry3d& T_world_lidar) {
  const double max_residual = config_.dynamic.max_support_residual_m;
  for (std::size_t i = 0; i < edges_.size(); ++i) {
    const Correspondence& c = edge_matches_[i];
    if (!c.found) continue;
    const Eigen::Vector3d p = T_world_lidar * position(edges_[i]);
    const double distance = (p - c.line.a).cross(p - c.line.b).norm() / (c.line.a - c.line.b).norm();
    edge_supported_[i] = distance < max_residual;
  }
  for (std::size_t i = 0; i < planes_.size(); ++i) {
    const Correspondence& c = plane_matches_[i];
    if (!c.found) continue;
    const Eigen::Vector3d p = T_world_lidar * position(planes_[i]);
    plane_supported_[i] = std::fabs(c.plane.n.dot(p) + c.plane.d) < max_residual;
  }
}

void FrameToMap::build_candidates(const MappingInput& input, const Eigen::Isometry3d& T_world_lidar, bool semantic) {
  candidates_.clear();
  const auto& truth = input.truth_labels;
  const auto add = [&](const std::vector<features::FeaturePoint>& points, const std::vector<std::uint8_t>& supported,
                       map::FeatureKind kind, std::uint32_t index_offset) {
    for (std::size_t i = 0; i < points.size(); ++i) {
      const features::FeaturePoint& p = points[i];
      const Eigen::Vector3d p_world = T_world_lidar * position(p);
      MapCandidate c;
      c.kind = kind;
      c.supported = supported[i] != 0;
      map::MapPoint& m = c.point;
      m.x_m = static_cast<float>(p_world.x());
      m.y_m = static_cast<float>(p_world.y());
      m.z_m = static_cast<float>(p_world.z());
      m.stability = config_.dynamic.initial_log_odds;
      m.label = p.label;
      m.truth_label = p.source_index < truth.size() ? truth[p.source_index] : p.label;
      m.first_scan = static_cast<std::uint32_t>(input.index);
      m.group = semantic ? p.group : semantic::LabelGroup::kInvalid;
      if (semantic && is_movable(p)) {
        m.flags |= map::kMapPointMovable;
        c.cluster = cluster_key(input.index, p.label, p.movable_cluster, index_offset + static_cast<std::uint32_t>(i));
      }
      candidates_.push_back(c);
    }
  };
  add(edges_, edge_supported_, map::FeatureKind::kEdge, 0);
  add(planes_, plane_supported_, map::FeatureKind::kPlane, static_cast<std::uint32_t>(edges_.size()));
}

std::size_t FrameToMap::ghost_points() const {
  std::vector<std::uint32_t> slots;
  map_.allocated_slots(slots);
  std::size_t ghosts = 0;
  for (const std::uint32_t slot : slots) {
    for (const auto kind : {map::FeatureKind::kEdge, map::FeatureKind::kPlane}) {
      for (const auto& p : map_.cloud(slot, kind)) ghosts += semantic::is_moving(semantic::semantic_id(p.truth_label));
    }
  }
  return ghosts;
}

}  // namespace saloam::mapping
