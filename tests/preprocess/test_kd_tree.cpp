// The k-d tree's k-nearest search against brute force, and its bounded form against the
// unbounded one: the same points in the same order (ties included), cut at the bound. The
// bound must not change a single correspondence of odometry or mapping, only spare work.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "core/preprocess/kd_tree.hpp"

namespace saloam::preprocess {
namespace {

struct Point {
  float x_m = 0.0F;
  float y_m = 0.0F;
  float z_m = 0.0F;
};

float squared(const Point& p, const float q[3]) {
  const float dx = p.x_m - q[0], dy = p.y_m - q[1], dz = p.z_m - q[2];
  return dx * dx + dy * dy + dz * dz;
}

// Half the points on a coarse grid (many equal distances), half scattered.
std::vector<Point> cloud(std::mt19937& rng, std::size_t n) {
  std::uniform_real_distribution<float> spread(-20.0F, 20.0F);
  std::uniform_int_distribution<int> cell(-10, 10);
  std::vector<Point> points(n);
  for (std::size_t i = 0; i < n; ++i) {
    points[i] = i % 2 == 0 ? Point{static_cast<float>(cell(rng)), static_cast<float>(cell(rng)), static_cast<float>(cell(rng) % 3)}
                           : Point{spread(rng), spread(rng), spread(rng) * 0.2F};
  }
  return points;
}

TEST(KdTree, NearestKMatchesBruteForceDistances) {
  std::mt19937 rng(11);
  const std::vector<Point> points = cloud(rng, 3000);
  KdTree<Point> tree;
  tree.build(points);
  std::uniform_real_distribution<float> where(-25.0F, 25.0F);
  std::vector<float> all(points.size());
  for (int trial = 0; trial < 300; ++trial) {
    const float q[3] = {where(rng), where(rng), where(rng) * 0.2F};
    for (std::size_t i = 0; i < points.size(); ++i) all[i] = squared(points[i], q);
    std::sort(all.begin(), all.end());
    std::uint32_t index[8];
    float d2[8];
    ASSERT_EQ(tree.nearest_k(q, 8, index, d2), 8U);
    for (std::size_t k = 0; k < 8; ++k) {
      EXPECT_EQ(d2[k], all[k]) << "trial " << trial << ", neighbour " << k;
      EXPECT_EQ(d2[k], squared(points[index[k]], q));
    }
  }
}

TEST(KdTree, BoundedSearchIsTheUnboundedOneCutAtTheBound) {
  std::mt19937 rng(12);
  const std::vector<Point> points = cloud(rng, 2000);
  KdTree<Point> tree;
  tree.build(points);
  std::uniform_real_distribution<float> where(-30.0F, 30.0F);  // some queries outside the cloud
  std::size_t cut = 0, empty = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const float q[3] = {where(rng), where(rng), where(rng) * 0.3F};
    for (const std::size_t k : {1U, 2U, 5U, 8U}) {
      std::uint32_t free_index[8], index[8];
      float free_d2[8], d2[8];
      const std::size_t n_free = tree.nearest_k(q, k, free_index, free_d2);
      ASSERT_EQ(n_free, k);
      // Bounds between, at and beyond the neighbours' distances.
      for (const float bound : {0.25F, 1.0F, free_d2[0], free_d2[k - 1], 4.0F, 25.0F,
                                std::numeric_limits<float>::max()}) {
        const std::size_t n = tree.nearest_k(q, k, index, d2, bound);
        std::size_t expected = 0;
        while (expected < n_free && free_d2[expected] < bound) ++expected;
        ASSERT_EQ(n, expected) << "trial " << trial << ", k " << k << ", bound " << bound;
        for (std::size_t i = 0; i < n; ++i) {
          EXPECT_EQ(index[i], free_index[i]) << "trial " << trial << ", k " << k << ", bound " << bound;
          EXPECT_EQ(d2[i], free_d2[i]);
        }
        cut += n < k;
        empty += n == 0;
      }
    }
  }
  EXPECT_GT(cut, 1000U);  // the bounds did cut the results, down to nothing
  EXPECT_GT(empty, 100U);
}

TEST(KdTree, EmptyTreeAndNoNeighboursFindNothing) {
  KdTree<Point> tree;
  tree.build({});
  const float q[3] = {0.0F, 0.0F, 0.0F};
  std::uint32_t index[2];
  float d2[2];
  EXPECT_EQ(tree.nearest_k(q, 2, index, d2), 0U);
  const std::vector<Point> one{{1.0F, 0.0F, 0.0F}};
  tree.build(one);
  EXPECT_EQ(tree.nearest_k(q, 0, index, d2), 0U);
  EXPECT_EQ(tree.nearest_k(q, 2, index, d2), 1U);
  EXPECT_EQ(tree.nearest_k(q, 2, index, d2, 1.0F), 0U);  // exactly at the bound: not closer
  EXPECT_EQ(tree.nearest_k(q, 2, index, d2, 1.0001F), 1U);
}

}  // namespace
}  // namespace saloam::preprocess
