// Replay pacing: the arithmetic with an injected clock (exact), and one wall-clock check
// with bounds that cannot flake (sleep_until never wakes early; the upper bound is loose).

#include <gtest/gtest.h>

#include <chrono>

#include "drivers/source/pacer.hpp"
#include "drivers/source/pcap_source.hpp"
#include "drivers/source/pcap_writer.hpp"
#include "tests/source/source_fixtures.hpp"

namespace saloam::source {
namespace {

using namespace std::chrono_literals;

// Time passes only when someone sleeps.
class FakeClock final : public Clock {
 public:
  std::int64_t now_ns() override { return now_; }
  void sleep_until_ns(std::int64_t wake_ns) override {
    ++sleeps_;
    now_ = std::max(now_, wake_ns);
  }
  void advance(std::int64_t ns) { now_ += ns; }
  int sleeps() const { return sleeps_; }

 private:
  std::int64_t now_ = 1'000'000'000;
  int sleeps_ = 0;
};

TEST(ReplayRate, ParsesTheToolSpelling) {
  EXPECT_EQ(ReplayRate::parse("max")->factor, 0.0);
  EXPECT_EQ(ReplayRate::parse("capture")->factor, 1.0);
  EXPECT_EQ(ReplayRate::parse("2.5")->factor, 2.5);
  EXPECT_EQ(ReplayRate::parse("0.1")->factor, 0.1);
  for (const char* bad : {"", "0", "-1", "fast", "2x", "nan", "inf", "1e999"}) {
    EXPECT_FALSE(ReplayRate::parse(bad).has_value()) << bad;
  }
  EXPECT_EQ(ReplayRate::max().to_string(), "max");
  EXPECT_EQ(ReplayRate::capture().to_string(), "capture");
  EXPECT_EQ(ReplayRate{4.0}.to_string(), "4x");
}

TEST(Pacer, CaptureSpeedReproducesTheCaptureGaps) {
  FakeClock clock;
  Pacer pacer(ReplayRate::capture(), clock);
  const std::int64_t t0 = clock.now_ns();
  const std::int64_t capture0 = 5'000'000'000'000;
  for (std::int64_t offset_ms : {0, 10, 30, 31, 100}) {
    ASSERT_TRUE(pacer.wait(capture0 + offset_ms * 1'000'000, 1s));
    EXPECT_EQ(clock.now_ns() - t0, offset_ms * 1'000'000);
  }
}

TEST(Pacer, FactorScalesTheGapsFromOneTimeBase) {
  FakeClock clock;
  Pacer pacer(ReplayRate{4.0}, clock);
  const std::int64_t t0 = clock.now_ns();
  ASSERT_TRUE(pacer.wait(0, 1s));
  // The consumer was late by 3 ms for the second frame: the schedule does not slip.
  clock.advance(3'000'000);
  ASSERT_TRUE(pacer.wait(8'000'000, 1s));  // due at 2 ms: already past, no sleep
  EXPECT_EQ(clock.now_ns() - t0, 3'000'000);
  ASSERT_TRUE(pacer.wait(40'000'000, 1s));  // due at 10 ms
  EXPECT_EQ(clock.now_ns() - t0, 10'000'000);
}

TEST(Pacer, MaxNeverSleeps) {
  FakeClock clock;
  Pacer pacer(ReplayRate::max(), clock);
  for (std::int64_t i = 0; i < 100; ++i) ASSERT_TRUE(pacer.wait(i * 1'000'000'000, 1ms));
  EXPECT_EQ(clock.sleeps(), 0);
}

TEST(Pacer, TimeoutReturnsBeforeALongGap) {
  FakeClock clock;
  Pacer pacer(ReplayRate::capture(), clock);
  const std::int64_t t0 = clock.now_ns();
  ASSERT_TRUE(pacer.wait(0, 100ms));
  // A 450 ms capture gap: four timeouts of 100 ms, then the frame is due.
  for (int i = 1; i <= 4; ++i) {
    EXPECT_FALSE(pacer.wait(450'000'000, 100ms));
    EXPECT_EQ(clock.now_ns() - t0, i * 100'000'000);
  }
  EXPECT_TRUE(pacer.wait(450'000'000, 100ms));
  EXPECT_EQ(clock.now_ns() - t0, 450'000'000);
}

// Extreme but accepted inputs: a tiny factor makes a 1 s gap 1e21 ns long (beyond int64), and
// an unbounded timeout must not overflow the deadline. Neither may turn "not yet" into "now".
TEST(Pacer, HugeDelaysAndTimeoutsSaturateInsteadOfWrapping) {
  for (const double factor : {1e-12, 1e-300, 5e-324}) {
    FakeClock clock;
    Pacer pacer(ReplayRate{factor}, clock);
    const std::int64_t t0 = clock.now_ns();
    ASSERT_TRUE(pacer.wait(0, 1s));
    EXPECT_GT(pacer.due_ns(1'000'000'000), t0 + 1'000'000'000'000'000'000) << factor;
    EXPECT_FALSE(pacer.wait(1'000'000'000, 10ms)) << factor;
    EXPECT_EQ(clock.now_ns() - t0, 10'000'000) << factor;
  }
  FakeClock clock;
  Pacer pacer(ReplayRate::capture(), clock);
  const std::int64_t t0 = clock.now_ns();
  ASSERT_TRUE(pacer.wait(0, std::chrono::nanoseconds::max()));
  EXPECT_TRUE(pacer.wait(2'000'000'000, std::chrono::nanoseconds::max()));
  EXPECT_EQ(clock.now_ns() - t0, 2'000'000'000);
}

TEST(Pacer, RestartStartsANewTimeBaseAndOldStampsAreDueAtOnce) {
  FakeClock clock;
  Pacer pacer(ReplayRate::capture(), clock);
  ASSERT_TRUE(pacer.wait(1'000'000'000, 1s));
  const std::int64_t before = clock.now_ns();
  EXPECT_TRUE(pacer.wait(999'000'000, 1s)) << "stamped before the base: due now";
  EXPECT_EQ(clock.now_ns(), before);
  pacer.restart();
  EXPECT_TRUE(pacer.wait(0, 1s));
  EXPECT_EQ(clock.now_ns(), before);
  EXPECT_TRUE(pacer.wait(5'000'000, 1s));
  EXPECT_EQ(clock.now_ns(), before + 5'000'000);
}

// ---- through PcapSource ----

std::filesystem::path write_capture(const test::ScratchDir& dir, int packets, std::int64_t gap_ns) {
  const auto path = dir / "paced.pcap";
  PcapWriter writer(path, {.nanosecond_stamps = true});
  for (int i = 0; i < packets; ++i) {
    writer.write_udp(1'600'000'000'000'000'000 + i * gap_ns, {0xC0A801C9, 2368}, {0xFFFFFFFF, 2368},
                     test::numbered_payload(static_cast<std::uint32_t>(i)));
  }
  writer.close();
  return path;
}

TEST(PcapSourcePacing, FollowsTheCaptureClockAndItsMultiples) {
  test::ScratchDir dir;
  const auto path = write_capture(dir, 10, 1'000'000);  // 10 packets, 1 ms apart
  for (double factor : {1.0, 2.0, 0.5}) {
    FakeClock clock;
    velodyne::PacketCounters counters;
    PcapSource source({.path = path, .rate = {factor}}, counters, clock);
    const std::int64_t t0 = clock.now_ns();
    velodyne::RawPacket packet;
    for (int i = 0; i < 10; ++i) {
      ASSERT_EQ(source.read(packet, 100ms), ReadResult::kPacket);
      EXPECT_EQ(clock.now_ns() - t0, static_cast<std::int64_t>(i * 1'000'000 / factor)) << factor << " " << i;
    }
    EXPECT_EQ(source.read(packet, 100ms), ReadResult::kEnd);
  }
}

TEST(PcapSourcePacing, ReportsNoDataDuringALongGapAndLoopsFromANewBase) {
  test::ScratchDir dir;
  const auto path = write_capture(dir, 2, 250'000'000);  // two packets 250 ms apart
  FakeClock clock;
  velodyne::PacketCounters counters;
  PcapSource source({.path = path, .rate = ReplayRate::capture(), .loop = true}, counters, clock);
  velodyne::RawPacket packet;
  const std::int64_t t0 = clock.now_ns();
  ASSERT_EQ(source.read(packet, 100ms), ReadResult::kPacket);
  EXPECT_EQ(source.read(packet, 100ms), ReadResult::kNoData);
  EXPECT_EQ(source.read(packet, 100ms), ReadResult::kNoData);
  ASSERT_EQ(source.read(packet, 100ms), ReadResult::kPacket);
  EXPECT_EQ(clock.now_ns() - t0, 250'000'000);
  // Second pass: its first packet is due at once, the next 250 ms later.
  ASSERT_EQ(source.read(packet, 100ms), ReadResult::kPacket);
  EXPECT_EQ(clock.now_ns() - t0, 250'000'000);
  EXPECT_EQ(packet.index, 1u);
  ASSERT_EQ(source.read(packet, 1s), ReadResult::kPacket);
  EXPECT_EQ(clock.now_ns() - t0, 500'000'000);
}

TEST(PcapSourcePacing, WallClockReplayTakesAtLeastTheCaptureDuration) {
  test::ScratchDir dir;
  const auto path = write_capture(dir, 21, 5'000'000);  // 100 ms of capture
  velodyne::PacketCounters counters;
  PcapSource source({.path = path, .rate = ReplayRate::capture()}, counters);
  velodyne::RawPacket packet;
  const auto start = std::chrono::steady_clock::now();
  int n = 0;
  while (source.read(packet, 100ms) != ReadResult::kEnd) ++n;
  const auto elapsed = std::chrono::steady_clock::now() - start;
  EXPECT_EQ(n, 21);
  EXPECT_GE(elapsed, 100ms);
  EXPECT_LT(elapsed, 10s);
}

}  // namespace
}  // namespace saloam::source
