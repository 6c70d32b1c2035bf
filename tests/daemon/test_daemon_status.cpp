// The status pieces: latency percentiles against a sorted reference, sensor presence (lost after
// the timeout, back with the next packet), the report's rates over its window and its changes.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "daemon/status/latency_histogram.hpp"
#include "daemon/status/sensor_presence.hpp"
#include "daemon/status/status_tracker.hpp"

namespace saloam::status {
namespace {

constexpr std::int64_t kMs = 1'000'000;

TEST(LatencyHistogram, BucketsCoverEveryValueWithinThreePercent) {
  for (std::uint64_t us : {0ULL, 1ULL, 31ULL, 32ULL, 33ULL, 63ULL, 64ULL, 1000ULL, 12345ULL, 999999ULL, 1ULL << 36}) {
    const std::size_t b = LatencyHistogram::bucket_of(us);
    const std::uint64_t upper = LatencyHistogram::upper_edge_us(b);
    EXPECT_GT(upper, us) << us;
    EXPECT_LE(static_cast<double>(upper - us), std::max(1.0, us / 32.0) + 1e-9) << us;
    if (b > 0) {
      EXPECT_LE(LatencyHistogram::upper_edge_us(b - 1), us) << us;  // the bucket below ends at or below
    }
  }
  EXPECT_EQ(LatencyHistogram::bucket_of(~std::uint64_t{0}), kLatencyBuckets - 1);
}

TEST(LatencyHistogram, QuantilesMatchASortedReference) {
  std::mt19937_64 rng(7);
  std::lognormal_distribution<double> latency_ms(1.5, 0.6);  // libstdc++: fine for a test
  LatencyHistogram h;
  std::vector<double> us;
  for (int i = 0; i < 20000; ++i) {
    const double v = latency_ms(rng) * 1000.0;
    us.push_back(std::floor(v));
    h.record_ns(static_cast<std::int64_t>(v * 1000.0));
  }
  std::sort(us.begin(), us.end());
  LatencySnapshot s;
  h.snapshot(s);
  EXPECT_EQ(s.total(), 20000U);
  for (const double q : {0.5, 0.9, 0.99}) {
    const double exact = us[static_cast<std::size_t>(std::ceil(q * 20000.0)) - 1];
    const double reported = s.quantile_us(q);
    EXPECT_GE(reported, exact) << q;              // never optimistic
    EXPECT_LE(reported, exact * 1.032 + 1.0) << q;  // within one bucket
  }
}

TEST(LatencyHistogram, PeriodsAreDifferencesOfSnapshots) {
  LatencyHistogram h;
  for (int i = 0; i < 100; ++i) h.record_ns(100 * kMs);
  LatencySnapshot before;
  h.snapshot(before);
  for (int i = 0; i < 10; ++i) h.record_ns(2 * kMs);
  LatencySnapshot after;
  h.snapshot(after);
  const LatencySnapshot period = after.since(before);
  EXPECT_EQ(period.total(), 10U);
  EXPECT_NEAR(period.quantile_us(0.99), 2000.0, 2000.0 / 32 + 1);
  EXPECT_EQ(LatencySnapshot{}.quantile_us(0.5), 0.0);
  h.record_ns(-5);  // a clock step: counted as 0
  h.snapshot(after);
  EXPECT_EQ(after.counts[0], 1U);
}

TEST(SensorPresence, LostAfterTheTimeoutBackWithTheNextPacket) {
  SensorPresence p(200 * kMs);
  EXPECT_EQ(p.observe(0, 0), PresenceChange::kNone);  // never seen: absent, not "lost"
  EXPECT_FALSE(p.present());
  EXPECT_EQ(p.observe(1 * kMs, 5), PresenceChange::kBack);
  EXPECT_TRUE(p.present());
  EXPECT_EQ(p.observe(150 * kMs, 900), PresenceChange::kNone);
  EXPECT_EQ(p.observe(350 * kMs, 900), PresenceChange::kNone);  // exactly 200 ms: still present
  EXPECT_EQ(p.observe(351 * kMs, 900), PresenceChange::kLost);
  EXPECT_EQ(p.observe(900 * kMs, 900), PresenceChange::kNone);
  EXPECT_FALSE(p.present());
  EXPECT_EQ(p.observe(901 * kMs, 901), PresenceChange::kBack);
  EXPECT_EQ(p.losses(), 1U);
}

StatusSample sample_at(std::int64_t t_ms, std::uint64_t packets, std::uint64_t scans) {
  StatusSample s;
  s.monotonic_ns = t_ms * kMs;
  s.packets_total = packets;
  s.scans_total = scans;
  s.sensor_present = true;
  return s;
}

TEST(StatusTracker, RatesOverTheWindowNotOverAFewMilliseconds) {
  StatusTracker tracker(1000 * kMs);
  (void)tracker.report(sample_at(0, 0, 0), true);
  auto r = tracker.report(sample_at(1000, 3472, 10), true);
  EXPECT_FLOAT_EQ(r.packets_per_s, 3472.0F);
  EXPECT_FLOAT_EQ(r.scans_per_s, 10.0F);
  // A report on change 20 ms later uses the window from the report before (1.02 s).
  r = tracker.report(sample_at(1020, 3542, 10), false);
  EXPECT_NEAR(r.packets_per_s, 3542.0 / 1.02, 0.5);
  EXPECT_NEAR(r.scans_per_s, 10.0 / 1.02, 1e-3);
  r = tracker.report(sample_at(2000, 6944, 20), true);  // the regular window again
  EXPECT_FLOAT_EQ(r.packets_per_s, 3472.0F);
}

TEST(StatusTracker, ChangesWorthAnImmediateReport) {
  StatusTracker tracker(1000 * kMs);
  StatusSample s = sample_at(0, 0, 0);
  EXPECT_TRUE(tracker.changed(s));  // nothing reported yet
  (void)tracker.report(s, true);
  EXPECT_FALSE(tracker.changed(sample_at(10, 100, 1)));  // counters move: not a change
  StatusSample lost = s;
  lost.sensor_present = false;
  EXPECT_TRUE(tracker.changed(lost));
  StatusSample degenerate = s;
  degenerate.degenerate_axes = 0x04;
  EXPECT_TRUE(tracker.changed(degenerate));
  StatusSample dropping = s;
  dropping.drops[2] = 1;
  EXPECT_TRUE(tracker.changed(dropping));  // a stage starts dropping
  (void)tracker.report(dropping, false);
  dropping.drops[2] = 5;
  EXPECT_FALSE(tracker.changed(dropping));  // and keeps dropping: the periodic report says so
}

TEST(StatusTracker, LatencyIsNotANumberWhenNoPoseWasMeasured) {
  StatusTracker tracker(1000 * kMs);
  const auto first = tracker.report(sample_at(0, 0, 0), true);
  EXPECT_TRUE(std::isnan(first.latency_p99_ms));  // no window yet
  auto r = tracker.report(sample_at(1000, 3472, 10), true);  // a window without poses
  EXPECT_TRUE(std::isnan(r.latency_p50_ms));
  EXPECT_TRUE(std::isnan(r.latency_p99_ms));
  EXPECT_NE(describe(r).find("latency p50 n/a p99 n/a"), std::string::npos) << describe(r);
  StatusSample measured = sample_at(2000, 6944, 20);
  LatencyHistogram histogram;
  histogram.record_ns(20'000'000);
  histogram.snapshot(measured.latency);
  r = tracker.report(measured, true);
  EXPECT_NEAR(r.latency_p99_ms, 20.0F, 20.0F / 32.0F);  // the bucket's upper edge
  EXPECT_NE(describe(r).find("p99 20."), std::string::npos) << describe(r);
}

TEST(StatusTracker, DescribesTheReport) {
  StatusTracker tracker(1000 * kMs);
  StatusSample s = sample_at(0, 0, 0);
  s.drops[1] = 3;
  const auto text = describe(tracker.report(s, true));
  EXPECT_NE(text.find("sensor present"), std::string::npos) << text;
  EXPECT_NE(text.find("drops: ring 3"), std::string::npos) << text;
}

}  // namespace
}  // namespace saloam::status
