#pragma once
// The Ceres options odometry and mapping solve with: a fixed iteration budget, one thread (so
// that the same input gives the same pose, bit for bit), and no output (hot threads never log).

#include <cstdint>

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

}  // namespace saloam::residuals
