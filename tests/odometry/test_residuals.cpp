// Edge and plane residuals: values are the geometric distances, and the Jacobians (analytic
// for s = 1, automatic for s < 1) match central differences of the functor; residuals reused
// by the pool evaluate as new ones.

#include <gtest/gtest.h>

#include <memory>
#include <random>
#include <string>
#include <vector>

#include <ceres/numeric_diff_cost_function.h>

#include "core/residuals/cost_function_pool.hpp"
#include "core/residuals/edge_residual.hpp"
#include "core/residuals/plane_residual.hpp"

namespace saloam::residuals {
namespace {

struct Pose {
  double q[4];
  double t[3];
};

Pose random_pose(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> angle(-0.3, 0.3), offset(-2.0, 2.0);
  const Eigen::Quaterniond q = Eigen::AngleAxisd(angle(rng), Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(angle(rng), Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(angle(rng), Eigen::Vector3d::UnitX());
  return {{q.x(), q.y(), q.z(), q.w()}, {offset(rng), offset(rng), offset(rng)}};
}

Eigen::Vector3d random_point(std::mt19937_64& rng, double extent = 20.0) {
  std::uniform_real_distribution<double> u(-extent, extent);
  return {u(rng), u(rng), u(rng)};
}

// Evaluates `cost` and a central-difference version of the same functor at `pose`, and
// compares residuals and both Jacobian blocks (ambient: 4 for q, 3 for t).
template <typename Functor, int kResiduals>
void expect_jacobians_match(ceres::CostFunction* analytic, const Functor& functor, Pose pose) {
  ceres::NumericDiffOptions numeric_options;
  numeric_options.relative_step_size = 1e-7;
  ceres::NumericDiffCostFunction<Functor, ceres::CENTRAL, kResiduals, 4, 3> numeric(
      new Functor(functor), ceres::TAKE_OWNERSHIP, kResiduals, numeric_options);
  const double* parameters[2] = {pose.q, pose.t};
  double residual_a[kResiduals], residual_n[kResiduals];
  double jq_a[kResiduals * 4], jt_a[kResiduals * 3], jq_n[kResiduals * 4], jt_n[kResiduals * 3];
  double* jacobians_a[2] = {jq_a, jt_a};
  double* jacobians_n[2] = {jq_n, jt_n};
  ASSERT_TRUE(analytic->Evaluate(parameters, residual_a, jacobians_a));
  ASSERT_TRUE(numeric.Evaluate(parameters, residual_n, jacobians_n));
  for (int r = 0; r < kResiduals; ++r) EXPECT_NEAR(residual_a[r], residual_n[r], 1e-12);
  for (int k = 0; k < kResiduals * 4; ++k) EXPECT_NEAR(jq_a[k], jq_n[k], 1e-5 * (1.0 + std::abs(jq_n[k]))) << k;
  for (int k = 0; k < kResiduals * 3; ++k) EXPECT_NEAR(jt_a[k], jt_n[k], 1e-5 * (1.0 + std::abs(jt_n[k]))) << k;
  delete analytic;
}

TEST(EdgeResidual, IsTheDistanceToTheLine) {
  // p = (0, 3, 4) is 5 m from the x axis, through a = (-1, 0, 0) and b = (2, 0, 0).
  const Eigen::Vector3d a(-1, 0, 0), b(2, 0, 0), p(0.5, 3, 4);
  const EdgeResidual residual(p, a, b, 1.0);
  const double q[4] = {0, 0, 0, 1}, t[3] = {0, 0, 0};
  double r[3];
  ASSERT_TRUE(residual(q, t, r));
  EXPECT_NEAR(Eigen::Vector3d(r[0], r[1], r[2]).norm(), 5.0, 1e-12);
  // Shifted onto the line by t: zero.
  const double onto[3] = {0, -3, -4};
  ASSERT_TRUE(residual(q, onto, r));
  EXPECT_NEAR(Eigen::Vector3d(r[0], r[1], r[2]).norm(), 0.0, 1e-12);
}

TEST(PlaneResidual, IsTheSignedDistanceToThePlane) {
  // The plane z = 1 through three points; p 2.5 m above it.
  const Eigen::Vector3d j(0, 0, 1), l(1, 0, 1), m(0, 1, 1), p(3, -4, 3.5);
  ceres::CostFunction* cost = PlaneResidual::Create(p, j, l, m);
  const double q[4] = {0, 0, 0, 1}, t[3] = {0, 0, 0};
  const double* parameters[2] = {q, t};
  double r = 0.0;
  ASSERT_TRUE(cost->Evaluate(parameters, &r, nullptr));
  EXPECT_NEAR(std::abs(r), 2.5, 1e-12);
  delete cost;
}

TEST(Residuals, InterpolationIsIdentityAtSweepStartAndFullMotionAtEnd) {
  std::mt19937_64 rng(7);
  const Pose pose = random_pose(rng);
  const Eigen::Vector3d p = random_point(rng), n = Eigen::Vector3d(1, 2, 2).normalized();
  const Eigen::Quaterniond q(pose.q[3], pose.q[0], pose.q[1], pose.q[2]);
  const Eigen::Vector3d t(pose.t[0], pose.t[1], pose.t[2]);
  double r0 = 0.0, r1 = 0.0;
  ASSERT_TRUE(PlaneResidual(p, n, 0.0, 0.0)(pose.q, pose.t, &r0));
  ASSERT_TRUE(PlaneResidual(p, n, 0.0, 1.0)(pose.q, pose.t, &r1));
  EXPECT_NEAR(r0, n.dot(p), 1e-12);
  EXPECT_NEAR(r1, n.dot(q * p + t), 1e-12);
}

TEST(Residuals, RigidCaseUsesTheAnalyticJacobian) {
  const Eigen::Vector3d p(1, 2, 3), a(0, 0, 0), b(1, 0, 0), n(0, 0, 1);
  const std::unique_ptr<ceres::CostFunction> edge(EdgeResidual::Create(p, a, b, 1.0));
  const std::unique_ptr<ceres::CostFunction> plane(PlaneResidual::Create(p, n, 0.0, 1.0));
  const std::unique_ptr<ceres::CostFunction> edge_in_sweep(EdgeResidual::Create(p, a, b, 0.5));
  EXPECT_NE(dynamic_cast<RigidEdgeResidual*>(edge.get()), nullptr);
  EXPECT_NE(dynamic_cast<RigidPlaneResidual*>(plane.get()), nullptr);
  EXPECT_EQ(dynamic_cast<RigidEdgeResidual*>(edge_in_sweep.get()), nullptr);
}

TEST(EdgeResidual, JacobianMatchesNumericDerivative) {
  std::mt19937_64 rng(1);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Vector3d p = random_point(rng), a = random_point(rng), b = random_point(rng);
    const double s = trial % 2 == 0 ? 1.0 : std::uniform_real_distribution<double>(0.05, 0.95)(rng);
    SCOPED_TRACE(trial);
    expect_jacobians_match<EdgeResidual, 3>(EdgeResidual::Create(p, a, b, s), EdgeResidual(p, a, b, s),
                                            random_pose(rng));
  }
}

TEST(PlaneResidual, JacobianMatchesNumericDerivative) {
  std::mt19937_64 rng(2);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Vector3d p = random_point(rng);
    const Eigen::Vector3d n = random_point(rng).normalized();
    const double d = std::uniform_real_distribution<double>(-10.0, 10.0)(rng);
    const double s = trial % 2 == 0 ? 1.0 : std::uniform_real_distribution<double>(0.05, 0.95)(rng);
    SCOPED_TRACE(trial);
    expect_jacobians_match<PlaneResidual, 1>(PlaneResidual::Create(p, n, d, s), PlaneResidual(p, n, d, s),
                                             random_pose(rng));
  }
}

// Evaluates residual and Jacobians of two cost functions at `pose`: equal bit for bit.
void expect_same_evaluation(ceres::CostFunction& a, ceres::CostFunction& b, Pose pose) {
  ASSERT_EQ(a.num_residuals(), b.num_residuals());
  const int n = a.num_residuals();
  const double* parameters[2] = {pose.q, pose.t};
  std::vector<double> ra(n), rb(n), qa(4 * n), qb(4 * n), ta(3 * n), tb(3 * n);
  double* ja[2] = {qa.data(), ta.data()};
  double* jb[2] = {qb.data(), tb.data()};
  ASSERT_TRUE(a.Evaluate(parameters, ra.data(), ja));
  ASSERT_TRUE(b.Evaluate(parameters, rb.data(), jb));
  EXPECT_EQ(ra, rb);
  EXPECT_EQ(qa, qb);
  EXPECT_EQ(ta, tb);
}

TEST(CostFunctionPool, ReusedResidualsEvaluateAsNewOnesAndAreKeptInPlace) {
  std::mt19937_64 rng(3);
  CostFunctionPool pool;
  std::vector<ceres::CostFunction*> first_round;
  for (int round = 0; round < 3; ++round) {
    pool.clear();
    std::vector<ceres::CostFunction*> handed_out;
    for (int k = 0; k < 20; ++k) {
      const Eigen::Vector3d p = random_point(rng), a = random_point(rng), b = random_point(rng), c = random_point(rng);
      const double s = k % 5 == 4 ? 0.5 : 1.0;  // a few in-sweep ones: new each time, owned by the pool
      const Pose pose = random_pose(rng);
      ceres::CostFunction* edge = pool.edge(p, a, b, s);
      ceres::CostFunction* plane = pool.plane(p, a, b, c, s);
      const std::unique_ptr<ceres::CostFunction> new_edge(EdgeResidual::Create(p, a, b, s));
      const std::unique_ptr<ceres::CostFunction> new_plane(PlaneResidual::Create(p, a, b, c, s));
      SCOPED_TRACE("round " + std::to_string(round) + " residual " + std::to_string(k));
      expect_same_evaluation(*edge, *new_edge, pose);
      expect_same_evaluation(*plane, *new_plane, pose);
      if (s >= 1.0) {
        handed_out.push_back(edge);
        handed_out.push_back(plane);
      }
    }
    // The rigid ones are the same objects from round to round (no allocation once grown).
    if (round == 0) first_round = handed_out;
    EXPECT_EQ(handed_out, first_round);
  }
}

}  // namespace
}  // namespace saloam::residuals
