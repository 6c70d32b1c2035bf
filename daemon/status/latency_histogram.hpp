#pragma once
// A lock-free latency histogram: one writer thread records, any thread takes snapshots, and
// percentiles come from the difference of two snapshots (the last reporting period).
//
// Buckets are log-linear in microseconds: 1 us wide below 32 us, then 32 buckets per power of
// two, so a bucket spans at most 1/32 (3 %) of its value; 1056 buckets reach 2^37 us (38 h).
// A percentile is reported as the upper edge of its bucket (never optimistic).

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>

namespace saloam::status {

inline constexpr std::size_t kLatencyBuckets = 1056;

struct LatencySnapshot {
  std::array<std::uint64_t, kLatencyBuckets> counts{};
  std::uint64_t total() const;
  /// Upper edge of the bucket holding the q-quantile (0 < q <= 1), microseconds; 0 if empty.
  double quantile_us(double q) const;
  /// this - earlier, bucket by bucket.
  LatencySnapshot since(const LatencySnapshot& earlier) const;
};

class LatencyHistogram {
 public:
  /// Writer thread only; negative latencies (clock steps) count as 0.
  void record_ns(std::int64_t latency_ns);
  /// Any thread.
  void snapshot(LatencySnapshot& out) const;

  static std::size_t bucket_of(std::uint64_t us);
  static std::uint64_t upper_edge_us(std::size_t bucket);

 private:
  std::array<std::atomic<std::uint64_t>, kLatencyBuckets> counts_{};
};

}  // namespace saloam::status
