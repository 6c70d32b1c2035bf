// sd_notify without systemd: the test binds its own AF_UNIX datagram socket, starts saloamd
// with NOTIFY_SOCKET, WATCHDOG_USEC and WATCHDOG_PID (the daemon's own pid, through exec), and
// checks READY=1 after the first scan, the WATCHDOG=1 cadence (half the interval), that a
// stalled stage (debug.stall_stage) stops the pings while an idle sensor does not, and
// STOPPING=1 plus an exit within 1 s on SIGTERM.

#include <gtest/gtest.h>
#include <sys/un.h>

#include <atomic>
#include <cstddef>
#include <cstring>
#include <chrono>
#include <mutex>
#include <thread>

#include "tests/daemon/daemon_test_setup.hpp"

namespace saloam::test {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

constexpr long kWatchdogUs = 400'000;  // pings every 200 ms

/// The test's end of NOTIFY_SOCKET (an abstract AF_UNIX address, "@name" for sd_notify): every
/// datagram with its arrival time.
class NotifySocket {
 public:
  explicit NotifySocket(const std::string& name) : name_(name) {
    fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_un address{};
    address.sun_family = AF_UNIX;
    std::memcpy(address.sun_path + 1, name.data(), name.size());  // sun_path[0] = 0: abstract
    const auto length = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + 1 + name.size());
    if (::bind(fd_, reinterpret_cast<sockaddr*>(&address), length) != 0) throw std::runtime_error("bind " + name);
    timeval timeout{0, 50'000};
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof timeout);
    thread_ = std::thread([this] {
      char buffer[4096];
      while (!stop_) {
        const ssize_t n = ::recv(fd_, buffer, sizeof buffer, 0);
        if (n <= 0) continue;
        std::lock_guard lock(mutex_);
        messages_.push_back({Clock::now(), std::string(buffer, static_cast<std::size_t>(n))});
      }
    });
  }
  ~NotifySocket() {
    stop_ = true;
    thread_.join();
    ::close(fd_);
  }
  struct Message {
    Clock::time_point at;
    std::string text;
  };
  std::vector<Message> messages() {
    std::lock_guard lock(mutex_);
    return messages_;
  }
  /// Arrival times of the messages containing `text`.
  std::vector<Clock::time_point> times_of(const std::string& text) {
    std::vector<Clock::time_point> out;
    for (const auto& m : messages()) {
      if (m.text.find(text) != std::string::npos) out.push_back(m.at);
    }
    return out;
  }
  bool wait_for(const std::string& text, std::chrono::milliseconds limit) {
    const auto deadline = Clock::now() + limit;
    while (Clock::now() < deadline) {
      if (!times_of(text).empty()) return true;
      std::this_thread::sleep_for(10ms);
    }
    return false;
  }
  std::string address() const { return "@" + name_; }

 private:
  std::string name_;
  int fd_ = -1;
  std::atomic<bool> stop_{false};
  std::mutex mutex_;
  std::vector<Message> messages_;
  std::thread thread_;
};

double ms_between(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

class SaloamdNotify : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    capture_ = test_folder("notify-capture") / "capture.pcap";
    write_synthetic_capture(capture_, nominal_calibration(), 100.0);  // 10 s at capture rate
  }

  // saloamd through `sh -c 'exec'`, so that WATCHDOG_PID can be the daemon's own pid ($$).
  std::unique_ptr<Process> start(const std::filesystem::path& folder, const std::string& extra_config,
                                 const std::vector<std::string>& args, const std::string& watchdog_pid = "$$") {
    const DaemonPorts ports;
    const auto config = write_test_config(folder, ports, extra_config);
    std::string command = "WATCHDOG_PID=" + watchdog_pid + " exec " + bin_file("saloamd").string() + " --config " +
                          config.string();
    for (const auto& a : args) command += " " + a;
    return std::make_unique<Process>("/bin/sh", std::vector<std::string>{"-c", command}, folder, "saloamd",
                                     std::map<std::string, std::string>{{"NOTIFY_SOCKET", socket_->address()},
                                                                        {"WATCHDOG_USEC", std::to_string(kWatchdogUs)}});
  }
  void SetUp() override {
    folder_ = test_folder(std::string("notify-") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    static int runs = 0;
    socket_ = std::make_unique<NotifySocket>("saloam-test-notify-" + std::to_string(::getpid()) + "-" +
                                             std::to_string(runs++));
  }
  // SIGTERM: STOPPING=1, exit status 0 within a second.
  void expect_clean_stop(Process& daemon) {
    const auto begin = Clock::now();
    daemon.signal(SIGTERM);
    EXPECT_EQ(daemon.wait(5s), 0) << daemon.err();
    EXPECT_LT(ms_between(begin, Clock::now()), 1000.0) << "SIGTERM to exit";
    const auto stopping = socket_->times_of("STOPPING=1");
    ASSERT_EQ(stopping.size(), 1U) << daemon.err();
    EXPECT_GE(ms_between(begin, stopping[0]), 0.0);
  }

  static inline std::filesystem::path capture_;
  std::filesystem::path folder_;
  std::unique_ptr<NotifySocket> socket_;
};

