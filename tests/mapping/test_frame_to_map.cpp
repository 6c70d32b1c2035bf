// Frame-to-map mapping on a synthetic street (known geometry, known motion), through the real
// odometry: the correction absorbs odometry drift; moving traffic leaves no ghosts in the map
// (dynamic filter 2); results are deterministic; held scans change nothing.

#include <gtest/gtest.h>

#include <cstdio>
#include <numbers>

#include "core/mapping/frame_to_map.hpp"
#include "core/odometry/lidar_odometry.hpp"
#include "core/odometry/se3.hpp"
#include "tests/mapping/synthetic_scene.hpp"

namespace saloam::mapping {
namespace {

enum class Labels { kTruth, kWithoutMotion, kNone };

struct DriveOptions {
  int scans = 50;
  double speed_mps = 8.0;
  double yaw_rate_radps = 0.05;
  bool traffic = false;
  Labels labels = Labels::kTruth;
  features::FeatureMode mode = features::FeatureMode::kSemantic;
  bool movable_features = false;
  bool dynamic_filter = true;
  std::uint32_t threads = 2;  ///< MappingConfig::threads
  odometry::Vector6d drift_per_scan = odometry::Vector6d::Zero();  ///< added to odometry, (rho, phi)
};

struct DriveResult {
  std::vector<Eigen::Isometry3d> truth;  // T_lidar0_lidar
  std::vector<Eigen::Isometry3d> mapped;
  std::vector<Eigen::Isometry3d> odometry;
  std::vector<MappingOutput> outputs;
  std::size_t ghosts = 0;
  std::size_t moving_features_seen = 0;  // features whose truth is a moving id, over the drive
  std::size_t parked_vehicle_points = 0;
};

DriveResult drive(const DriveOptions& o) {
  test::Scene scene = test::Scene::street(o.speed_mps * o.scans * 0.1 + 20.0, 42);
  if (o.traffic) scene.add_traffic(o.speed_mps);
  odometry::LidarOdometryConfig odometry_config;
  odometry_config.features.mode = o.mode;
  odometry_config.features.candidates.movable_as_features = o.movable_features;
  odometry_config.odometry.deskew = false;
  odometry::LidarOdometry odometry(odometry_config);
  MappingConfig config;
  config.dynamic.enabled = o.dynamic_filter;
  config.threads = o.threads;
  FrameToMap mapping(config);

  DriveResult result;
  const Eigen::Isometry3d T_world0 = test::drive_pose(0.0, o.speed_mps, o.yaw_rate_radps);
  MappingInput input;
  MappingOutput out;
  for (int k = 0; k < o.scans; ++k) {
    const double t = 0.1 * k;
    const Eigen::Isometry3d T_world_lidar = test::drive_pose(t, o.speed_mps, o.yaw_rate_radps);
    const test::RenderedScan rendered = test::render(scene, T_world_lidar, t, test::Sensor{}, k);
    const std::vector<std::uint32_t>* labels = nullptr;
    auto kind = preprocess::LabelKind::kNone;
    if (o.labels == Labels::kTruth) {
      labels = &rendered.truth;
      kind = preprocess::LabelKind::kWithMotion;
    } else if (o.labels == Labels::kWithoutMotion) {
      labels = &rendered.without_motion;
      kind = preprocess::LabelKind::kWithoutMotion;
    }
    const std::span<const std::uint32_t> label_span = labels ? std::span<const std::uint32_t>(*labels) : std::span<const std::uint32_t>();
    input.index = static_cast<std::uint64_t>(k);
    odometry.process(rendered.scan, label_span, kind, input.odometry);
    input.odometry.T_odom_lidar = odometry::se3_exp(static_cast<double>(k) * o.drift_per_scan) * input.odometry.T_odom_lidar;
    input.scan = rendered.scan;
    input.labels.assign(label_span.begin(), label_span.end());
    input.use_firing_times = false;
    input.truth_labels = rendered.truth;
    for (const auto* cloud : {&input.odometry.features.edges, &input.odometry.features.planes}) {
      for (const auto& p : *cloud) {
        result.moving_features_seen += semantic::is_moving(semantic::semantic_id(rendered.truth[p.source_index]));
      }
    }
    mapping.process(input, out);
    result.truth.push_back(T_world0.inverse() * T_world_lidar);
    result.mapped.push_back(out.T_world_lidar);
    result.odometry.push_back(input.odometry.T_odom_lidar);
    result.outputs.push_back(out);
  }
  result.ghosts = mapping.ghost_points();
  std::vector<std::uint32_t> slots;
  mapping.map().allocated_slots(slots);
  for (const auto slot : slots) {
    for (const auto kind : {map::FeatureKind::kEdge, map::FeatureKind::kPlane}) {
      for (const auto& p : mapping.map().cloud(slot, kind)) {
        result.parked_vehicle_points += semantic::semantic_id(p.truth_label) == semantic::kCar;
      }
    }
  }
  std::printf("drive: %d scans, ghosts %zu of %zu moving features seen, parked-car map points %zu, "
              "last status %s, map %u+%u points in %u cubes, last %.1f ms\n",
              o.scans, result.ghosts, result.moving_features_seen, result.parked_vehicle_points,
              describe_mapping_status(out.status).c_str(), out.map.edges, out.map.planes, out.map.cubes,
              out.timings.total_ms);
  return result;
}

double position_error_m(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.translation() - b.translation()).norm();
}
double angle_error_deg(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.rotation().transpose() * b.rotation()).angle() * 180.0 / std::numbers::pi;
}

