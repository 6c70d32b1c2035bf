#pragma once
// Sorting by small integer keys with a radix sort: filter 1's movable clustering sorts its
// points by voxel, the voxel filters their runs by voxel key. Each packs a point's (or run's)
// key fields, as offsets from their minima and as tightly as their spans allow, into one 64-bit
// word with its index in the low bits: the words are then unique, and sorting them gives the
// order std::sort gives the (key, index) pairs, without its mispredicted comparisons.

#include <algorithm>
#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace saloam::preprocess {

/// Sorts `words`, whose set bits are all below bit `bits` (0..64), ascending, as std::sort
/// would: a least significant digit radix sort, a byte a pass, with every pass's counts from
/// one read and the passes whose byte all words share skipped. `scratch` is the other buffer of
/// each pass (its contents are lost).
void radix_sort(std::vector<std::uint64_t>& words, std::vector<std::uint64_t>& scratch, int bits);

/// The radix sort's buffers, kept by a caller from one sort to the next.
struct PackedSortBuffers {
  std::vector<std::uint64_t> words;
  std::vector<std::uint64_t> scratch;
};

/// Writes to `sorted` the indices 0 .. n - 1 in the order of (fields(i), i), where fields(i)
/// returns a std::array of N unsigned fields, most significant first (a signed field enters
/// with its sign bit flipped: order_preserving()). False, with `sorted` unspecified, when the
/// fields' spans and the index take more than 64 bits: the caller then sorts another way.
template <std::size_t N, typename Fields>
bool sort_by_packed_fields(std::uint32_t n, const Fields& fields, PackedSortBuffers& buffers,
                           std::vector<std::uint32_t>& sorted) {
  sorted.resize(n);
  if (n <= 1) {  // sorted; and below, with an index bit, no field can take all 64 bits (no shift by 64)
    if (n == 1) sorted[0] = 0;
    return true;
  }
  std::array<std::uint64_t, N> low = fields(0), high = low;
  for (std::uint32_t i = 1; i < n; ++i) {
    const std::array<std::uint64_t, N> f = fields(i);
    for (std::size_t a = 0; a < N; ++a) {
      low[a] = std::min(low[a], f[a]);
      high[a] = std::max(high[a], f[a]);
    }
  }
  const int index_bits = std::bit_width(std::uint64_t{n - 1});
  std::array<int, N> bits{};
  int total_bits = index_bits;
  for (std::size_t a = 0; a < N; ++a) {
    bits[a] = std::bit_width(high[a] - low[a]);
    total_bits += bits[a];
  }
  if (total_bits > 64) return false;
  std::vector<std::uint64_t>& words = buffers.words;
  words.resize(n);
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::array<std::uint64_t, N> f = fields(i);
    std::uint64_t w = 0;
    for (std::size_t a = 0; a < N; ++a) w = (w << bits[a]) | (f[a] - low[a]);
    words[i] = (w << index_bits) | i;
  }
  radix_sort(words, buffers.scratch, total_bits);
  const std::uint64_t index_mask = (std::uint64_t{1} << index_bits) - 1;
  for (std::uint32_t k = 0; k < n; ++k) sorted[k] = static_cast<std::uint32_t>(words[k] & index_mask);
  return true;
}

/// A signed value as an unsigned one of the same order.
constexpr std::uint64_t order_preserving(std::int64_t v) {
  return static_cast<std::uint64_t>(v) ^ (std::uint64_t{1} << 63);
}

}  // namespace saloam::preprocess
