// The progress checks behind the watchdog: a loop that stops beating, or pending work that is
// not finished, is a stall; an idle stage (no pending work) is not.

#include <gtest/gtest.h>

#include <vector>

#include "daemon/supervisor/progress_monitor.hpp"

namespace saloam::supervisor {
namespace {

constexpr std::int64_t kMs = 1'000'000;

TEST(ProgressMonitor, IdleStagesAreHealthy) {
  ProgressMonitor monitor(1500 * kMs);
  std::vector<StageProbe> probes = {{"receiver", true, 0, 0, 0}, {"odometry", false, 0, 10, 10}};
  for (std::int64_t t = 0; t <= 10'000; t += 50) {
    probes[0].heartbeat += 1;  // the receiver's read timeouts keep it beating with no packet
    EXPECT_TRUE(monitor.check(t * kMs, probes).empty()) << t;
  }
}

TEST(ProgressMonitor, ALoopThatStopsBeatingIsStalled) {
  ProgressMonitor monitor(1500 * kMs);
  std::vector<StageProbe> probes = {{"decoder", true, 1, 0, 0}};
  EXPECT_TRUE(monitor.check(0, probes).empty());
  EXPECT_TRUE(monitor.check(1500 * kMs, probes).empty());  // exactly the timeout: not yet
  const auto& stalls = monitor.check(1501 * kMs, probes);
  ASSERT_EQ(stalls.size(), 1U);
  EXPECT_EQ(stalls[0].stage, "decoder");
  EXPECT_NE(stalls[0].reason.find("loop stopped"), std::string::npos);
  probes[0].heartbeat = 2;
  EXPECT_TRUE(monitor.check(1600 * kMs, probes).empty()) << "progress again: healthy";
}

TEST(ProgressMonitor, PendingWorkThatIsNotFinishedIsStalled) {
  ProgressMonitor monitor(1000 * kMs);
  std::vector<StageProbe> probes = {{"odometry", false, 0, 5, 5}};
  EXPECT_TRUE(monitor.check(0, probes).empty());
  EXPECT_TRUE(monitor.check(500 * kMs, probes).empty());  // idle until 500 ms
  probes[0].accepted = 6;  // a scan arrives just after and is never finished
  EXPECT_TRUE(monitor.check(520 * kMs, probes).empty());
  EXPECT_TRUE(monitor.check(1500 * kMs, probes).empty());  // the clock starts when work is pending
  const auto& stalls = monitor.check(1501 * kMs, probes);
  ASSERT_EQ(stalls.size(), 1U);
  EXPECT_NE(stalls[0].reason.find("1 items pending"), std::string::npos) << stalls[0].reason;
}

TEST(ProgressMonitor, SlowButSteadyProgressIsHealthy) {
  ProgressMonitor monitor(1000 * kMs);
  std::vector<StageProbe> probes = {{"publisher", true, 0, 0, 0}};
  for (std::int64_t t = 0; t <= 20'000; t += 100) {
    probes[0].heartbeat += 1;
    probes[0].accepted += 2;  // a backlog that grows, while one item in two is finished
    probes[0].finished += 1;
    EXPECT_TRUE(monitor.check(t * kMs, probes).empty()) << t;
  }
}

}  // namespace
}  // namespace saloam::supervisor
