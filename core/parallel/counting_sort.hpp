#pragma once
// A stable counting sort in two halves on a helper: the ground segmenter's points into their
// bins, the feature extractor's points into their rings. Each half counts its elements per
// bucket, then places them; a bucket holds the lower half's elements, then the upper half's,
// each in their order: what one thread gives.

#include <array>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "core/parallel/helper_thread.hpp"

namespace saloam::parallel {

/// Sorts the elements [0, n) into `buckets` buckets. count(begin, end, counts) adds one to
/// counts[b] for each element of [begin, end) in bucket b (it may leave some out);
/// place(begin, end, cursors) puts each such element at cursors[b]++, in the same order. On
/// return begin_of[b] is the first slot of bucket b and begin_of[buckets] the total. `cursors`:
/// the two halves' buffers, kept by the caller from one sort to the next.
template <typename Count, typename Place>
void counting_sort_in_halves(HelperThread* helper, std::size_t n, std::size_t buckets,
                             std::array<std::vector<std::uint32_t>, 2>& cursors, std::vector<std::uint32_t>& begin_of,
                             Count&& count, Place&& place) {
  const std::size_t mid = n / 2;
  for (std::vector<std::uint32_t>& c : cursors) c.assign(buckets, 0);
  fork_join(helper, [&] { count(std::size_t{0}, mid, cursors[0]); }, [&] { count(mid, n, cursors[1]); });
  begin_of.resize(buckets + 1);
  std::uint32_t slot = 0;
  for (std::size_t b = 0; b < buckets; ++b) {
    begin_of[b] = slot;
    for (std::vector<std::uint32_t>& c : cursors) slot += std::exchange(c[b], slot);
  }
  begin_of[buckets] = slot;
  fork_join(helper, [&] { place(std::size_t{0}, mid, cursors[0]); }, [&] { place(mid, n, cursors[1]); });
}

}  // namespace saloam::parallel
