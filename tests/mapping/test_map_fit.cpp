// A-LOAM's line and plane tests on the 5 nearest map points.

#include <gtest/gtest.h>

#include <random>

#include "core/mapping/map_fit.hpp"

namespace saloam::mapping {
namespace {

FitPoints along(const Eigen::Vector3d& start, const Eigen::Vector3d& step, double jitter, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-jitter, jitter);
  FitPoints points;
  for (std::size_t i = 0; i < kFitPoints; ++i) {
    points[i] = start + static_cast<double>(i) * step + Eigen::Vector3d(u(rng), u(rng), u(rng));
  }
  return points;
}

double distance_to_line(const Eigen::Vector3d& p, const Line& line) {
  return (p - line.a).cross(p - line.b).norm() / (line.a - line.b).norm();
}

TEST(MapFit, ElongatedPointsAreALine) {
  const FitConfig config;
  const FitPoints points = along({10.0, 2.0, 0.0}, {0.0, 0.0, 0.3}, 0.01, 1);  // a vertical pole
  const auto line = fit_line(points, config);
  ASSERT_TRUE(line.has_value());
  EXPECT_NEAR((line->a - line->b).norm(), 0.2, 1e-9);  // c +- 0.1 u
  EXPECT_NEAR(std::fabs((line->a - line->b).normalized().z()), 1.0, 1e-3);
  EXPECT_LT(distance_to_line({10.0, 2.0, 5.0}, *line), 0.02);
  EXPECT_NEAR(distance_to_line({11.0, 2.0, 0.6}, *line), 1.0, 0.02);
}

TEST(MapFit, ACompactClusterIsNoLine) {
  FitPoints points = {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.3, 0, 0), Eigen::Vector3d(0, 0.3, 0),
                      Eigen::Vector3d(0.3, 0.3, 0), Eigen::Vector3d(0.15, 0.15, 0)};
  EXPECT_FALSE(fit_line(points, FitConfig{}).has_value());
}

TEST(MapFit, CoplanarPointsAreAPlane) {
  const FitConfig config;
  // The wall x = 12 with jitter below the 0.2 m gate.
  FitPoints points;
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (auto& p : points) p = Eigen::Vector3d(12.0 + 0.02 * u(rng), 3.0 * u(rng), 2.0 + u(rng));
  const auto plane = fit_plane(points, Eigen::Vector3d(0.0, 0.0, 1.7), config);
  ASSERT_TRUE(plane.has_value());
  EXPECT_NEAR(plane->n.norm(), 1.0, 1e-12);
  EXPECT_NEAR(std::fabs(plane->n.x()), 1.0, 1e-2);
  EXPECT_NEAR(plane->n.dot(Eigen::Vector3d(12.0, 0.0, 0.0)) + plane->d, 0.0, 0.02);
  EXPECT_NEAR(std::fabs(plane->n.dot(Eigen::Vector3d(13.0, 0.5, 2.0)) + plane->d), 1.0, 0.03);
}

TEST(MapFit, APointOffThePlaneRejectsIt) {
  FitPoints points = {Eigen::Vector3d(5, 0, 0), Eigen::Vector3d(5, 1, 0), Eigen::Vector3d(5, 0, 1),
                      Eigen::Vector3d(5, 1, 1), Eigen::Vector3d(5.6, 0.5, 0.5)};
  EXPECT_FALSE(fit_plane(points, Eigen::Vector3d::Zero(), FitConfig{}).has_value());
}

// A-LOAM's n . x = -1 has no solution for a plane through its origin; fitting relative to the
// sensor (which no observed plane contains) handles the ground under the world origin.
TEST(MapFit, APlaneThroughTheWorldOriginIsFound) {
  FitPoints points = {Eigen::Vector3d(-1, -1, 0), Eigen::Vector3d(1, -1, 0), Eigen::Vector3d(-1, 1, 0),
                      Eigen::Vector3d(1, 1, 0), Eigen::Vector3d(0.2, 0.1, 0)};
  const auto plane = fit_plane(points, Eigen::Vector3d(0.0, 0.0, 1.73), FitConfig{});
  ASSERT_TRUE(plane.has_value());
  EXPECT_NEAR(std::fabs(plane->n.z()), 1.0, 1e-9);
  EXPECT_NEAR(plane->d, 0.0, 1e-9);
}

}  // namespace
}  // namespace saloam::mapping
