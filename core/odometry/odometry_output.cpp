#include "core/odometry/odometry_output.hpp"

#include <array>
#include <utility>

#include "core/pose/flag_names.hpp"

namespace saloam::odometry {

std::string describe_status(std::uint32_t status) {
  static constexpr std::array<FlagName, 10> kNames{{
      {kOdometryFirstScan, "first-scan"},
      {kOdometryEmptyScan, "empty-scan"},
      {kOdometryLabelMismatch, "label-mismatch"},
      {kOdometryTooFewFeatures, "too-few-features"},
      {kOdometryFewCorrespondences, "few-correspondences"},
      {kOdometryNoCorrespondences, "no-correspondences"},
      {kOdometryDegenerate, "degenerate"},
      {kOdometryHeld, "held"},
      {kOdometrySolverFailed, "solver-failed"},
      {kOdometryPredicted, "predicted"},
  }};
  return flag_names(status, kNames);
}

void OdometryCounters::add(std::uint32_t status) {
  ++scans;
  held += (status & kOdometryHeld) != 0;
  empty += (status & kOdometryEmptyScan) != 0;
  label_mismatch += (status & kOdometryLabelMismatch) != 0;
  too_few_features += (status & kOdometryTooFewFeatures) != 0;
  few_correspondences += (status & kOdometryFewCorrespondences) != 0;
  predicted += (status & kOdometryPredicted) != 0;
  degenerate += (status & kOdometryDegenerate) != 0;
}

}  // namespace saloam::odometry
