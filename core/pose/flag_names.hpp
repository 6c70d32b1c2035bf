#pragma once
// Status words as text for logs and summaries: the names of the set bits joined by '|', or "ok".
// One helper for every stage's status flags (odometry, mapping), so that they read alike.

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <utility>

namespace saloam {

using FlagName = std::pair<std::uint32_t, std::string_view>;

inline std::string flag_names(std::uint32_t status, std::span<const FlagName> names) {
  std::string text;
  for (const auto& [bit, name] : names) {
    if ((status & bit) == 0) continue;
    if (!text.empty()) text += '|';
    text += name;
  }
  return text.empty() ? "ok" : text;
}

}  // namespace saloam
