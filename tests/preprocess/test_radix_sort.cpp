// The radix sort and the packed-field sort against std::sort: random words of every width,
// tuples with signed fields and ties, one and no elements, and the refusal when the fields and
// the index need more than 64 bits.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <random>
#include <tuple>
#include <vector>

#include "core/preprocess/radix_sort.hpp"

namespace saloam::preprocess {
namespace {

TEST(RadixSort, SortsAsStdSortForEveryWidth) {
  std::mt19937_64 rng(3);
  std::vector<std::uint64_t> scratch;
  for (const int bits : {0, 1, 7, 8, 9, 20, 33, 63, 64}) {
    for (const std::size_t n : {0, 1, 2, 1000}) {
      std::vector<std::uint64_t> words(n);
      for (auto& w : words) w = bits == 0 ? 0 : (bits == 64 ? rng() : rng() & ((std::uint64_t{1} << bits) - 1));
      std::vector<std::uint64_t> expected = words;
      std::sort(expected.begin(), expected.end());
      radix_sort(words, scratch, bits);
      EXPECT_EQ(words, expected) << bits << " bits, " << n << " words";
    }
  }
}

TEST(SortByPackedFields, OrdersAsTheTupleAndIndexPairs) {
  std::mt19937 rng(5);
  PackedSortBuffers buffers;
  std::vector<std::uint32_t> sorted;
  for (const std::uint32_t n : {0U, 1U, 5000U}) {
    // Signed cells around a negative offset, few distinct values: many ties, broken by index.
    std::uniform_int_distribution<std::int64_t> cell(-1030, -1000);
    std::vector<std::array<std::int64_t, 3>> cells(n);
    for (auto& c : cells) c = {cell(rng), cell(rng) * 7, cell(rng) % 3};
    const auto fields = [&](std::uint32_t i) {
      return std::array<std::uint64_t, 3>{order_preserving(cells[i][0]), order_preserving(cells[i][1]),
                                          order_preserving(cells[i][2])};
    };
    ASSERT_TRUE(sort_by_packed_fields<3>(n, fields, buffers, sorted));
    std::vector<std::uint32_t> expected(n);
    for (std::uint32_t i = 0; i < n; ++i) expected[i] = i;
    std::sort(expected.begin(), expected.end(), [&](std::uint32_t a, std::uint32_t b) {
      return std::tie(cells[a], a) < std::tie(cells[b], b);
    });
    EXPECT_EQ(sorted, expected) << n << " elements";
  }
}

TEST(SortByPackedFields, RefusesFieldsTooWideForAWord) {
  const std::vector<std::array<std::uint64_t, 2>> values{{0, 0}, {std::uint64_t{1} << 40, 1}, {3, std::uint64_t{1} << 30}};
  PackedSortBuffers buffers;
  std::vector<std::uint32_t> sorted;
  // 41 + 31 bits of span and 2 of index.
  EXPECT_FALSE(sort_by_packed_fields<2>(3, [&](std::uint32_t i) { return values[i]; }, buffers, sorted));
  // 41 + 0 + 2 bits fit.
  EXPECT_TRUE(sort_by_packed_fields<2>(3, [&](std::uint32_t i) { return std::array<std::uint64_t, 2>{values[i][0], 7}; },
                                       buffers, sorted));
  EXPECT_EQ(sorted, (std::vector<std::uint32_t>{0, 2, 1}));
}

}  // namespace
}  // namespace saloam::preprocess
