// The generated world: road bands where the profile puts them, a revisited street keeps the
// road of its first pass, buildings stand clear of roads and of each other, everything is
// a function of the seed, and the traffic plan delivers its hard cases.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "tools/sim/motion/parametric_path.hpp"
#include "tools/sim/scene.hpp"
#include "tools/sim/world/plan_support.hpp"
#include "tools/sim/world/tiles.hpp"

namespace saloam::sim {
namespace {

EgoPath straight_path(double length_m) {
  ParametricPathConfig c;
  c.segments = {{length_m, 0.0, 0.0}};
  return EgoPath(generate_parametric_path(c));
}

TEST(RoadNetwork, BandsAndHeightsFollowTheProfile) {
  const EgoPath path = straight_path(200.0);
  const StationLine stations(path, 0.5, 1.73);
  RoadNetworkConfig config;
  config.side_street_spacing_m = 0.0;
  const RoadNetwork roads(stations, config);
  const RoadProfile& p = config.main_profile;
  const auto b = p.boundaries();
  // The ego drives on y = 0 heading +x; the centre line is ego_offset to its left.
  const double centre_y = -p.ego_offset_m();
  auto band_at = [&](double d) { return roads.query({100.0, centre_y - d}).band(); };
  EXPECT_EQ(band_at(0.5 * b[0]), 0);
  EXPECT_EQ(band_at(0.5 * (b[0] + b[1])), 1);
  EXPECT_EQ(band_at(0.5 * (b[1] + b[2])), 2);
  EXPECT_EQ(band_at(b[2] + 5.0), 3);
  EXPECT_EQ(band_at(-0.5 * b[0]), 0);  // the oncoming side
  // The road under the LiDAR is mount_height below it; the curb steps up by curb_height.
  EXPECT_NEAR(roads.ground_height_m({100.0, 0.0}), 0.0, 1e-9);
  const double below = roads.ground_height_m({100.0, centre_y - (b[1] - 0.01)});
  const double above = roads.ground_height_m({100.0, centre_y - (b[1] + 0.01)});
  EXPECT_NEAR(above - below, p.curb_height_m, 0.01);
}

TEST(RoadNetwork, ARevisitedStreetKeepsTheRoadOfItsFirstPass) {
  // Out 150 m, a U-turn onto the other carriageway, back 150 m.
  const RoadProfile profile = RoadProfile::urban_avenue();
  const double radius = -profile.ego_offset_m();
  ParametricPathConfig c;
  c.segments = {{150.0, 0.0, 0.0}, {M_PI * radius, 180.0, 0.0}, {150.0, 0.0, 0.0}};
  c.curvature_smoothing_m = 1.0;
  const EgoPath path(generate_parametric_path(c));
  const StationLine stations(path, 0.5, 1.73);
  RoadNetworkConfig config;
  config.side_street_spacing_m = 0.0;
  const RoadNetwork roads(stations, config);
  std::size_t ego_samples = 0;
  for (const auto& line : roads.lines()) {
    if (line.ego_path) ego_samples += line.samples.size();
  }
  // One street, not two: the way back adds only the turn (plus the path-end extensions).
  EXPECT_LT(ego_samples * config.sample_spacing_m, 150.0 + M_PI * radius + 2 * 160.0 + 40.0);
  // On the way back the ego is on the road of the first pass, in the far carriageway.
  const RoadQuery q = roads.query(path.pose(path.end_s() - 5.0).translation().head<2>());
  EXPECT_EQ(q.band(), 0);
  EXPECT_NEAR(std::abs(q.d_m), std::abs(profile.ego_offset_m()), 0.3);
}

SceneConfig small_scene(std::uint64_t seed) {
  SceneConfig config;
  config.seed = seed;
  config.duration_s = 12.0;
  return config;
}

TEST(WorldPlan, BuildingsStandClearOfRoadsAndOfEachOther) {
  const Scene scene(small_scene(3));
  std::vector<plan::Footprint> buildings;
  for (const auto& o : scene.plan().objects) {
    if (o.kind != ObjectKind::kBuilding) continue;
    const plan::Footprint f{o.xy, 0.5 * o.size.head<2>(), o.yaw};
    EXPECT_TRUE(plan::footprint_in_band(scene.roads(), f, RoadProfile::kBands - 1)) << "building at " << o.xy.transpose();
    for (const auto& other : buildings) {
      const plan::Footprint shrunk{f.centre, f.half - Eigen::Vector2d(0.06, 0.06), f.yaw};
      EXPECT_FALSE(plan::overlap(shrunk, other)) << "buildings overlap at " << o.xy.transpose();
    }
    buildings.push_back(f);
  }
  EXPECT_GT(buildings.size(), 10u);
}

TEST(WorldPlan, IsAFunctionOfTheSeed) {
  const Scene a(small_scene(7)), b(small_scene(7)), c(small_scene(8));
  ASSERT_EQ(a.plan().objects.size(), b.plan().objects.size());
  for (std::size_t i = 0; i < a.plan().objects.size(); ++i) {
    EXPECT_EQ(a.plan().objects[i].xy, b.plan().objects[i].xy);
    EXPECT_EQ(a.plan().objects[i].seed, b.plan().objects[i].seed);
  }
  bool differs = a.plan().objects.size() != c.plan().objects.size();
  for (std::size_t i = 0; !differs && i < a.plan().objects.size(); ++i) differs = a.plan().objects[i].xy != c.plan().objects[i].xy;
  EXPECT_TRUE(differs);
  // A tile rebuilt later is the same tile.
  const TileKey key = TiledWorld::key_of(a.path().pose(3.0).translation().head<2>());
  const Mesh m1 = a.tiles().build(key), m2 = b.tiles().build(key);
  ASSERT_EQ(m1.vertices.size(), m2.vertices.size());
  ASSERT_GT(m1.triangles.size(), 1000u);
  for (std::size_t i = 0; i < m1.vertices.size(); ++i) ASSERT_EQ(m1.vertices[i], m2.vertices[i]);
  for (std::size_t i = 0; i < m1.tags.size(); ++i) ASSERT_EQ(m1.tags[i].label, m2.tags[i].label);
}

TEST(WorldPlan, TheHighwayIsSparseAndFenced) {
  SceneConfig config;
  config.path.preset = "highway";
  config.duration_s = 30.0;
  const Scene scene(config);
  EXPECT_EQ(scene.roads().config().main_profile.type, SceneType::kHighway);
  std::map<ObjectKind, int> kinds;
  for (const auto& o : scene.plan().objects) ++kinds[o.kind];
  EXPECT_GT(kinds[ObjectKind::kGuardRail], 300);  // both verges and the median, 8 m pieces
  EXPECT_EQ(kinds[ObjectKind::kParkedVehicle], 0);
  EXPECT_LT(kinds[ObjectKind::kBuilding], 20);
  // Fast traffic; the ego cruises at 25 m/s.
  for (const auto& a : scene.actors()) {
    if (a.role == "oncoming" || a.role == "stream") {
      EXPECT_GT(a.speed(0.5 * (a.t_begin + a.t_end)), 20.0) << a.role;
    }
  }
  EXPECT_NEAR(scene.path().velocity_world(10.0).norm(), 25.0, 0.5);
}

TEST(Traffic, TheDemoHasItsHardCases) {
  SceneConfig config;  // the demo
  const Scene scene(config);
  const Actor* alongside = nullptr;
  std::vector<const Actor*> queue;
  int crossing = 0;
  for (const auto& a : scene.actors()) {
    if (a.role == "alongside") alongside = &a;
    if (a.role == "queue") queue.push_back(&a);
    if (a.role == "crossing") ++crossing;
  }
  ASSERT_NE(alongside, nullptr);
  // Abreast of the ego at the ego's speed for several seconds: static in the sensor frame.
  int abreast = 0;
  for (double t = alongside->t_begin; t < alongside->t_end; t += 0.1) {
    const Eigen::Isometry3d T_lidar_actor = scene.path().pose(t).inverse() * alongside->pose(t);
    const double speed_gap = std::abs(alongside->speed(t) - scene.path().velocity_world(t).norm());
    if (std::abs(T_lidar_actor.translation().x()) < 1.5 && speed_gap < 0.3) ++abreast;
  }
  EXPECT_GT(abreast, 50);  // > 5 s
  // The queue waits (static label) and then leaves (moving label), ahead of the ego.
  ASSERT_GE(queue.size(), 2u);
  for (const Actor* car : queue) {
    EXPECT_EQ(label::semantic_of(car->label_at(car->t_begin + 0.5)), label::kCar);
    EXPECT_EQ(label::semantic_of(car->label_at(car->t_end - 0.5)), label::kMovingCar);
    EXPECT_EQ(label::instance_of(car->label_at(car->t_end - 0.5)), car->instance);
  }
  EXPECT_GE(crossing, 1);
  // Instance ids are unique.
  std::set<std::uint16_t> ids;
  for (const auto& a : scene.actors()) EXPECT_TRUE(ids.insert(a.instance).second);
}

TEST(Traffic, NobodyDrivesThroughTheEgoOrAParkedCar) {
  const Scene scene(small_scene(11));
  std::vector<plan::Footprint> parked;
  for (const auto& o : scene.plan().objects) {
    if (o.kind == ObjectKind::kParkedVehicle) parked.push_back({o.xy, 0.5 * o.size.head<2>(), o.yaw});
  }
  ASSERT_GT(parked.size(), 10u);
  for (const auto& a : scene.actors()) {
    for (double t = a.t_begin; t < a.t_end; t += 0.1) {
      const Eigen::Isometry3d T = a.pose(t);
      const Eigen::Vector3d p = scene.path().pose(t).inverse() * T.translation();
      const bool inside = std::abs(p.x()) < 2.35 && std::abs(p.y()) < 0.95;  // the actor's centre inside the ego car
      const plan::Footprint f{T.translation().head<2>(), 0.5 * a.size.head<2>(),
                              std::atan2(T.linear()(1, 0), T.linear()(0, 0))};
      const bool hits_parked = std::any_of(parked.begin(), parked.end(), [&](const auto& q) { return plan::overlap(f, q); });
      EXPECT_FALSE(inside) << a.role << " at t=" << t;
      EXPECT_FALSE(hits_parked) << a.role << " drives through a parked car at t=" << t;
      if (inside || hits_parked) break;
    }
  }
}

}  // namespace
}  // namespace saloam::sim
