// Hot threads' events: a full queue refuses (counted) rather than waits; the drain formats and
// rate-limits them. The async logger drops its oldest message rather than block the caller.

#include <gtest/gtest.h>

#include <chrono>
#include <mutex>
#include <thread>

#include <spdlog/async.h>
#include <spdlog/sinks/base_sink.h>
#include <spdlog/spdlog.h>

#include "daemon/logging/event_drain.hpp"
#include "daemon/logging/event_queue.hpp"
#include "daemon/logging/rate_limiter.hpp"

namespace saloam::logging {
namespace {

constexpr std::int64_t kSecond = 1'000'000'000;

// Collects messages; optionally slow, to fill the async queue.
class CollectingSink : public spdlog::sinks::base_sink<std::mutex> {
 public:
  explicit CollectingSink(std::chrono::milliseconds delay = {}) : delay_(delay) {}
  std::vector<std::string> messages;

 protected:
  void sink_it_(const spdlog::details::log_msg& msg) override {
    if (delay_.count() > 0) std::this_thread::sleep_for(delay_);
    messages.emplace_back(msg.payload.data(), msg.payload.size());
  }
  void flush_() override {}

 private:
  std::chrono::milliseconds delay_;
};

TEST(EventQueue, AFullQueueRefusesAndCounts) {
  EventQueue queue(4, "decoder");
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(queue.push(EventCode::kFirstScan, i));
  EXPECT_FALSE(queue.push(EventCode::kFirstScan, 99));
  EXPECT_EQ(queue.dropped(), 1U);
  Event e;
  ASSERT_TRUE(queue.pop(e));
  EXPECT_EQ(e.a, 0);  // the oldest stays: drop-newest
  EXPECT_GT(e.stamp_ns, 0);
}

TEST(EventQueue, TextIsTruncatedNotOverrun) {
  EventQueue queue(2, "labeller");
  const std::string long_text(500, 'x');
  queue.push(EventCode::kLabelError, 3, 0, long_text);
  Event e;
  ASSERT_TRUE(queue.pop(e));
  EXPECT_EQ(e.text_view().size(), e.text.size() - 1);
}

TEST(RateLimiter, FirstThenOncePerIntervalWithTheCount) {
  RateLimiter limiter(10 * kSecond);
  EXPECT_EQ(limiter.admit("can", 0), std::optional<std::uint64_t>(0));
  EXPECT_FALSE(limiter.admit("can", 1 * kSecond));
  EXPECT_FALSE(limiter.admit("can", 9 * kSecond));
  EXPECT_EQ(limiter.admit("udp", 9 * kSecond), std::optional<std::uint64_t>(0));  // another key
  EXPECT_EQ(limiter.admit("can", 10 * kSecond), std::optional<std::uint64_t>(2));
  EXPECT_EQ(suppressed_suffix(2), " (2 more like it since the last report)");
  EXPECT_EQ(suppressed_suffix(0), "");
}

TEST(EventDrain, FormatsEventsAndRateLimitsWarnings) {
  auto sink = std::make_shared<CollectingSink>();
  auto logger = std::make_shared<spdlog::logger>("test", sink);
  spdlog::set_default_logger(logger);
  EventQueue queue(64, "decoder");
  EventDrain drain(10 * kSecond);
  drain.add(queue);
  queue.push(EventCode::kFirstScan, 0, 131072);
  for (int i = 0; i < 5; ++i) queue.push(EventCode::kTimeJump, i + 1);
  EXPECT_EQ(drain.drain(0), 6U);
  ASSERT_EQ(sink->messages.size(), 2U);
  EXPECT_EQ(sink->messages[0], "decoder: first scan decoded (scan 0, 131072 points)");
  EXPECT_NE(sink->messages[1].find("device time jumped (1 jumps so far)"), std::string::npos);
  queue.push(EventCode::kTimeJump, 7);
  drain.drain(11 * kSecond);
  ASSERT_EQ(sink->messages.size(), 3U);
  EXPECT_NE(sink->messages[2].find("(4 more like it"), std::string::npos) << sink->messages[2];
  // Lost events are reported once.
  EventQueue tiny(1, "publisher");
  drain.add(tiny);
  tiny.push(EventCode::kSourceEnded, 1);
  tiny.push(EventCode::kSourceEnded, 2);
  drain.drain(12 * kSecond);
  EXPECT_NE(sink->messages.back().find("1 events were lost"), std::string::npos) << sink->messages.back();
  spdlog::set_default_logger(std::make_shared<spdlog::logger>("null"));
}

TEST(AsyncLogger, OverrunOldestNeverBlocksTheCaller) {
  auto sink = std::make_shared<CollectingSink>(std::chrono::milliseconds(20));  // 50 messages/s at most
  auto pool = std::make_shared<spdlog::details::thread_pool>(8, 1);
  auto logger = std::make_shared<spdlog::async_logger>("async", sink, pool, spdlog::async_overflow_policy::overrun_oldest);
  const auto begin = std::chrono::steady_clock::now();
  for (int i = 0; i < 2000; ++i) logger->info("message {}", i);
  const auto elapsed = std::chrono::steady_clock::now() - begin;
  // Blocking would take 2000 x 20 ms = 40 s; dropping takes milliseconds.
  EXPECT_LT(std::chrono::duration<double>(elapsed).count(), 2.0);
  EXPECT_GT(pool->overrun_counter(), 1900U);
}

}  // namespace
}  // namespace saloam::logging
