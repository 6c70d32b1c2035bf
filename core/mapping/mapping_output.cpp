#include "core/mapping/mapping_output.hpp"

#include <array>
#include <string_view>
#include <utility>

#include "core/pose/flag_names.hpp"

namespace saloam::mapping {

std::string describe_mapping_status(std::uint32_t status) {
  static constexpr std::array<FlagName, 8> kNames{{
      {kMappingFirstScan, "first-scan"},
      {kMappingSkipped, "skipped"},
      {kMappingMapTooSmall, "map-too-small"},
      {kMappingFewCorrespondences, "few-correspondences"},
      {kMappingNoCorrespondences, "no-correspondences"},
      {kMappingSolverFailed, "solver-failed"},
      {kMappingDegenerate, "degenerate"},
      {kMappingNotInserted, "not-inserted"},
  }};
  return flag_names(status, kNames);
}

}  // namespace saloam::mapping
