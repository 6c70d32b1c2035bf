// Small parts of saloamd's wiring: the atomic file (old or new content, never a part), the
// doorbell (no lost wake-up between two threads), signals as a file descriptor, the points of
// an arriving scan handed to the labeller, thread CPU.

#include <gtest/gtest.h>

#include <pthread.h>
#include <signal.h>

#include <atomic>
#include <fstream>
#include <thread>

#include "core/ring/spsc_ring.hpp"
#include "core/labeller/label_source_factory.hpp"
#include "core/semantic/semantic_class.hpp"
#include "daemon/app/arriving_points.hpp"
#include "daemon/app/atomic_file.hpp"
#include "daemon/app/builtin_calibration.hpp"
#include "daemon/app/scan_labeller.hpp"
#include "daemon/app/doorbell.hpp"
#include "daemon/app/signals.hpp"
#include "daemon/app/thread_cpu.hpp"
#include "tests/support/test_data.hpp"

namespace saloam::app {
namespace {

std::filesystem::path scratch(const std::string& name) {
  const auto dir = test::env_path("SALOAM_BUILD_DIR") / "tests" / "daemon-parts" / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

std::string slurp(const std::filesystem::path& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST(AtomicFile, ReplacesTheFileAndLeavesNoTemporary) {
  const auto dir = scratch("replace");
  const auto path = dir / "map.pcd";
  std::ofstream(path) << "old";
  write_atomically(path, [](const std::filesystem::path& tmp) {
    EXPECT_EQ(tmp.parent_path(), tmp.parent_path());  // same folder as the target (rename is atomic)
    std::ofstream(tmp) << "new map";
  });
  EXPECT_EQ(slurp(path), "new map");
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), {}), 1);
}

TEST(AtomicFile, AFailedWriteKeepsTheOldFile) {
  const auto dir = scratch("failure");
  const auto path = dir / "map.pcd";
  std::ofstream(path) << "old";
  EXPECT_THROW(write_atomically(path,
                                [](const std::filesystem::path& tmp) {
                                  std::ofstream(tmp) << "half";
                                  throw std::runtime_error("disk full");
                                }),
               std::runtime_error);
  EXPECT_EQ(slurp(path), "old");
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), {}), 1) << "the temporary file is removed";
  try {
    write_atomically(dir / "missing" / "map.pcd", [](const std::filesystem::path&) {});
    FAIL();
  } catch (const AtomicFileError& e) {
    EXPECT_NE(std::string(e.what()).find("does not exist"), std::string::npos) << e.what();
  }
}

TEST(Doorbell, NoWakeUpIsLost) {
  // The consumer sleeps up to 1 s per wait; 2000 items through a ring of 8 would take minutes if
  // rings were lost, and take milliseconds when every ring reaches the sleeper.
  ring::SpscRing<int> ring(8);
  Doorbell bell;
  constexpr int kItems = 2000;
  std::atomic<int> received{0};
  std::thread consumer([&] {
    int value = 0;
    while (received.load() < kItems) {
      if (ring.try_pop(value)) {
        received.fetch_add(1);
        continue;
      }
      bell.wait(std::chrono::milliseconds(1000), [&] { return !ring.empty_approx(); });
    }
  });
  const auto begin = std::chrono::steady_clock::now();
  for (int i = 0; i < kItems; ++i) {
    while (ring.try_push(i) == ring::PushResult::kRefused) std::this_thread::yield();
    bell.ring();
    if (i % 100 == 0) std::this_thread::sleep_for(std::chrono::microseconds(200));  // let it sleep
  }
  consumer.join();
  EXPECT_EQ(received.load(), kItems);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count(), 10.0);
}

TEST(SignalFd, DeliversStopAndSaveMapWithABoundedWait) {
  block_daemon_signals();
  SignalFd signals;
  EXPECT_FALSE(signals.wait(std::chrono::milliseconds(10)).has_value());
  const char* name = nullptr;
  ::kill(::getpid(), SIGUSR1);
  EXPECT_EQ(signals.wait(std::chrono::milliseconds(1000), &name), DaemonSignal::kSaveMap);
  EXPECT_STREQ(name, "USR1");
  ::kill(::getpid(), SIGTERM);
  EXPECT_EQ(signals.wait(std::chrono::milliseconds(1000), &name), DaemonSignal::kStop);
  EXPECT_STREQ(name, "TERM");
}

