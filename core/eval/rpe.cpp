#include "core/eval/rpe.hpp"

#include <cmath>
#include <numbers>

#include <fmt/format.h>

namespace saloam::eval {

std::string_view to_string(DeltaUnit unit) { return unit == DeltaUnit::kFrames ? "frames" : "m"; }

namespace {

std::vector<IndexPair> pairs_by_index(std::size_t n, std::size_t delta, bool all_pairs) {
  std::vector<IndexPair> pairs;
  if (all_pairs) {
    for (std::size_t i = 0; i + delta < n; ++i) pairs.emplace_back(i, i + delta);
  } else {
    for (std::size_t i = 0; i + delta < n; i += delta) pairs.emplace_back(i, i + delta);
  }
  return pairs;
}

// evo's filter_pairs_by_path without all_pairs: walk the path, and whenever the length since
// the last id reaches delta, the current pose becomes the next id.
std::vector<IndexPair> consecutive_pairs_by_path(const trajectory::Trajectory& poses, double delta_m) {
  std::vector<std::size_t> ids;
  double path_m = 0.0;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const auto& previous = poses.poses[i == 0 ? 0 : i - 1].T_world_sensor.translation();
    path_m += (poses.poses[i].T_world_sensor.translation() - previous).norm();
    if (path_m >= delta_m) {
      ids.push_back(i);
      path_m = 0.0;
    }
  }
  std::vector<IndexPair> pairs;
  for (std::size_t k = 0; k + 1 < ids.size(); ++k) pairs.emplace_back(ids[k], ids[k + 1]);
  return pairs;
}

// evo's filter_pairs_by_path with all_pairs: for each i, bounded_binary_search over x of the
// path length from i to x (0 for x <= i, non-decreasing), accepting values in
// [delta - tol, delta + tol] and refining towards the one nearest delta. The path length from
// i to x is d[x] - d[i] with d the cumulative distances (evo sums the steps each time).
std::vector<IndexPair> all_pairs_by_path(const trajectory::Trajectory& poses, double delta_m, double tol_m) {
  const std::vector<double> d = trajectory::distances_travelled(poses);
  const auto n = static_cast<std::ptrdiff_t>(d.size());
  const double lower = delta_m - tol_m;
  const double upper = delta_m + tol_m;
  std::vector<IndexPair> pairs;
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    const auto length = [&](std::ptrdiff_t x) {
      return x <= i ? 0.0 : d[static_cast<std::size_t>(std::min(x, n - 1))] - d[static_cast<std::size_t>(i)];
    };
    std::ptrdiff_t start = 0, end = n - 1, mid = -1;
    bool found = false;
    while (start <= end && !found) {
      mid = (start + end) / 2;
      const double value = length(mid);
      if (lower <= value && value <= upper) {
        const double residual = std::abs(value - delta_m);
        if (std::abs(length(mid - 1) - delta_m) <= residual) {
          end = mid - 1;
          continue;
        }
        if (std::abs(length(mid + 1) - delta_m) < residual) {
          start = mid + 1;
          continue;
        }
        found = true;
      }
      if (!found) {
        if (delta_m < value) {
          end = mid - 1;
        } else {
          start = mid + 1;
        }
      }
    }
    if (found) pairs.emplace_back(static_cast<std::size_t>(i), static_cast<std::size_t>(mid));
  }
  return pairs;
}

}  // namespace

std::vector<IndexPair> rpe_pairs(const trajectory::Trajectory& poses, const RpeConfig& config) {
  if (!(config.delta > 0.0) || !std::isfinite(config.delta)) {
    throw EvalError(fmt::format("RPE delta must be a positive number, got {}", config.delta));
  }
  std::vector<IndexPair> pairs;
  if (config.unit == DeltaUnit::kFrames) {
    if (config.delta != std::floor(config.delta)) {
      throw EvalError(fmt::format("RPE delta in frames must be an integer, got {}", config.delta));
    }
    // No pair spans more frames than there are; a larger delta would not even fit size_t.
    if (config.delta < static_cast<double>(poses.size())) {
      pairs = pairs_by_index(poses.size(), static_cast<std::size_t>(config.delta), config.all_pairs);
    }
  } else if (config.all_pairs) {
    pairs = all_pairs_by_path(poses, config.delta, config.delta * config.rel_delta_tol);
  } else {
    pairs = consecutive_pairs_by_path(poses, config.delta);
  }
  if (pairs.empty()) {
    throw EvalError(fmt::format("RPE delta = {} ({}) gives no pose pairs among {} poses: use a smaller delta{}",
                                config.delta, to_string(config.unit), poses.size(),
                                config.all_pairs && config.unit == DeltaUnit::kMetres ? " or a larger tolerance" : ""));
  }
  return pairs;
}

RpeResult compute_rpe(const trajectory::Trajectory& ref, const trajectory::Trajectory& est, const RpeConfig& config) {
  if (ref.size() != est.size()) throw EvalError("RPE needs associated trajectories of equal size");
  RpeResult result;
  result.pairs = rpe_pairs(config.pairs_from_reference ? ref : est, config);
  result.translation_error_m.reserve(result.pairs.size());
  result.rotation_error_deg.reserve(result.pairs.size());
  for (const auto& [i, j] : result.pairs) {
    const Eigen::Isometry3d Q_rel = ref.poses[i].T_world_sensor.inverse() * ref.poses[j].T_world_sensor;
    const Eigen::Isometry3d P_rel = est.poses[i].T_world_sensor.inverse() * est.poses[j].T_world_sensor;
    const Eigen::Isometry3d E = Q_rel.inverse() * P_rel;
    result.translation_error_m.push_back(E.translation().norm());
    result.rotation_error_deg.push_back(rotation_angle_rad(E.linear()) * 180.0 / std::numbers::pi);
  }
  result.translation_m = compute_statistics(result.translation_error_m);
  result.rotation_deg = compute_statistics(result.rotation_error_deg);
  return result;
}

}  // namespace saloam::eval
