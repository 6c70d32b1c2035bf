#include "core/eval/association.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/eval/statistics.hpp"

namespace saloam::eval {

namespace {

Association reduce(const trajectory::Trajectory& ref, const trajectory::Trajectory& est,
                   std::vector<std::size_t> ref_index, std::vector<std::size_t> est_index) {
  Association association;
  association.ref.frame = ref.frame;
  association.ref.has_stamps = ref.has_stamps;
  association.est.frame = est.frame;
  association.est.has_stamps = est.has_stamps;
  for (std::size_t k = 0; k < ref_index.size(); ++k) {
    association.ref.poses.push_back(ref.poses[ref_index[k]]);
    association.est.poses.push_back(est.poses[est_index[k]]);
  }
  association.ref_index = std::move(ref_index);
  association.est_index = std::move(est_index);
  return association;
}

}  // namespace

Association associate_by_index(const trajectory::Trajectory& ref, const trajectory::Trajectory& est,
                               const AssociationConfig& config) {
  if (ref.size() != est.size()) {
    throw EvalError(
        fmt::format("association by index needs as many estimated as reference poses: {} vs {} "
                    "(use association by time with stamped trajectories)",
                    est.size(), ref.size()));
  }
  if (ref.size() < config.min_pairs) {
    throw EvalError(fmt::format("only {} poses; at least {} are needed", ref.size(), config.min_pairs));
  }
  std::vector<std::size_t> index(ref.size());
  for (std::size_t i = 0; i < index.size(); ++i) index[i] = i;
  return reduce(ref, est, index, index);
}

Association associate_by_time(const trajectory::Trajectory& ref, const trajectory::Trajectory& est,
                              const AssociationConfig& config) {
  if (!ref.has_stamps || !est.has_stamps) {
    throw EvalError("association by time needs stamps in both trajectories (a KITTI pose file needs its times.txt)");
  }
  // Bounded before the conversion to int64 ns (llround overflows beyond ~292 years, and the
  // offset is negated below); a year is far beyond any clock offset between two recorders.
  constexpr double kMaxSeconds = 365.0 * 86400.0;
  if (!(std::abs(config.est_time_offset_s) <= kMaxSeconds)) {
    throw EvalError(fmt::format("estimate time offset (--t-offset) {} s is not a number within +-{} s",
                                config.est_time_offset_s, kMaxSeconds));
  }
  if (!(config.max_time_diff_s >= 0.0 && config.max_time_diff_s <= kMaxSeconds)) {
    throw EvalError(fmt::format("largest time difference (--t-max-diff) {} s is not a number within 0..{} s",
                                config.max_time_diff_s, kMaxSeconds));
  }
  const auto offset_ns = static_cast<std::int64_t>(std::llround(config.est_time_offset_s * 1e9));
  const auto max_diff_ns = static_cast<std::int64_t>(std::llround(config.max_time_diff_s * 1e9));
  // Stamps are strictly increasing (the readers check), so the nearest one is found by bisection.
  const bool est_is_short = est.size() <= ref.size();
  const auto& shorter = est_is_short ? est : ref;
  const auto& longer = est_is_short ? ref : est;
  const std::int64_t shift_ns = est_is_short ? -offset_ns : offset_ns;  // added to the longer's stamps
  std::vector<std::int64_t> long_stamps(longer.size());
  for (std::size_t j = 0; j < longer.size(); ++j) long_stamps[j] = longer.poses[j].stamp_ns + shift_ns;

  std::vector<std::size_t> short_index, long_index;
  for (std::size_t i = 0; i < shorter.size(); ++i) {
    const std::int64_t stamp = shorter.poses[i].stamp_ns;
    const auto upper = std::lower_bound(long_stamps.begin(), long_stamps.end(), stamp);
    std::size_t best = static_cast<std::size_t>(upper - long_stamps.begin());
    if (best == long_stamps.size() || (best > 0 && stamp - long_stamps[best - 1] <= long_stamps[best] - stamp)) {
      --best;  // the earlier stamp is nearer, or as near (the first minimum wins, as numpy's argmin)
    }
    const std::int64_t diff = long_stamps[best] > stamp ? long_stamps[best] - stamp : stamp - long_stamps[best];
    if (diff <= max_diff_ns) {
      short_index.push_back(i);
      long_index.push_back(best);
    }
  }
  if (short_index.size() < config.min_pairs) {
    throw EvalError(fmt::format(
        "only {} of {} poses matched by time (max difference {} s, estimate offset {} s); at least {} are needed: "
        "check the stamps' units and clock, or raise --t-max-diff / set --t-offset",
        short_index.size(), shorter.size(), config.max_time_diff_s, config.est_time_offset_s, config.min_pairs));
  }
  return est_is_short ? reduce(ref, est, long_index, short_index) : reduce(ref, est, short_index, long_index);
}

}  // namespace saloam::eval