TEST_F(SaloamdNotify, ReadyAfterTheFirstScanThenWatchdogAtHalfTheIntervalThenStopping) {
  const auto started = Clock::now();
  auto daemon = start(folder_, "", {"--pcap", capture_.string(), "--rate", "capture"});
  ASSERT_TRUE(socket_->wait_for("READY=1", 20s)) << daemon->err();
  std::this_thread::sleep_for(2500ms);
  expect_clean_stop(*daemon);

  const auto log = daemon->err();
  const auto ready = socket_->times_of("READY=1");
  ASSERT_EQ(ready.size(), 1U);
  EXPECT_NE(log.find("first scan decoded"), std::string::npos) << log;
  // The first scan is complete 150 ms into the capture (the half turn before the cut is dropped).
  EXPECT_GT(ms_between(started, ready[0]), 140.0);
  const auto pings = socket_->times_of("WATCHDOG=1");
  ASSERT_GE(pings.size(), 10U) << log;
  for (std::size_t i = 1; i < pings.size(); ++i) {
    const double gap = ms_between(pings[i - 1], pings[i]);
    EXPECT_GE(gap, 195.0) << "ping " << i;
    EXPECT_LE(gap, 450.0) << "ping " << i;  // 200 ms plus a tick, with room for a loaded machine
  }
  EXPECT_FALSE(socket_->times_of("STATUS=").empty());
  EXPECT_NE(log.find("systemd watchdog: 400 ms, pinged every 200 ms"), std::string::npos) << log;
}

TEST_F(SaloamdNotify, AnIdleSensorIsNotAStall) {
  // Live input and nothing arrives: not ready (no scan), but every stage is healthy.
  auto daemon = start(folder_, "supervisor:\n  stall_timeout_ms: 500\n", {});
  std::this_thread::sleep_for(2000ms);
  expect_clean_stop(*daemon);
  EXPECT_TRUE(socket_->times_of("READY=1").empty());
  EXPECT_GE(socket_->times_of("WATCHDOG=1").size(), 7U) << daemon->err();
  EXPECT_EQ(daemon->err().find("stalled"), std::string::npos) << daemon->err();
}

TEST_F(SaloamdNotify, AnotherProcessesWatchdogIsNotOurs) {
  auto daemon = start(folder_, "", {"--pcap", capture_.string()}, "1");  // WATCHDOG_PID of init
  ASSERT_TRUE(socket_->wait_for("READY=1", 20s)) << daemon->err();
  std::this_thread::sleep_for(600ms);
  expect_clean_stop(*daemon);
  EXPECT_TRUE(socket_->times_of("WATCHDOG=1").empty());
}

class SaloamdStall : public SaloamdNotify, public ::testing::WithParamInterface<std::string> {};

TEST_P(SaloamdStall, AStalledStageStopsThePings) {
  const std::string stage = GetParam();
  const auto started = Clock::now();
  auto daemon = start(folder_,
                      "supervisor:\n  stall_timeout_ms: 500\ndebug:\n  stall_stage: " + stage +
                          "\n  stall_after_s: 1.2\n",
                      {"--pcap", capture_.string(), "--rate", "capture"});
  ASSERT_TRUE(daemon->wait_for_stderr("stage " + stage + " stalled", 20s)) << daemon->err();
  std::this_thread::sleep_for(1000ms);  // no ping may come now
  expect_clean_stop(*daemon);
  const auto log = daemon->err();
  EXPECT_NE(log.find("stalling the " + stage + " stage now"), std::string::npos) << log;
  const auto pings = socket_->times_of("WATCHDOG=1");
  ASSERT_GE(pings.size(), 3U) << "pings before the stall\n" << log;
  // Pings stop within stall_timeout (+ a ping period and a tick) of the stall, and never resume.
  const double last_ms = ms_between(started, pings.back());
  EXPECT_LT(last_ms, 1200.0 + 500.0 + 200.0 + 300.0) << log;
  EXPECT_GT(last_ms, 1000.0) << "pings went on until the stall";
}

INSTANTIATE_TEST_SUITE_P(Stages, SaloamdStall, ::testing::Values("receiver", "decoder", "labels", "publisher"));

}  // namespace
}  // namespace saloam::test