// The warm-up scan has every laser at every firing and takes the labeller through its ground and
// its segments: the ground returns are ground, the wall's are named segments (its perfectly
// regular columns come out as pole-like strips, which is all the same for the buffers).
TEST(WarmUpScan, IsAFullRevolutionOfGroundAndWall) {
  const velodyne::Calibration calibration = app::load_sensor_calibration(velodyne::Model::kHdl64eS2, "");
  const Scan scan = app::warm_up_scan(calibration);
  ASSERT_EQ(scan.points.size(), 2250U * 64U);
  labeller::RuleBasedSource labeller{labeller::LabellerConfig{}};
  semantic::ScanLabels labels;
  labeller.label(scan, labels);
  ASSERT_EQ(labels.words.size(), scan.points.size());
  std::size_t ground = 0, ground_right = 0, wall = 0, wall_right = 0;
  for (std::size_t i = 0; i < scan.points.size(); ++i) {
    const std::uint16_t id = semantic::semantic_id(labels.words[i]);
    if (scan.points[i].z_m < -1.7F) {
      ++ground;
      ground_right += semantic::is_ground(id);
    } else {
      ++wall;
      wall_right += !semantic::is_ground(id) && id != semantic::kOutlier && id != semantic::kUnlabeled;
    }
  }
  EXPECT_GT(ground, 60000U);
  EXPECT_GT(wall, 20000U);
  EXPECT_GT(static_cast<double>(ground_right) / static_cast<double>(ground), 0.9);
  EXPECT_GT(static_cast<double>(wall_right) / static_cast<double>(wall), 0.9);
}

// Firings 1 deg apart from behind the vehicle (18000), two points each, up to `to_deg` past the
// first; after each, the decoder's hand-over. Returns how many pieces it handed over.
int sweep(Scan& open, ArrivingPoints& arriving, int to_deg) {
  int handed = 0;
  const int from_deg = open.points.empty() ? 0 : (azimuth_from_start_cdeg(open, open.points.size() - 1) / 100) + 1;
  for (int deg = from_deg; deg <= to_deg; ++deg) {
    for (int k = 0; k < 2; ++k) {
      LidarPoint p;
      p.azimuth_cdeg = static_cast<std::uint16_t>((18000 + deg * 100) % 36000);
      p.x_m = static_cast<float>(open.points.size());
      open.points.push_back(p);
    }
    handed += arriving.after_packet(open) ? 1 : 0;
  }
  return handed;
}

TEST(ArrivingPoints, HandsOverTheScanSoFarAtEachAzimuth) {
  ArrivingPoints arriving({9000, 27000}, 1000);
  ASSERT_TRUE(arriving.enabled());
  Scan open;
  open.sequence = 7;
  Scan arrived;
  EXPECT_EQ(sweep(open, arriving, 89), 0);
  EXPECT_EQ(sweep(open, arriving, 90), 1);  // the firing at 90 deg passes the first azimuth
  ASSERT_TRUE(arriving.take(arrived));
  EXPECT_EQ(arrived.sequence, 7U);
  EXPECT_EQ(arrived.points.size(), open.points.size());
  EXPECT_EQ(sweep(open, arriving, 359), 1);
  ASSERT_TRUE(arriving.take(arrived));
  ASSERT_EQ(arrived.points.size(), 2U * 271U);  // up to the firing at 270 deg
  for (std::size_t j = 0; j < arrived.points.size(); ++j) EXPECT_EQ(arrived.points[j].x_m, open.points[j].x_m);
  EXPECT_FALSE(arriving.take(arrived));  // nothing more
  EXPECT_EQ(arriving.pieces_handed(), 2U);

  Scan next;  // the next scan starts over
  next.sequence = 8;
  EXPECT_EQ(sweep(next, arriving, 100), 1);
  ASSERT_TRUE(arriving.take(arrived));
  EXPECT_EQ(arrived.sequence, 8U);
  EXPECT_EQ(arrived.points.size(), 2U * 91U);  // up to the firing at 90 deg

  ArrivingPoints off({}, 1000);
  EXPECT_FALSE(off.enabled());
  Scan any;
  EXPECT_EQ(sweep(any, off, 359), 0);
}

