// core/eval properties on synthetic trajectories: Umeyama recovers known transforms, the errors
// of a trajectory with itself are zero, a 1 % scale error is a 1 % KITTI error, pairs and
// association follow evo's rules, and bad requests are refused with a reason.
//
// Random numbers: std::mt19937_64 with uniform_real_distribution (libstdc++; the expected
// values do not depend on the draws).

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "core/eval/evaluation.hpp"

namespace saloam::eval {
namespace {

using trajectory::Trajectory;

// A drive: forward along x with a slow yaw and a gentle climb, 10 Hz, `step_m` per frame.
Trajectory drive(std::size_t n, double step_m, double yaw_rate_rad_per_frame = 0.004) {
  Trajectory trajectory;
  trajectory.has_stamps = true;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (std::size_t i = 0; i < n; ++i) {
    trajectory.poses.push_back({static_cast<std::int64_t>(i) * 100'000'000, T});
    Eigen::Isometry3d step = Eigen::Isometry3d::Identity();
    step.translation() = Eigen::Vector3d(step_m, 0.0, 0.002 * step_m);
    step.linear() =
        Eigen::AngleAxisd(yaw_rate_rad_per_frame * std::sin(0.01 * static_cast<double>(i)), Eigen::Vector3d::UnitZ())
            .toRotationMatrix();
    T = T * step;
  }
  return trajectory;
}

Eigen::Isometry3d random_pose(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> angle(-std::numbers::pi, std::numbers::pi), offset(-50.0, 50.0);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(angle(rng), Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(0.5 * angle(rng), Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(angle(rng), Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(offset(rng), offset(rng), offset(rng));
  return T;
}

TEST(Umeyama, RecoversKnownSE3AndSim3) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> coordinate(-100.0, 100.0);
  Eigen::Matrix3Xd src(3, 200);
  for (Eigen::Index i = 0; i < src.cols(); ++i)
    src.col(i) = Eigen::Vector3d(coordinate(rng), coordinate(rng), coordinate(rng));
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::Isometry3d T = random_pose(rng);
    for (const double scale : {1.0, 0.37, 2.5}) {
      const Eigen::Matrix3Xd dst = (scale * T.linear() * src).colwise() + T.translation();
      const AlignmentTransform fit = umeyama_alignment(src, dst, scale != 1.0);
      EXPECT_LT((fit.R - T.linear()).cwiseAbs().maxCoeff(), 1e-10);
      EXPECT_LT((fit.t - T.translation()).cwiseAbs().maxCoeff(), 1e-8);
      EXPECT_NEAR(fit.scale, scale, 1e-12);
    }
  }
}

TEST(Umeyama, RefusesCollinearPoints) {
  Eigen::Matrix3Xd line(3, 10);
  for (Eigen::Index i = 0; i < 10; ++i)
    line.col(i) = Eigen::Vector3d(static_cast<double>(i), 2.0 * static_cast<double>(i), 0.0);
  // A line still fixes the rotation up to a spin about it (rank 1 < 2): refused as evo does.
  EXPECT_THROW(umeyama_alignment(line, line, false), EvalError);
  EXPECT_THROW(umeyama_alignment(line.leftCols(1), line.leftCols(1), false), EvalError);
}

TEST(Evaluation, ErrorsOfATrajectoryWithItselfAreZero) {
  const Trajectory ref = drive(600, 1.0);
  for (const Alignment alignment : {Alignment::kNone, Alignment::kSE3, Alignment::kSim3, Alignment::kOrigin}) {
    EvaluationConfig config;
    config.alignment = alignment;
    config.rpe.unit = DeltaUnit::kMetres;
    config.rpe.delta = 50.0;
    const Evaluation e = evaluate(ref, ref, config);
    const double tolerance = alignment == Alignment::kNone ? 0.0 : 1e-9;
    EXPECT_LE(e.ape.translation_m.max, tolerance) << to_string(alignment);
    EXPECT_LE(e.ape.rotation_deg.max, 1e-6) << to_string(alignment);
    EXPECT_LE(e.rpe.translation_m.max, 1e-9);
    ASSERT_TRUE(e.kitti.has_value());
    EXPECT_LE(e.kitti->t_err_percent, 1e-9);
  }
}

TEST(Evaluation, ApeSeesAKnownOffsetAndAlignmentRemovesIt) {
  const Trajectory ref = drive(300, 1.0);
  std::mt19937_64 rng(11);
  const Eigen::Isometry3d offset = random_pose(rng);
  Trajectory est = ref;
  for (auto& pose : est.poses) pose.T_world_sensor = offset * pose.T_world_sensor;
  EvaluationConfig config;
  config.kitti_error = false;
  const Evaluation raw = evaluate(ref, est, config);
  // Per pose |offset * t - t|: checked against a direct computation at one pose.
  const Eigen::Vector3d t = ref.poses[123].T_world_sensor.translation();
  EXPECT_NEAR(raw.ape.translation_error_m[123], (offset * t - t).norm(), 1e-9);
  EXPECT_NEAR(raw.ape.rotation_deg.min, Eigen::AngleAxisd(offset.linear()).angle() * 180.0 / std::numbers::pi, 1e-6);
  config.alignment = Alignment::kSE3;
  const Evaluation aligned = evaluate(ref, est, config);
  EXPECT_LT(aligned.ape.translation_m.max, 1e-8);
  EXPECT_LT((aligned.alignment.R * offset.linear() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-10);
  // The RPE does not see a rigid offset of the whole trajectory.
  EXPECT_LT(raw.rpe.translation_m.max, 1e-9);
}

TEST(KittiError, UniformOnePercentScaleIsOnePercent) {
  // Straight drive, 0.1 m per frame: every segment's chord is its ground-truth path length,
  // which exceeds L by less than one frame, so t_err = 1 % * chord / L in [1 %, 1.001 %].
  Trajectory ref = drive(12'000, 0.1, 0.0);
  Trajectory est = ref;
  for (auto& pose : est.poses) pose.T_world_sensor.translation() *= 1.01;
  const auto error = compute_kitti_error(ref, est);
  ASSERT_TRUE(error.has_value());
  EXPECT_EQ(error->per_length.size(), 8U);
  EXPECT_GE(error->t_err_percent, 1.0 - 1e-9);
  EXPECT_LE(error->t_err_percent, 1.001 + 1e-9);
  EXPECT_NEAR(error->r_err_deg_per_100m, 0.0, 1e-6);
  for (const auto& segment : error->segments) {
    const double chord_m = (ref.poses[segment.last_frame].T_world_sensor.translation() -
                            ref.poses[segment.first_frame].T_world_sensor.translation())
                               .norm();
    EXPECT_NEAR(segment.t_err, 0.01 * chord_m / segment.length_m, 1e-9);
    EXPECT_EQ(segment.first_frame % 10, 0U);
  }
  // On a curved drive, Sim(3) alignment finds the scale back (1 / 1.01) and APE removes it.
  Trajectory curved = drive(600, 1.0);
  Trajectory scaled = curved;
  for (auto& pose : scaled.poses) pose.T_world_sensor.translation() *= 1.01;
  EXPECT_NEAR(fit_alignment(curved, scaled, Alignment::kSim3).scale, 1.0 / 1.01, 1e-9);
}

TEST(KittiError, ShortPathsHaveNone) { EXPECT_FALSE(compute_kitti_error(drive(50, 1.0), drive(50, 1.0)).has_value()); }

TEST(RpePairs, FollowEvoFilters) {
  const Trajectory poses = drive(101, 1.0, 0.0);
  RpeConfig config;
  config.delta = 10;
  auto pairs = rpe_pairs(poses, config);
  ASSERT_EQ(pairs.size(), 10U);
  EXPECT_EQ(pairs.front(), (IndexPair{0, 10}));
  EXPECT_EQ(pairs.back(), (IndexPair{90, 100}));
  config.all_pairs = true;
  EXPECT_EQ(rpe_pairs(poses, config).size(), 91U);  // (i, i + 10): linear, not quadratic
  config.unit = DeltaUnit::kMetres;
  config.all_pairs = false;
  config.delta = 10.0;
  pairs = rpe_pairs(poses, config);  // ids where 10 m accumulated: 10, 20, ...
  ASSERT_FALSE(pairs.empty());
  EXPECT_EQ(pairs.front().first, 10U);
  EXPECT_EQ(pairs.front().second, 20U);
  config.all_pairs = true;
  pairs = rpe_pairs(poses, config);  // nearest to 10 m within +-1 m: (i, i + 10), then (91, 100) at 9 m
  ASSERT_EQ(pairs.size(), 92U);
  for (std::size_t k = 0; k < 91; ++k) EXPECT_EQ(pairs[k], (IndexPair{k, k + 10}));
  EXPECT_EQ(pairs.back(), (IndexPair{91, 100}));
  config.delta = 1000.0;
  EXPECT_THROW(rpe_pairs(poses, config), EvalError);
  config.unit = DeltaUnit::kFrames;
  config.delta = 1.5;
  EXPECT_THROW(rpe_pairs(poses, config), EvalError);
  config.delta = 0.0;
  EXPECT_THROW(rpe_pairs(poses, config), EvalError);
  // A delta beyond size_t converted to 0 on x86 (undefined): consecutive pairs then looped
  // forever (i += 0), allocating until the machine ran out of memory.
  for (const bool all : {false, true}) {
    config.all_pairs = all;
    for (const double huge : {1e30, 1.8446744073709552e19, 1e6}) {
      config.delta = huge;
      EXPECT_THROW(rpe_pairs(poses, config), EvalError) << huge;
    }
  }
}

TEST(Association, ByTimeTakesTheNearestStampWithinTheLimit) {
  Trajectory ref = drive(20, 1.0);
  Trajectory est;
  est.has_stamps = true;
  // 5 ms late; a pose between two reference stamps (exactly halfway: the earlier one wins);
  // one 30 ms off (dropped).
  for (const std::int64_t stamp_ns : {105'000'000LL, 250'000'000LL, 430'000'000LL, 800'000'000LL, 905'000'000LL}) {
    est.poses.push_back({stamp_ns, Eigen::Isometry3d::Identity()});
  }
  AssociationConfig config;
  config.max_time_diff_s = 0.06;
  const Association wide = associate_by_time(ref, est, config);
  ASSERT_EQ(wide.ref_index.size(), 5U);
  EXPECT_EQ(wide.ref_index[1], 2U);  // 0.25 s: 0.2 and 0.3 s are as near; the first wins
  config.max_time_diff_s = 0.01;
  const Association tight = associate_by_time(ref, est, config);
  EXPECT_EQ(tight.ref_index, (std::vector<std::size_t>{1, 8, 9}));
  EXPECT_EQ(tight.est_index, (std::vector<std::size_t>{0, 3, 4}));
  config.est_time_offset_s = -0.005;  // the estimate's clock is 5 ms late
  EXPECT_EQ(associate_by_time(ref, est, config).ref_index, (std::vector<std::size_t>{1, 8, 9}));
  config.min_pairs = 4;
  EXPECT_THROW(associate_by_time(ref, est, config), EvalError);
  Trajectory unstamped = ref;
  unstamped.has_stamps = false;
  EXPECT_THROW(associate_by_time(unstamped, est), EvalError);
  EXPECT_THROW(associate_by_index(ref, est), EvalError);  // 20 vs 5 poses
}

// Offsets and limits beyond int64 nanoseconds (llround overflows, then the negated offset does)
// or NaN are refused by name instead of matching by chance.
TEST(Association, ByTimeRefusesOffsetsAndLimitsOutOfRange) {
  const Trajectory ref = drive(20, 1.0);
  const Trajectory est = drive(10, 1.0);
  for (const double bad : {1e300, -1e12, std::numeric_limits<double>::quiet_NaN()}) {
    AssociationConfig offset;
    offset.est_time_offset_s = bad;
    AssociationConfig limit;
    limit.max_time_diff_s = bad;
    for (const auto& [config, name] : {std::pair{offset, "time offset"}, std::pair{limit, "time difference"}}) {
      try {
        (void)associate_by_time(ref, est, config);
        ADD_FAILURE() << name << " " << bad << " accepted";
      } catch (const EvalError& e) {
        EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << bad << ": " << e.what();
      }
    }
  }
}

TEST(Evaluation, RefusesTrajectoriesInDifferentFrames) {
  const Trajectory ref = drive(50, 1.0);
  Trajectory est = ref;
  est.frame = trajectory::SensorFrame::kCamera;
  EXPECT_THROW(evaluate(ref, est, {}), EvalError);
}

TEST(Statistics, MatchNumpyDefinitions) {
  const ErrorStatistics s = compute_statistics({3.0, 1.0, 4.0, 1.0, 5.0, 9.0});
  EXPECT_EQ(s.count, 6U);
  EXPECT_DOUBLE_EQ(s.mean, 23.0 / 6.0);
  EXPECT_DOUBLE_EQ(s.median, 3.5);
  EXPECT_DOUBLE_EQ(s.sse, 133.0);
  EXPECT_DOUBLE_EQ(s.rmse, std::sqrt(133.0 / 6.0));
  EXPECT_DOUBLE_EQ(s.std, std::sqrt(133.0 / 6.0 - (23.0 / 6.0) * (23.0 / 6.0)));
  EXPECT_DOUBLE_EQ(s.min, 1.0);
  EXPECT_DOUBLE_EQ(s.max, 9.0);
  EXPECT_THROW(compute_statistics({}), EvalError);
  // Small angles through the quaternion keep their precision (acos of the trace would not).
  const double angle = 1e-7;
  EXPECT_NEAR(rotation_angle_rad(Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitY()).toRotationMatrix()), angle, 1e-15);
}

}  // namespace
}  // namespace saloam::eval
