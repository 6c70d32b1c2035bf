#pragma once
// The Ceres options odometry and mapping solve with: a fixed iteration budget, one thread (so
// that the same input gives the same pose, bit for bit), and no output (hot threads never log);
// and the options of the problems they build each round.

#include <cstdint>

#include <ceres/problem.h>
#include <ceres/solver.h>

namespace saloam::residuals {

inline ceres::Solver::Options quiet_deterministic_options(ceres::LinearSolverType linear_solver,
                                                          std::uint32_t max_iterations) {
  ceres::Solver::Options options;
  options.linear_solver_type = linear_solver;
  options.max_num_iterations = static_cast<int>(max_iterations);
  options.num_threads = 1;
  options.minimizer_progress_to_stdout = false;
  options.logging_type = ceres::SILENT;
  return options;
}

/// A round's problem: it owns nothing (the cost functions are a CostFunctionPool's, the loss
/// and the manifold the solver's own), and it skips Ceres' per-block checks, because every
/// residual comes from an association with finite, checked inputs and the checks cost more
/// than the residuals themselves.
inline ceres::Problem::Options pooled_problem_options() {
  ceres::Problem::Options options;
  options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  options.disable_all_safety_checks = true;
  return options;
}

}  // namespace saloam::residuals
