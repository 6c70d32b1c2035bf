// How many association + solve rounds frame-to-frame odometry runs: the first solve (no
// velocity yet) until it converges; a later one, with reassociate_step_m set, a single round
// when the constant-velocity prediction was already right and both of `rounds` when the motion
// changed; by default always both.

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "core/odometry/lidar_odometry.hpp"
#include "core/odometry/se3.hpp"
#include "tests/odometry/synthetic_lidar.hpp"

namespace saloam::odometry {
namespace {

Eigen::Isometry3d step() { return test::forward_and_turn(); }

LidarOdometry make_odometry(double reassociate_step_m) {
  LidarOdometryConfig config;
  config.features.mode = features::FeatureMode::kGeometric;
  config.odometry.deskew = false;
  config.odometry.reassociate_step_m = reassociate_step_m;
  return LidarOdometry(config);
}

struct Rounds {
  std::vector<std::uint32_t> per_scan;
  double max_error_m = 0.0;
};

// Scans 0-3 at a constant velocity, then scan 4 after a stop (no motion since scan 3).
Rounds run(double reassociate_step_m) {
  LidarOdometry odometry = make_odometry(reassociate_step_m);
  Rounds rounds;
  OdometryOutput out;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (std::uint64_t k = 0; k < 5; ++k) {
    if (k > 0 && k < 4) T = T * step();
    odometry.process(test::box_room_scan(T, k), {}, preprocess::LabelKind::kNone, out);
    rounds.per_scan.push_back(out.solve_rounds);
    rounds.max_error_m = std::max(rounds.max_error_m, (out.T_odom_lidar.translation() - T.translation()).norm());
  }
  return rounds;
}

// The box room's few planes resolve the motion to a centimetre or so, and a round may move the
// estimate by a few: 5 cm is "close enough" here (on the simulated drives 3 cm is: docs/odometry.md).
TEST(SolveRounds, ARightPredictionTakesOneRoundAndAChangeOfMotionTwo) {
  const Rounds r = run(0.05);
  ASSERT_EQ(r.per_scan.size(), 5U);
  EXPECT_EQ(r.per_scan[0], 0U);  // the first scan: nothing to solve against
  EXPECT_GE(r.per_scan[1], 4U);  // no velocity yet: from the identity, 0.8 m off
  // At the constant velocity the prediction is right: one of the two solves stops after a round.
  EXPECT_EQ(std::min(r.per_scan[2], r.per_scan[3]), 1U);
  EXPECT_LE(std::max(r.per_scan[2], r.per_scan[3]), 2U);
  EXPECT_EQ(r.per_scan[4], 2U);  // stopped: the prediction is 0.8 m off, the first round moves far
  EXPECT_LT(r.max_error_m, 0.05);
}

TEST(SolveRounds, TheDefaultKeepsALoamsFixedRounds) {
  EXPECT_EQ(OdometryConfig{}.reassociate_step_m, 0.0);
  const Rounds r = run(0.0);
  ASSERT_EQ(r.per_scan.size(), 5U);
  EXPECT_GE(r.per_scan[1], 4U);
  for (std::size_t k = 2; k < r.per_scan.size(); ++k) EXPECT_EQ(r.per_scan[k], 2U) << "scan " << k;
  EXPECT_LT(r.max_error_m, 0.05);
}

}  // namespace
}  // namespace saloam::odometry