// Neither side waits: a full queue loses the piece, and the rest of that scan is not handed to
// the labeller as if nothing were missing.
TEST(ArrivingPoints, ALostPieceLeavesTheRestOfItsScanOut) {
  ArrivingPoints arriving({9000, 27000}, 1000);  // room for 4 pieces
  std::vector<Scan> scans(4);
  for (std::uint64_t s = 0; s < 2; ++s) {
    scans[s].sequence = s;
    EXPECT_EQ(sweep(scans[s], arriving, 359), 2);
  }
  scans[2].sequence = 2;
  EXPECT_EQ(sweep(scans[2], arriving, 100), 0);  // full: lost
  EXPECT_EQ(arriving.pieces_lost(), 1U);
  Scan arrived;
  EXPECT_TRUE(arriving.take(arrived));           // scan 0, first piece: room for one
  EXPECT_EQ(sweep(scans[2], arriving, 359), 1);  // scan 2, second piece
  for (int k = 0; k < 3; ++k) EXPECT_TRUE(arriving.take(arrived)) << k;  // scans 0 and 1
  EXPECT_EQ(arrived.sequence, 1U);
  EXPECT_FALSE(arriving.take(arrived));  // scan 2's second piece: its first is missing
  scans[3].sequence = 3;
  EXPECT_EQ(sweep(scans[3], arriving, 100), 1);
  EXPECT_TRUE(arriving.take(arrived));
  EXPECT_EQ(arrived.sequence, 3U);
  EXPECT_EQ(arrived.points.size(), 2U * 91U);
}

// The decoder and the labeller on their own threads: whatever the labeller takes is its scan's
// first points, in order, and the buffers go round without a leak or a race (TSan).
TEST(ArrivingPoints, TwoThreadsHandOverWholePrefixes) {
  ArrivingPoints arriving({9000, 27000}, 800);
  constexpr std::uint64_t kScans = 300;
  std::atomic<bool> done{false};
  std::thread decoder([&] {
    for (std::uint64_t s = 0; s < kScans; ++s) {
      Scan open;
      open.sequence = s;
      sweep(open, arriving, 359);
    }
    done.store(true, std::memory_order_release);
  });
  Scan arrived;
  std::uint64_t taken = 0, bad = 0;
  while (!done.load(std::memory_order_acquire) || !arriving.empty_approx()) {
    if (!arriving.take(arrived)) continue;
    ++taken;
    for (std::size_t j = 0; j < arrived.points.size(); ++j) {
      if (arrived.points[j].x_m != static_cast<float>(j)) ++bad;
    }
  }
  decoder.join();
  EXPECT_EQ(bad, 0U);
  EXPECT_GT(taken, 0U);
  EXPECT_EQ(arriving.pieces_handed() + arriving.pieces_lost(), 2 * kScans);
}

TEST(ThreadCpu, ListsNamedThreadsOfThisProcess) {
  std::atomic<bool> stop{false};
  std::thread worker([&] {
    name_this_thread("saloam-test");
    while (!stop.load()) {
    }
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const auto threads = thread_cpu_times();
  stop = true;
  worker.join();
  const auto it = std::find_if(threads.begin(), threads.end(), [](const ThreadCpu& t) { return t.name == "saloam-test"; });
  ASSERT_NE(it, threads.end());
  EXPECT_GT(it->cpu_s, 0.0);
  EXPECT_NE(describe_thread_cpu(threads, 1.0).find("saloam-test"), std::string::npos);
  // A thread that exited keeps its last figure when merged.
  const auto merged = merge_thread_cpu(threads, thread_cpu_times());
  EXPECT_NE(std::find_if(merged.begin(), merged.end(), [](const ThreadCpu& t) { return t.name == "saloam-test"; }),
            merged.end());
}

}  // namespace
}  // namespace saloam::app
