// The local map: per-group clouds and trees, and the footprint that cuts it to where the scan's
// features are without changing any accepted correspondence.

#include <gtest/gtest.h>

#include <random>

#include "core/mapping/local_map.hpp"

namespace saloam::mapping {
namespace {

TEST(Footprint, ContainsEverythingWithinReachOfItsPoints) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<float> u(-100.0F, 100.0F);
  std::vector<Eigen::Vector3f> features;
  for (int i = 0; i < 200; ++i) features.emplace_back(u(rng), u(rng), 0.2F * u(rng));
  Footprint footprint;
  footprint.build(Eigen::Vector3d(-125, -125, -75), Eigen::Vector3d(125, 125, 75), 2.0, features);
  std::uniform_real_distribution<float> dir(-1.0F, 1.0F);
  std::size_t outside = 0;
  for (const auto& f : features) {
    for (int k = 0; k < 50; ++k) {
      Eigen::Vector3f d(dir(rng), dir(rng), dir(rng));
      const Eigen::Vector3f q = f + d.normalized() * 1.999F * std::abs(dir(rng));
      EXPECT_TRUE(footprint.contains(q.x(), q.y(), q.z()));
    }
  }
  // Far from every feature: mostly outside (the footprint is a cut, not the whole box).
  for (int k = 0; k < 1000; ++k) outside += !footprint.contains(u(rng), u(rng), 0.2F * u(rng));
  EXPECT_GT(outside, 500U);
  EXPECT_FALSE(footprint.contains(200.0F, 0.0F, 0.0F));  // outside the box
}

TEST(LocalMap, FootprintKeepsEveryAcceptedNeighbourhood) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<float> u(-60.0F, 60.0F);
  std::uniform_real_distribution<float> small(-0.4F, 0.4F);
  map::CubeMap cubes;
  std::vector<map::MapPoint> points;
  for (int i = 0; i < 40000; ++i) {
    map::MapPoint p;
    p.x_m = u(rng);
    p.y_m = u(rng);
    p.z_m = small(rng) - 1.7F;  // a rough ground
    p.group = semantic::LabelGroup::kGround;
    points.push_back(p);
  }
  cubes.insert(map::FeatureKind::kPlane, points, 0.0F, 3.0F);
  std::vector<std::uint32_t> slots;
  cubes.local_slots(Eigen::Vector3d::Zero(), slots);
  std::vector<Eigen::Vector3f> queries;
  for (int i = 0; i < 300; ++i) queries.emplace_back(0.3F * u(rng), 0.3F * u(rng), -1.7F);
  Footprint footprint;
  footprint.build(Eigen::Vector3d(-125, -125, -75), Eigen::Vector3d(125, 125, 75), 2.0, queries);
  LocalMap all;
  LocalMap cut;
  all.build(cubes, slots, true);
  cut.build(cubes, slots, true, &footprint);
  EXPECT_LT(cut.size(map::FeatureKind::kPlane), all.size(map::FeatureKind::kPlane) / 2);
  std::size_t accepted = 0;
  for (const auto& q : queries) {
    FitPoints a, b;
    const bool found_all = all.nearest5(map::FeatureKind::kPlane, semantic::LabelGroup::kGround, q, 1.0F, a);
    const bool found_cut = cut.nearest5(map::FeatureKind::kPlane, semantic::LabelGroup::kGround, q, 1.0F, b);
    ASSERT_EQ(found_all, found_cut);
    if (!found_all) continue;
    ++accepted;
    for (std::size_t i = 0; i < kFitPoints; ++i) EXPECT_TRUE(a[i] == b[i]);
  }
  EXPECT_GT(accepted, 100U);
  EXPECT_EQ(cut.size(map::FeatureKind::kEdge), 0U);
}

}  // namespace
}  // namespace saloam::mapping
