#pragma once
// The residuals of one Ceres problem, kept from problem to problem: a solve here adds thousands
// of residuals per round, and each new one cost two allocations (the object and its parameter
// sizes) besides Ceres' own. The rigid residuals (every solve but A-LOAM's joint deskew) are
// reused in place; the others are owned here until the next clear(). The problem must not own
// them (Problem::Options::cost_function_ownership = DO_NOT_TAKE_OWNERSHIP) and must be gone
// before clear().

#include <cstddef>
#include <memory>
#include <vector>

#include <ceres/cost_function.h>

#include "core/residuals/edge_residual.hpp"
#include "core/residuals/plane_residual.hpp"

namespace saloam::residuals {

class CostFunctionPool {
 public:
  /// Forgets the residuals handed out (keeps their memory for the next problem).
  void clear() {
    edges_used_ = 0;
    planes_used_ = 0;
    owned_.clear();
  }
  /// EdgeResidual::Create's residual, owned by the pool.
  ceres::CostFunction* edge(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                            double s = 1.0) {
    if (s < 1.0) return own(EdgeResidual::Create(p, a, b, s));
    return reuse(edges_, edges_used_, [&](RigidEdgeResidual& r) { r.reset(p, a, b); }, p, a, b);
  }
  /// PlaneResidual::Create's residual for the plane through j, l, m, owned by the pool.
  ceres::CostFunction* plane(const Eigen::Vector3d& p, const Eigen::Vector3d& j, const Eigen::Vector3d& l,
                             const Eigen::Vector3d& m, double s = 1.0) {
    Eigen::Vector3d n;
    double d = 0.0;
    PlaneResidual::through(j, l, m, n, d);
    return plane(p, n, d, s);
  }
  /// ... for the plane n . x + d = 0, |n| = 1.
  ceres::CostFunction* plane(const Eigen::Vector3d& p, const Eigen::Vector3d& n, double d, double s = 1.0) {
    if (s < 1.0) return own(PlaneResidual::Create(p, n, d, s));
    return reuse(planes_, planes_used_, [&](RigidPlaneResidual& r) { r.reset(p, n, d); }, p, n, d);
  }

 private:
  template <typename Rigid, typename Reset, typename... Args>
  static ceres::CostFunction* reuse(std::vector<std::unique_ptr<Rigid>>& pool, std::size_t& used, Reset reset,
                                    const Args&... args) {
    if (used < pool.size()) {
      reset(*pool[used]);
    } else {
      pool.push_back(std::make_unique<Rigid>(args...));
    }
    return pool[used++].get();
  }
  ceres::CostFunction* own(ceres::CostFunction* f) {
    owned_.emplace_back(f);
    return f;
  }

  std::vector<std::unique_ptr<RigidEdgeResidual>> edges_;
  std::vector<std::unique_ptr<RigidPlaneResidual>> planes_;
  std::size_t edges_used_ = 0;
  std::size_t planes_used_ = 0;
  std::vector<std::unique_ptr<ceres::CostFunction>> owned_;
};

}  // namespace saloam::residuals
