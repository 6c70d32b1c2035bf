#include "core/preprocess/radix_sort.hpp"

#include <algorithm>
#include <array>
#include <cstddef>
#include <utility>

namespace saloam::preprocess {

void radix_sort(std::vector<std::uint64_t>& words, std::vector<std::uint64_t>& scratch, int bits) {
  constexpr int kDigitBits = 8;
  constexpr std::size_t kDigits = std::size_t{1} << kDigitBits;
  const int passes = (bits + kDigitBits - 1) / kDigitBits;
  std::array<std::array<std::uint32_t, kDigits>, 64 / kDigitBits> counts{};
  for (const std::uint64_t w : words) {
    for (int p = 0; p < passes; ++p) ++counts[static_cast<std::size_t>(p)][(w >> (p * kDigitBits)) & (kDigits - 1)];
  }
  scratch.resize(words.size());
  for (int p = 0; p < passes; ++p) {
    std::array<std::uint32_t, kDigits>& slot = counts[static_cast<std::size_t>(p)];
    if (std::find(slot.begin(), slot.end(), static_cast<std::uint32_t>(words.size())) != slot.end()) continue;
    std::uint32_t sum = 0;
    for (std::uint32_t& c : slot) sum += std::exchange(c, sum);
    for (const std::uint64_t w : words) scratch[slot[(w >> (p * kDigitBits)) & (kDigits - 1)]++] = w;
    words.swap(scratch);
  }
}

}  // namespace saloam::preprocess