TEST(FrameToMap, CorrectionAbsorbsOdometryDrift) {
  DriveOptions options;
  options.drift_per_scan << 0.0, 0.02, 0.005, 0.0, 0.0, 0.1 * std::numbers::pi / 180.0;
  const DriveResult r = drive(options);
  const std::size_t last = r.truth.size() - 1;
  double worst_position = 0.0;
  double worst_angle = 0.0;
  for (std::size_t k = 0; k <= last; ++k) {
    worst_position = std::max(worst_position, position_error_m(r.mapped[k], r.truth[k]));
    worst_angle = std::max(worst_angle, angle_error_deg(r.mapped[k], r.truth[k]));
    EXPECT_EQ(r.outputs[k].status & (kMappingNoCorrespondences | kMappingSolverFailed | kMappingMapTooSmall), 0U)
        << "scan " << k << ": " << describe_mapping_status(r.outputs[k].status);
  }
  std::printf("drifting odometry: final error %.3f m %.3f deg; mapped: worst %.3f m %.3f deg\n",
              position_error_m(r.odometry[last], r.truth[last]), angle_error_deg(r.odometry[last], r.truth[last]),
              worst_position, worst_angle);
  EXPECT_GT(position_error_m(r.odometry[last], r.truth[last]), 1.0);
  EXPECT_LT(worst_position, 0.10);
  EXPECT_LT(worst_angle, 0.2);
  EXPECT_EQ(r.outputs[0].status, kMappingFirstScan);
  EXPECT_GT(r.outputs[last].correspondences.total(), 500U);
}

// Geometric odometry overshoots by about 2 % on this scene (shadow edges of the boxes are
// curvature features that move with the sensor); mapping brings it to a fraction of that.
TEST(FrameToMap, GeometricModeTracksToo) {
  DriveOptions options;
  options.mode = features::FeatureMode::kGeometric;
  options.labels = Labels::kNone;
  const DriveResult r = drive(options);
  const std::size_t last = r.truth.size() - 1;
  EXPECT_LT(position_error_m(r.mapped[last], r.truth[last]), 0.25);
  EXPECT_LT(position_error_m(r.mapped[last], r.truth[last]), 0.5 * position_error_m(r.odometry[last], r.truth[last]));
  EXPECT_LT(angle_error_deg(r.mapped[last], r.truth[last]), 0.2);
  EXPECT_EQ(r.outputs[last].correspondences.per_group[static_cast<std::size_t>(semantic::LabelGroup::kInvalid)],
            r.outputs[last].correspondences.total());
}

// Labels without motion (a labeller that only says "car"): the gate holds the cars back and the
// next scans decide; moving cars never enter the map, parked ones do.
TEST(FrameToMap, MovingCarsLeaveNoGhostsWithLabelsWithoutMotion) {
  DriveOptions options;
  options.traffic = true;
  options.labels = Labels::kWithoutMotion;
  options.movable_features = true;
  const DriveResult r = drive(options);
  ASSERT_GT(r.moving_features_seen, 200U);
  // What remains hides behind parked cars' roofs or in front of open sky (no return: no evidence).
  EXPECT_LE(r.ghosts, r.moving_features_seen / 100);  // at most 1 % of what was seen
  EXPECT_GT(r.parked_vehicle_points, 50U);

  options.dynamic_filter = false;
  const DriveResult unfiltered = drive(options);
  EXPECT_GT(unfiltered.ghosts, 5 * std::max<std::size_t>(r.ghosts, 10));
}

// Geometric mode has no labels at all: seen-through rays remove what moved.
TEST(FrameToMap, SeeThroughRemovesGhostsInGeometricMode) {
  DriveOptions options;
  options.traffic = true;
  options.labels = Labels::kNone;
  options.mode = features::FeatureMode::kGeometric;
  const DriveResult filtered = drive(options);
  options.dynamic_filter = false;
  const DriveResult unfiltered = drive(options);
  ASSERT_GT(unfiltered.ghosts, 100U);
  EXPECT_LE(filtered.ghosts, unfiltered.ghosts / 3);
}

TEST(FrameToMap, IsDeterministic) {
  DriveOptions options;
  options.scans = 12;
  options.traffic = true;
  options.labels = Labels::kWithoutMotion;
  options.movable_features = true;
  const DriveResult a = drive(options);
  const DriveResult b = drive(options);
  options.threads = 1;  // the visibility image on the mapping thread itself: the same map and poses
  const DriveResult single = drive(options);
  for (std::size_t k = 0; k < a.mapped.size(); ++k) {
    EXPECT_TRUE(a.mapped[k].matrix() == b.mapped[k].matrix()) << "scan " << k;
    EXPECT_EQ(a.outputs[k].map.planes, b.outputs[k].map.planes);
    EXPECT_TRUE(a.mapped[k].matrix() == single.mapped[k].matrix()) << "scan " << k << ", one thread";
    EXPECT_EQ(a.outputs[k].map.planes, single.outputs[k].map.planes);
    EXPECT_EQ(a.outputs[k].dynamic.seen_through, single.outputs[k].dynamic.seen_through);
  }
}

TEST(FrameToMap, HeldScanChangesNothing) {
  FrameToMap mapping;
  MappingInput input;
  input.odometry.status = odometry::kOdometryHeld | odometry::kOdometryEmptyScan;
  input.odometry.T_odom_lidar.translation() = Eigen::Vector3d(3.0, 0.0, 0.0);
  MappingOutput out;
  mapping.process(input, out);
  EXPECT_EQ(out.status, kMappingSkipped);
  EXPECT_EQ(out.map.cubes, 0U);
  EXPECT_TRUE(out.T_world_lidar.isApprox(input.odometry.T_odom_lidar));
  EXPECT_TRUE(mapping.T_world_odom().isApprox(Eigen::Isometry3d::Identity()));
}

}  // namespace
}  // namespace saloam::mapping
