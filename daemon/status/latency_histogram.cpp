#include "daemon/status/latency_histogram.hpp"

#include <bit>
#include <cmath>

namespace saloam::status {
namespace {
constexpr unsigned kSubBits = 5;  // 32 buckets per power of two
constexpr std::uint64_t kSub = 1u << kSubBits;
}  // namespace

std::size_t LatencyHistogram::bucket_of(std::uint64_t us) {
  if (us < kSub) return static_cast<std::size_t>(us);
  const unsigned msb = static_cast<unsigned>(std::bit_width(us)) - 1;  // >= kSubBits
  const std::size_t bucket = kSub + (msb - kSubBits) * kSub + ((us >> (msb - kSubBits)) & (kSub - 1));
  return bucket < kLatencyBuckets ? bucket : kLatencyBuckets - 1;
}

std::uint64_t LatencyHistogram::upper_edge_us(std::size_t bucket) {
  if (bucket < kSub) return bucket + 1;
  const std::size_t octave = (bucket - kSub) / kSub;  // msb - kSubBits
  const std::uint64_t sub = (bucket - kSub) % kSub;
  return ((kSub + sub + 1) << octave);
}

void LatencyHistogram::record_ns(std::int64_t latency_ns) {
  const std::uint64_t us = latency_ns > 0 ? static_cast<std::uint64_t>(latency_ns) / 1000 : 0;
  auto& counter = counts_[bucket_of(us)];
  counter.store(counter.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);  // one writer
}

void LatencyHistogram::snapshot(LatencySnapshot& out) const {
  for (std::size_t i = 0; i < kLatencyBuckets; ++i) out.counts[i] = counts_[i].load(std::memory_order_relaxed);
}

std::uint64_t LatencySnapshot::total() const {
  std::uint64_t n = 0;
  for (const auto c : counts) n += c;
  return n;
}

double LatencySnapshot::quantile_us(double q) const {
  const std::uint64_t n = total();
  if (n == 0) return 0.0;
  // The smallest bucket whose cumulative count reaches ceil(q * n).
  const auto rank = static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(n)));
  std::uint64_t seen = 0;
  for (std::size_t i = 0; i < kLatencyBuckets; ++i) {
    seen += counts[i];
    if (seen >= rank && counts[i] > 0) return static_cast<double>(LatencyHistogram::upper_edge_us(i));
  }
  return static_cast<double>(LatencyHistogram::upper_edge_us(kLatencyBuckets - 1));
}

LatencySnapshot LatencySnapshot::since(const LatencySnapshot& earlier) const {
  LatencySnapshot d;
  for (std::size_t i = 0; i < kLatencyBuckets; ++i) d.counts[i] = counts[i] - earlier.counts[i];
  return d;
}

}  // namespace saloam::status
