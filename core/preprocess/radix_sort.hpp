#pragma once
// Sorting 64-bit words whose set bits lie below a known bit: filter 1's movable clustering and
// the voxel filters sort one word per point or run, a key with its index in the low bits, so
// that the words are unique and their order is the one std::sort gives the (key, index) pairs.

#include <cstdint>
#include <vector>

namespace saloam::preprocess {

/// Sorts `words`, whose set bits are all below bit `bits` (0..64), ascending, as std::sort
/// would: a least significant digit radix sort, a byte a pass, with every pass's counts from
/// one read and the passes whose byte all words share skipped. `scratch` is the other buffer of
/// each pass (its contents are lost).
void radix_sort(std::vector<std::uint64_t>& words, std::vector<std::uint64_t>& scratch, int bits);

}  // namespace saloam::preprocess
