#include "core/mapping/mapping_output.hpp"

#include <array>
#include <string_view>
#include <utility>

namespace saloam::mapping {

std::string describe_mapping_status(std::uint32_t status) {
  static constexpr std::array<std::pair<std::uint32_t, std::string_view>, 8> kNames{{
      {kMappingFirstScan, "first-scan"},
      {kMappingSkipped, "skipped"},
      {kMappingMapTooSmall, "map-too-small"},
      {kMappingFewCorrespondences, "few-correspondences"},
      {kMappingNoCorrespondences, "no-correspondences"},
      {kMappingSolverFailed, "solver-failed"},
      {kMappingDegenerate, "degenerate"},
      {kMappingNotInserted, "not-inserted"},
  }};
  std::string text;
  for (const auto& [bit, name] : kNames) {
    if ((status & bit) == 0) continue;
    if (!text.empty()) text += '|';
    text += name;
  }
  return text.empty() ? "ok" : text;
}

}  // namespace saloam::mapping
