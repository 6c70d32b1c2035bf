#include "daemon/settings/method_config.hpp"

#include <fmt/format.h>

namespace saloam::settings {
namespace {

constexpr EnumName<features::FeatureMode> kFeatureModes[] = {{"semantic", features::FeatureMode::kSemantic},
                                                             {"geometric", features::FeatureMode::kGeometric}};
constexpr EnumName<odometry::DeskewModel> kDeskewModels[] = {{"predicted", odometry::DeskewModel::kPredicted},
                                                             {"joint-aloam", odometry::DeskewModel::kJointAloam}};

void bind_degeneracy(ConfigVisitor& v, odometry::DegeneracyConfig& c);

void bind_filter(ConfigVisitor& v, preprocess::FilterConfig& c) {
  v.value("drop_unlabeled", c.drop_unlabeled, "Drop points labelled unlabeled (0)");
  range_gate(v, c.min_range_m, 0.0F, 50.0F, "Nearer points are the ego vehicle and are dropped, m", c.max_range_m, 1.0F,
             131.0F, "Farther points are dropped, m");
  v.value("keep_second_returns", c.keep_second_returns, "Dual return: also keep the last returns");
  v.value("movable_cluster_tolerance_m", c.movable_cluster_tolerance_m, 0.05F, 5.0F,
          "Labels without motion: movable points closer than this form one cluster, m");
  v.value("min_movable_cluster_points", c.min_movable_cluster_points, 1U, 100000U,
          "Labels without motion: smaller movable clusters are noise and dropped");
}

void bind_features(ConfigVisitor& v, features::FeatureConfig& c) {
  enum_choice(v, "mode", c.mode, kFeatureModes,
              "semantic: labels choose edge and plane candidates (S-ALOAM); geometric: curvature alone (A-LOAM)");
  v.value("sectors_per_ring", c.sectors_per_ring, 1U, 64U, "Equal index ranges per ring");
  v.value("max_sharp_per_sector", c.max_sharp_per_sector, 1U, 1000U, "Sharp edges per sector");
  v.value("max_edges_per_sector", c.max_edges_per_sector, 1U, 10000U, "Less-sharp edges per sector, sharp included");
  v.value("max_flat_per_sector", c.max_flat_per_sector, 1U, 1000U, "Flat points per sector");
  if (v.loading() && c.max_sharp_per_sector > c.max_edges_per_sector) {
    v.fail("max_sharp_per_sector", fmt::format("{} is more than max_edges_per_sector ({}), which counts the sharp "
                                               "edges too", c.max_sharp_per_sector, c.max_edges_per_sector));
  }
  v.value("curvature_threshold_m2", c.curvature_threshold_m2, 1e-6F, 100.0F,
          "Curvature above: edge, below: plane, m^2");
  v.value("suppression_gap_m2", c.suppression_gap_m2, 1e-6F, 100.0F,
          "Neighbour suppression stops at a squared gap above this, m^2");
  v.value("plane_voxel_m", c.plane_voxel_m, 0.01F, 5.0F, "Voxel of the less-flat points, m");
  v.value("ground_voxel_m", c.ground_voxel_m, 0.01F, 5.0F, "Semantic mode: voxel of the less-flat ground points, m");
  v.value("semantic_curvature_gate", c.semantic_curvature_gate,
          "Semantic mode: also apply the curvature threshold to labelled candidates");
  v.value("movable_as_features", c.candidates.movable_as_features,
          "Semantic mode: static movable objects (parked cars) are edge and plane candidates");
}

void bind_frame_to_frame(ConfigVisitor& v, odometry::OdometryConfig& c) {
  v.value("deskew", c.deskew, "Deskew with the per-point firing times");
  enum_choice(v, "deskew_model", c.deskew_model, kDeskewModels,
              "predicted: constant-velocity re-projection then a rigid solve; joint-aloam: A-LOAM's in-sweep residuals");
  v.value("max_squared_distance_m2", c.max_squared_distance_m2, 0.01F, 1000.0F, "Correspondence gate, m^2");
  v.value("nearby_rings", c.nearby_rings, 1, 16, "Second and third points within this many rings");
  v.value("huber_m", c.huber_m, 1e-4, 10.0, "Huber loss scale, m");
  v.value("rounds", c.rounds, 1U, 20U,
          "Association and solve rounds (at most, with reassociate_step_m)");
  v.value("iterations_per_round", c.iterations_per_round, 1U, 100U, "Ceres iterations per round");
  v.value("rounds_without_velocity", c.rounds_without_velocity, 1U, 50U,
          "Rounds the first solve (no velocity yet) runs at least");
  v.value("max_rounds_without_velocity", c.max_rounds_without_velocity, 1U, 1000U,
          "Rounds the first solve runs at most, while a round still moves the estimate");
  v.value("converged_step_m", c.converged_step_m, 1e-6, 1.0,
          "The first solve has converged when a round moves the estimate by less (translation plus rotation at 10 m), m");
  v.value("reassociate_step_m", c.reassociate_step_m, 0.0, 1.0,
          "A later solve stops after a round that moves the estimate by less (as converged_step_m); 0: A-LOAM's "
          "fixed rounds. 0.03 cuts the pose's latency by about 2 ms, but costs the highway drive 5 % t_err "
          "(BENCHMARK.md ## Mapping), m");
  v.value("warn_below_correspondences", c.warn_below_correspondences, 0U, 100000U,
          "Flag the pose when fewer correspondences are found");
  v.value("min_features", c.min_features, 1U, 100000U, "A scan with fewer features is not used: the pose holds");
  bind_degeneracy(v, c.degeneracy);
}

void bind_degeneracy(ConfigVisitor& v, odometry::DegeneracyConfig& c) {
  v.value("min_eigenvalue", c.min_eigenvalue, 0.0, 1e9,
          "A direction whose information eigenvalue is below this is degenerate (about: constraints)");
  v.value("rotation_lever_m", c.rotation_lever_m, 0.1, 1000.0,
          "Rotations are weighed as the displacement they cause at this distance, m");
}

void bind_cube_map(ConfigVisitor& v, map::CubeMapConfig& c) {
  v.value("cube_m", c.cube_m, 1.0F, 1000.0F, "Cube edge of the map window, m");
  v.value("width", c.width, 3, 201, "Cubes of the window along x");
  v.value("height", c.height, 3, 201, "Cubes of the window along y");
  v.value("depth", c.depth, 3, 201, "Cubes of the window along z");
  v.value("recentre_margin", c.recentre_margin, 1, 100, "Re-centre the window when the sensor is this close to a border, cubes");
  v.value("local_half_width", c.local_half_width, 0, 100, "Local map: cubes either side of the sensor along x");
  v.value("local_half_height", c.local_half_height, 0, 100, "Local map: cubes either side along y");
  v.value("local_half_depth", c.local_half_depth, 0, 100, "Local map: cubes either side along z");
  v.value("retain_half_width", c.retain_half_width, 0, 100,
          "Cubes farther than this from the sensor's (x or y) are freed (bounded memory), cubes");
  v.value("edge_voxel_m", c.edge_voxel_m, 0.01F, 10.0F, "Voxel of the edge map, m");
  v.value("plane_voxel_m", c.plane_voxel_m, 0.01F, 10.0F, "Voxel of the plane map, m");
  v.value("merge_weight_cap", c.merge_weight_cap, 1U, 100000U,
          "A voxel's centroid counts as at most this many points when new points merge into it");
}

void bind_dynamic_filter(ConfigVisitor& v, mapping::DynamicFilterConfig& c) {
  v.value("enabled", c.enabled, "Filter 2 on: map points seen through or relabelled lose stability and go");
  v.value("max_support_residual_m", c.max_support_residual_m, 0.0F, 10.0F,
          "A supporting correspondence's residual after the solve is below this, m");
  v.value("min_supported_fraction", c.min_supported_fraction, 0.0F, 1.0F,
          "A movable cluster is inserted at once when this share of its features is supported");
  v.value("pending_max_scans", c.pending_max_scans, 0U, 1000U, "Pending clusters without evidence this long are dropped, scans");
  v.value("initial_log_odds", c.initial_log_odds, -100.0F, 100.0F, "Stability of a new map point, log-odds");
  v.value("hit_log_odds", c.hit_log_odds, 0.0F, 100.0F, "Added when seen again at its range with its label group, log-odds");
  v.value("see_through_log_odds", c.see_through_log_odds, 0.0F, 100.0F,
          "Subtracted when a ray passed through it to a farther return, log-odds");
  v.value("movable_label_penalty", c.movable_label_penalty, 0.0F, 100.0F,
          "Subtracted: another label at a movable point's range, log-odds");
  v.value("static_label_penalty", c.static_label_penalty, 0.0F, 100.0F,
          "Subtracted: another label at a static point's range, log-odds");
  v.value("max_log_odds", c.max_log_odds, 0.0F, 1000.0F, "Stability cap, log-odds");
  v.value("movable_max_log_odds", c.movable_max_log_odds, 0.0F, 1000.0F, "Stability cap of movable-class points, log-odds");
  v.value("delete_below_log_odds", c.delete_below_log_odds, -1000.0F, 0.0F, "Points below are deleted, log-odds");
  v.value("range_margin_m", c.range_margin_m, 0.0F, 10.0F, "\"At its range\": within this ..., m");
  v.value("range_margin_fraction", c.range_margin_fraction, 0.0F, 1.0F, "... plus this share of the point's range");
  v.value("max_check_range_m", c.max_check_range_m, 1.0F, 200.0F, "Map points farther from the sensor are not scored, m");
}

}  // namespace

void bind_mapping(ConfigVisitor& v, pipeline::PipelineConfig& p) {
  mapping::MappingConfig& c = p.mapping;
  v.value("enabled", p.mapping_enabled, "Off: the poses are odometry alone (dead reckoning)");
  v.value("threads", c.threads, 1U, 2U,
          "2: filter 2's visibility image is built on a helper thread while the scan is registered (same map and "
          "poses); 1: all on the mapping thread");
  v.value("edge_voxel_m", c.edge_voxel_m, 0.01F, 10.0F, "Down-sampling of the scan's edges before matching, m");
  v.value("plane_voxel_m", c.plane_voxel_m, 0.01F, 10.0F, "... of its planes, m");
  v.value("max_fifth_squared_m2", c.max_fifth_squared_m2, 0.01F, 100.0F,
          "5 nearest neighbours accepted if the 5th is closer than this, m^2");
  v.value("footprint_margin_m", c.footprint_margin_m, -1.0F, 100.0F,
          "k-d trees hold map points within sqrt(max_fifth_squared_m2) + this of a feature; negative: the whole "
          "local map, m");
  v.value("rounds", c.rounds, 1U, 20U, "Association and solve rounds");
  v.value("research_distance_m", c.research_distance_m, 0.0F, 10.0F,
          "A later round keeps a correspondence when its feature moved less than this, m");
  v.value("iterations_per_round", c.iterations_per_round, 1U, 100U, "Ceres iterations per round");
  v.value("huber_m", c.huber_m, 1e-4, 10.0, "Huber loss scale, m");
  v.value("min_local_edges", c.min_local_edges, 0U, 1000000U, "Solve only with more local edge points");
  v.value("min_local_planes", c.min_local_planes, 0U, 1000000U, "... and more local plane points");
  v.value("warn_below_correspondences", c.warn_below_correspondences, 0U, 100000U,
          "Flag the pose when a round finds fewer correspondences");
  v.section("fit", "Line and plane tests of the 5 neighbours.", [&](ConfigVisitor& s) {
    s.value("line_eigen_ratio", c.fit.line_eigen_ratio, 1.0, 1000.0,
            "A line if the largest scatter eigenvalue exceeds this times the second");
    s.value("line_half_length_m", c.fit.line_half_length_m, 0.001, 10.0, "The residual's points: centroid +- this, m");
    s.value("plane_max_distance_m", c.fit.plane_max_distance_m, 0.001, 10.0,
            "A plane if every neighbour is within this of it, m");
  });
  v.section("degeneracy", "Degenerate directions of mapping's solve.", [&](ConfigVisitor& s) { bind_degeneracy(s, c.degeneracy); });
  v.section("map", "The cube map (A-LOAM's window).", [&](ConfigVisitor& s) { bind_cube_map(s, c.map); });
  v.section("dynamic_filter", "Filter 2: map points of moving objects are removed (docs/mapping.md).",
            [&](ConfigVisitor& s) { bind_dynamic_filter(s, c.dynamic); });
  v.section("visibility", "The range image filter 2 reads.", [&](ConfigVisitor& s) {
    s.value("azimuth_bin_deg", c.visibility.azimuth_bin_deg, 0.01F, 10.0F, "Column width, deg");
    range_gate(s, c.visibility.min_range_m, 0.0F, 50.0F, "Closer returns are ignored, m", c.visibility.max_range_m,
               1.0F, 200.0F, "Farther returns are ignored, m");
    s.value("elevation_sample_stride", c.visibility.elevation_sample_stride, 1U, 1000U,
            "Every n-th return of a ring estimates the ring's elevation");
  });
}

void bind_pose(ConfigVisitor& v, pipeline::PoseComposerConfig& c) {
  v.value("residual_sigma_m", c.residual_sigma_m, 1e-4, 10.0, "Standard deviation of one point residual (covariance scale), m");
  v.value("max_variance", c.max_variance, 1.0, 1e12, "Variance of a direction nothing constrains, m^2 or rad^2");
  v.value("rotation_lever_m", c.rotation_lever_m, 0.1, 1000.0, "Lever of the information's rotation scaling, m");
  v.value("max_correction_age_scans", c.max_correction_age_scans, 0U, 1000U,
          "A map correction older than this marks the pose mapping-lagging, scans");
}

void bind_odometry(ConfigVisitor& v, odometry::LidarOdometryConfig& c) {
  v.value("threads", c.threads, 1U, 2U,
          "2: a helper thread takes half of filter 1's gates, of the rings' features and of the correspondence "
          "searches, which cuts the pose's latency (same features and poses); 1: all on the odometry thread");
  v.section("filter", "Filter 1: range gates and labels (core/preprocess).", [&](ConfigVisitor& s) { bind_filter(s, c.filter); });
  v.section("features", "Edge and plane features (core/features).", [&](ConfigVisitor& s) { bind_features(s, c.features); });
  v.section("frame_to_frame", "Scan-to-scan odometry (core/odometry).",
            [&](ConfigVisitor& s) { bind_frame_to_frame(s, c.odometry); });
}

}  // namespace saloam::settings
