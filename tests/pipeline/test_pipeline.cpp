// The threaded pipeline: lockstep determinism and its correction hand-over, accuracy on a
// synthetic drive with traffic, bad and empty scans, and the real-time mode's counters.

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <numbers>
#include <string>
#include <string_view>
#include <thread>

#include "core/pipeline/pipeline.hpp"
#include "tests/mapping/synthetic_scene.hpp"

namespace saloam::pipeline {
namespace {

constexpr double kSpeed = 8.0;
constexpr double kYawRate = 0.05;

PipelineConfig synthetic_config(PipelineMode mode = PipelineMode::kLockstep) {
  PipelineConfig config;
  config.mode = mode;
  config.odometry.odometry.deskew = false;  // the synthetic scans are motion-compensated
  config.odometry.features.candidates.movable_as_features = true;
  return config;
}

struct Drive {
  std::vector<ScanResult> results;
  std::vector<mapping::MappingOutput> reports;
  std::vector<Eigen::Isometry3d> truth;  // T_lidar0_lidar
  PipelineStats stats;
  std::size_t ghosts = 0;
};

// Feeds `scans` synthetic scans (labels without motion, ground truth alongside); `corrupt`
// may damage a scan before it is pushed. With `burst`, every scan is rendered first and then
// pushed as fast as push() takes them; with `paced` too, each push waits until odometry has
// taken the previous scan (so that only mapping can fall behind).
template <typename Corrupt>
Drive run_drive(const PipelineConfig& config, int scans, Corrupt corrupt, bool burst = false, bool paced = false,
                bool stop = false, bool warm_up = false) {
  test::Scene scene = test::Scene::street(kSpeed * scans * 0.1 + 20.0, 42);
  scene.add_traffic(kSpeed);
  test::Sensor sensor;
  if (burst) sensor.azimuth_steps = 900;  // keeps the pre-rendered drive small in memory
  Drive r;
  const Eigen::Isometry3d T0 = test::drive_pose(0.0, kSpeed, kYawRate);
  std::vector<ScanInput> inputs(static_cast<std::size_t>(scans));
  const auto render = [&](int k, ScanInput& input) {
    const double t = 0.1 * k;
    const Eigen::Isometry3d T = test::drive_pose(t, kSpeed, kYawRate);
    test::RenderedScan rendered = test::render(scene, T, t, sensor, static_cast<std::uint64_t>(k));
    input.scan = std::move(rendered.scan);
    input.labels = std::move(rendered.without_motion);
    input.label_kind = preprocess::LabelKind::kWithoutMotion;
    input.truth_labels = std::move(rendered.truth);
    corrupt(k, input);
    r.truth.push_back(T0.inverse() * T);
  };
  if (burst) {
    for (int k = 0; k < scans; ++k) render(k, inputs[static_cast<std::size_t>(k)]);
  }
  Pipeline pipeline(config);
  if (warm_up) {
    // A scan of the same drive, rendered at twice the azimuth resolution: larger than the rest.
    test::Sensor dense = sensor;
    dense.azimuth_steps *= 2;
    test::RenderedScan rendered = test::render(scene, test::drive_pose(3.0, kSpeed, kYawRate), 3.0, dense, 99);
    ScanInput warm;
    warm.scan = std::move(rendered.scan);
    warm.labels = std::move(rendered.without_motion);
    warm.label_kind = preprocess::LabelKind::kWithoutMotion;
    pipeline.warm_up(warm);
  }
  ScanResult result;
  mapping::MappingOutput report;
  const auto drain = [&] {
    while (pipeline.try_pop(result)) r.results.push_back(result);
    while (pipeline.try_pop_mapping(report)) r.reports.push_back(report);
  };
  ScanInput input;
  for (int k = 0; k < scans; ++k) {
    if (burst) {
      while (paced && pipeline.stats().odometry_done < static_cast<std::uint64_t>(k)) {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
      pipeline.push(inputs[static_cast<std::size_t>(k)]);
    } else {
      render(k, input);
      pipeline.push(input);
    }
    drain();
  }
  if (stop) {
    pipeline.stop();
  } else {
    pipeline.finish();
  }
  while (pipeline.pop(result)) r.results.push_back(result);
  while (pipeline.pop_mapping(report)) r.reports.push_back(report);
  pipeline.join();
  r.stats = pipeline.stats();
  r.ghosts = pipeline.mapping().ghost_points();
  return r;
}

Drive run_drive(const PipelineConfig& config, int scans) {
  return run_drive(config, scans, [](int, ScanInput&) {});
}

TEST(Pipeline, LockstepIsDeterministicAndUsesThePreviousScansCorrection) {
  const Drive a = run_drive(synthetic_config(), 25);
  const Drive b = run_drive(synthetic_config(), 25);
  ASSERT_EQ(a.results.size(), 25U);
  ASSERT_EQ(b.results.size(), 25U);
  ASSERT_EQ(a.reports.size(), 25U);
  for (std::size_t k = 0; k < a.results.size(); ++k) {
    EXPECT_EQ(a.results[k].index, k);
    EXPECT_TRUE(a.results[k].pose.T_world_lidar.matrix() == b.results[k].pose.T_world_lidar.matrix()) << "scan " << k;
    EXPECT_TRUE(a.reports[k].T_world_lidar.matrix() == b.reports[k].T_world_lidar.matrix()) << "scan " << k;
    EXPECT_EQ(a.results[k].pose.status, b.results[k].pose.status);
    if (k == 0) {
      EXPECT_FALSE(a.results[k].correction_valid);
    } else {
      ASSERT_TRUE(a.results[k].correction_valid);
      EXPECT_EQ(a.results[k].correction_index, k - 1);
      EXPECT_EQ(a.results[k].pose.status & kPoseMappingLagging, 0U);
    }
    if (k >= 2) {
      EXPECT_NE(a.results[k].pose.status & kPoseMapCorrected, 0U) << "scan " << k;
    }
    EXPECT_NE(a.results[k].pose.status & kPoseValid, 0U);
  }
  EXPECT_EQ(a.stats.mapping_dropped, 0U);
  EXPECT_EQ(a.stats.mapped, 25U);
}

TEST(Pipeline, PublishedPosesFollowTheTruthWithTraffic) {
  const Drive r = run_drive(synthetic_config(), 40);
  double worst_m = 0.0;
  double worst_mapped_m = 0.0;
  // From scan 2 on: the pose of scan 1 is odometry's first step alone, which starts from zero
  // motion and is 0.1 m short after its 2 x 4 iterations (A-LOAM's scheme).
  for (std::size_t k = 2; k < r.results.size(); ++k) {
    worst_m = std::max(worst_m, (r.results[k].pose.T_world_lidar.translation() - r.truth[k].translation()).norm());
    worst_mapped_m = std::max(worst_mapped_m, (r.reports[k].T_world_lidar.translation() - r.truth[k].translation()).norm());
  }
  std::printf("published worst %.3f m, mapped worst %.3f m, ghosts %zu\n", worst_m, worst_mapped_m, r.ghosts);
  EXPECT_LT(worst_m, 0.08);
  EXPECT_LT(worst_mapped_m, 0.05);
  const PoseEstimate& last = r.results.back().pose;
  EXPECT_NEAR(last.v_world_mps.norm(), kSpeed, 0.3);
  EXPECT_NEAR(last.w_lidar_radps.z(), kYawRate, 0.02);
  for (const float variance : last.covariance_diag) {
    EXPECT_GT(variance, 0.0F);
    EXPECT_LT(variance, 1.0F);
  }
}

// An empty scan, one whose labels do not match, and one full of NaN: each pose holds and says
// why, and the drive goes on.
TEST(Pipeline, BadAndEmptyScansHoldThePose) {
  const auto corrupt = [](int k, ScanInput& input) {
    if (k == 8) {
      input.scan.points.clear();
      input.labels.clear();
      input.truth_labels.clear();
    }
    if (k == 12) input.labels.pop_back();
    if (k == 16) {
      for (auto& p : input.scan.points) p.x_m = std::numeric_limits<float>::quiet_NaN();
    }
  };
  const Drive r = run_drive(synthetic_config(), 24, corrupt);
  ASSERT_EQ(r.results.size(), 24U);
  for (const int k : {8, 12, 16}) {
    const ScanResult& held = r.results[static_cast<std::size_t>(k)];
    EXPECT_NE(held.pose.status & kPoseHeld, 0U) << "scan " << k;
    EXPECT_EQ(held.pose.status & kPoseValid, 0U) << "scan " << k;
    EXPECT_NE(held.odometry_status & odometry::kOdometryHeld, 0U) << "scan " << k;
    EXPECT_TRUE(held.pose.T_world_lidar.isApprox(r.results[static_cast<std::size_t>(k - 1)].pose.T_world_lidar, 1e-9))
        << "scan " << k;
    EXPECT_NE(r.reports[static_cast<std::size_t>(k)].status & mapping::kMappingSkipped, 0U);
  }
  EXPECT_NE(r.results[12].odometry_status & odometry::kOdometryLabelMismatch, 0U);
  EXPECT_NE(r.results[8].odometry_status & odometry::kOdometryEmptyScan, 0U);
  const std::size_t last = r.results.size() - 1;
  EXPECT_NE(r.results[last].pose.status & kPoseValid, 0U);
  EXPECT_LT((r.results[last].pose.T_world_lidar.translation() - r.truth[last].translation()).norm(), 0.15);
}

TEST(Pipeline, MappingOffGivesOdometryPoses) {
  PipelineConfig config = synthetic_config();
  config.mapping_enabled = false;
  const Drive r = run_drive(config, 10);
  ASSERT_EQ(r.results.size(), 10U);
  EXPECT_EQ(r.reports.size(), 0U);
  for (const auto& result : r.results) {
    EXPECT_FALSE(result.correction_valid);
    EXPECT_EQ(result.pose.status & (kPoseMapCorrected | kPoseMappingLagging), 0U);
  }
}

// Real time, scans arriving far faster than they can be processed: nothing waits, every scan is
// accounted for as delivered or dropped, and poses say when mapping lagged.
TEST(Pipeline, RealTimeModeAccountsForEveryScan) {
  PipelineConfig config = synthetic_config(PipelineMode::kRealTime);
  config.input_capacity = 2;
  config.mapping_capacity = 1;
  const Drive r = run_drive(config, 20, [](int, ScanInput&) {}, true);
  const PipelineStats& s = r.stats;
  EXPECT_EQ(s.pushed, 20U);
  EXPECT_GT(s.input_dropped, 0U);
  EXPECT_EQ(s.odometry_done + s.input_dropped, s.pushed);
  EXPECT_EQ(s.mapped + s.mapping_dropped, s.odometry_done);
  EXPECT_EQ(r.results.size() + s.results_dropped, s.odometry_done);
  for (std::size_t k = 1; k < r.results.size(); ++k) EXPECT_GT(r.results[k].index, r.results[k - 1].index);
  bool lagging_flagged = s.mapping_dropped == 0;
  for (const auto& result : r.results) lagging_flagged |= (result.pose.status & kPoseMappingLagging) != 0;
  EXPECT_TRUE(lagging_flagged);
  std::printf("real time: pushed %llu, input dropped %llu, mapped %llu, mapping dropped %llu\n",
              static_cast<unsigned long long>(s.pushed), static_cast<unsigned long long>(s.input_dropped),
              static_cast<unsigned long long>(s.mapped), static_cast<unsigned long long>(s.mapping_dropped));
}

// The daemon's warm-up: odometry runs a larger scan through every stage before the first one,
// and then starts afresh: the same poses, the same reports, nothing counted or published.
TEST(Pipeline, WarmUpChangesNoPose) {
  const Drive plain = run_drive(synthetic_config(), 12);
  const Drive warmed = run_drive(synthetic_config(), 12, [](int, ScanInput&) {}, false, false, false, true);
  ASSERT_EQ(warmed.results.size(), plain.results.size());
  for (std::size_t k = 0; k < plain.results.size(); ++k) {
    EXPECT_EQ(warmed.results[k].index, plain.results[k].index);
    EXPECT_TRUE(warmed.results[k].pose.T_world_lidar.matrix() == plain.results[k].pose.T_world_lidar.matrix()) << k;
    EXPECT_EQ(warmed.results[k].odometry_status, plain.results[k].odometry_status) << k;
  }
  EXPECT_EQ(warmed.stats.pushed, plain.stats.pushed);
  EXPECT_EQ(warmed.stats.odometry_done, plain.stats.odometry_done);
}

// The daemon's SIGTERM: stop() right after a burst skips what is queued instead of working
// through it, and every scan is still accounted for.
TEST(Pipeline, StopSkipsTheQueuedScans) {
  for (const PipelineMode mode : {PipelineMode::kRealTime, PipelineMode::kLockstep}) {
    for (const bool paced : {false, true}) {
      PipelineConfig config = synthetic_config(mode);
      config.input_capacity = 8;
      const Drive r = run_drive(config, 8, [](int, ScanInput&) {}, true, paced, true);
      const PipelineStats& s = r.stats;
      EXPECT_EQ(s.pushed, 8U);
      // Odometry takes milliseconds a scan, a burst of pushes microseconds; paced, odometry has
      // taken all but the last, and mapping may still hold some.
      if (!paced) {
        EXPECT_GT(s.stop_discarded, 0U);
      }
      EXPECT_EQ(s.odometry_done + s.stop_discarded + s.input_dropped, s.pushed);
      EXPECT_EQ(s.mapped + s.mapping_dropped + s.stop_discarded_mapping, s.odometry_done);
      EXPECT_LE(r.results.size(), s.odometry_done);
      std::printf("%s%s stop: pushed %llu, odometry %llu, skipped %llu + %llu\n",
                  mode == PipelineMode::kRealTime ? "real-time" : "lockstep", paced ? " paced" : "",
                  static_cast<unsigned long long>(s.pushed), static_cast<unsigned long long>(s.odometry_done),
                  static_cast<unsigned long long>(s.stop_discarded),
                  static_cast<unsigned long long>(s.stop_discarded_mapping));
    }
  }
}

// Odometry keeps up, mapping may not (its queue holds one scan): the counters add up, poses
// stay in order, and any scan mapping skipped is flagged on the poses.
TEST(Pipeline, RealTimeModeFlagsMappingLag) {
  PipelineConfig config = synthetic_config(PipelineMode::kRealTime);
  config.mapping_capacity = 1;
  const Drive r = run_drive(config, 20, [](int, ScanInput&) {}, true, true);
  const PipelineStats& s = r.stats;
  EXPECT_EQ(s.input_dropped, 0U);
  EXPECT_EQ(s.odometry_done, 20U);
  EXPECT_EQ(s.mapped + s.mapping_dropped, 20U);
  ASSERT_EQ(r.results.size(), 20U);
  std::size_t lagging = 0;
  for (const auto& result : r.results) lagging += (result.pose.status & kPoseMappingLagging) != 0;
  // A hand-over that drops a scan (one at most: the queue holds one) flags the next pose, so a
  // drop at the last hand-over flags none: every other drop is on a pose.
  EXPECT_GE(lagging + 1, s.mapping_dropped);
  std::printf("paced real time: mapped %llu, mapping dropped %llu, lagging poses %zu\n",
              static_cast<unsigned long long>(s.mapped), static_cast<unsigned long long>(s.mapping_dropped), lagging);
}

// Labels kept by scan sequence, handed out as a labeller would; throws for `failing`.
class RecordedLabels final : public semantic::LabelSource {
 public:
  RecordedLabels(const std::vector<ScanInput>& inputs, std::uint64_t failing) : inputs_(inputs), failing_(failing) {}
  void label(const Scan& scan, semantic::ScanLabels& out) override {
    if (scan.sequence == failing_) throw semantic::LabelSourceError("scan " + std::to_string(scan.sequence) + ": no labels");
    out.words = inputs_[scan.sequence].labels;
    out.carries_motion = false;
  }
  std::string_view name() const override { return "recorded"; }

 private:
  const std::vector<ScanInput>& inputs_;
  std::uint64_t failing_;
};

// Where `labels` labels the scans pushed without labels: the pipeline's source (on the odometry
// thread), or label_scan() before each push, into one ScanInput that goes round (saloam-run).
enum class Labelling { kInPipeline, kBeforePush };

std::vector<ScanResult> run_inputs(std::vector<ScanInput> inputs, std::unique_ptr<semantic::LabelSource> labels,
                                   PipelineStats& stats, Labelling where = Labelling::kInPipeline) {
  const bool before_push = where == Labelling::kBeforePush && labels != nullptr;
  Pipeline pipeline(synthetic_config(), before_push ? nullptr : std::move(labels));
  std::vector<ScanResult> results;
  ScanResult result;
  semantic::ScanLabels scratch;
  ScanInput work;
  for (auto& input : inputs) {
    if (before_push) {
      work.scan = input.scan;
      work.labels = input.labels;
      work.label_kind = input.label_kind;
      label_scan(*labels, scratch, work);
      pipeline.push(work);
    } else {
      pipeline.push(input);
    }
    while (pipeline.try_pop(result)) results.push_back(result);
  }
  pipeline.finish();
  while (pipeline.pop(result)) results.push_back(result);
  pipeline.join();
  stats = pipeline.stats();
  return results;
}

// Scans pushed without labels are labelled by the pipeline's label source, on the odometry
// thread, with the same poses as when the same labels are pushed; a scan the source cannot
// label goes on unlabelled and is counted. The same when label_scan() labels them before the
// push: its time and failure reach the results, and the buffers going round carry neither on.
TEST(Pipeline, LabelSourceLabelsScansPushedWithoutLabels) {
  constexpr int kScans = 10;
  test::Scene scene = test::Scene::street(kSpeed * kScans * 0.1 + 20.0, 42);
  scene.add_traffic(kSpeed);
  test::Sensor sensor;
  sensor.azimuth_steps = 900;  // three runs of the drive: keep it quick under TSan
  std::vector<ScanInput> labelled(kScans);
  for (int k = 0; k < kScans; ++k) {
    const double t = 0.1 * k;
    test::RenderedScan rendered =
        test::render(scene, test::drive_pose(t, kSpeed, kYawRate), t, sensor, static_cast<std::uint64_t>(k));
    labelled[static_cast<std::size_t>(k)].scan = std::move(rendered.scan);
    labelled[static_cast<std::size_t>(k)].labels = std::move(rendered.without_motion);
    labelled[static_cast<std::size_t>(k)].label_kind = preprocess::LabelKind::kWithoutMotion;
  }
  std::vector<ScanInput> bare = labelled;
  for (auto& input : bare) {
    input.labels.clear();
    input.label_kind = preprocess::LabelKind::kNone;
  }
  PipelineStats pushed_stats, source_stats, failing_stats, before_stats, failing_before_stats;
  const auto pushed = run_inputs(labelled, nullptr, pushed_stats);
  const auto sourced = run_inputs(bare, std::make_unique<RecordedLabels>(labelled, kScans + 1), source_stats);
  const auto failing = run_inputs(bare, std::make_unique<RecordedLabels>(labelled, 6), failing_stats);
  const auto before = run_inputs(bare, std::make_unique<RecordedLabels>(labelled, kScans + 1), before_stats,
                                 Labelling::kBeforePush);
  const auto failing_before =
      run_inputs(bare, std::make_unique<RecordedLabels>(labelled, 6), failing_before_stats, Labelling::kBeforePush);
  ASSERT_EQ(pushed.size(), static_cast<std::size_t>(kScans));
  for (const ScanResult& r : pushed) {
    EXPECT_TRUE(r.labelled);
    EXPECT_EQ(r.labels_ms, 0.0);
  }
  // A source that labels every scan gives the poses of the pushed labels and reports its time;
  // one that fails on scan 6 sends that scan on unlabelled, counts it, and the drive goes on.
  const auto expect_like_pushed = [&](const std::vector<ScanResult>& sourced_run, const PipelineStats& sourced_stats,
                                      const std::vector<ScanResult>& failing_run, const PipelineStats& failing_run_stats) {
    ASSERT_EQ(sourced_run.size(), static_cast<std::size_t>(kScans));
    ASSERT_EQ(failing_run.size(), static_cast<std::size_t>(kScans));
    for (std::size_t k = 0; k < pushed.size(); ++k) {
      EXPECT_TRUE(pushed[k].pose.T_world_lidar.matrix() == sourced_run[k].pose.T_world_lidar.matrix()) << "scan " << k;
      EXPECT_TRUE(sourced_run[k].labelled);
      EXPECT_GT(sourced_run[k].labels_ms, 0.0);
      EXPECT_EQ(failing_run[k].label_failed, k == 6) << "scan " << k;
      EXPECT_EQ(failing_run[k].labelled, k != 6) << "scan " << k;
    }
    EXPECT_EQ(sourced_stats.label_failures, 0U);
    EXPECT_EQ(failing_run_stats.label_failures, 1U);
    EXPECT_NE(failing_run.back().pose.status & kPoseValid, 0U);
    EXPECT_LT((failing_run.back().pose.T_world_lidar.translation() - pushed.back().pose.T_world_lidar.translation()).norm(),
              0.1);
  };
  expect_like_pushed(sourced, source_stats, failing, failing_stats);
  expect_like_pushed(before, before_stats, failing_before, failing_before_stats);
  for (std::size_t k = 0; k < failing.size() && k < failing_before.size(); ++k) {
    EXPECT_TRUE(failing_before[k].pose.T_world_lidar.matrix() == failing[k].pose.T_world_lidar.matrix()) << "scan " << k;
  }
}

// The daemon's SIGUSR1: a map snapshot asked for while the pipeline runs is taken by the
// mapping thread between two scans, and at once while mapping waits for a scan. Taken idle
// after the last scan, it is exactly the map the joined pipeline holds.
TEST(Pipeline, MapSnapshotWhileRunningAndWhileIdle) {
  test::Scene scene = test::Scene::street(40.0, 42);
  test::Sensor sensor;
  Pipeline pipeline(synthetic_config());
  EXPECT_FALSE(pipeline.take_map_snapshot().has_value());
  ScanResult result;
  ScanInput input;
  const auto push_scan = [&](int k) {
    const double t = 0.1 * k;
    test::RenderedScan rendered = test::render(scene, test::drive_pose(t, kSpeed, kYawRate), t, sensor, static_cast<std::uint64_t>(k));
    input.scan = std::move(rendered.scan);
    input.labels = std::move(rendered.without_motion);
    input.label_kind = preprocess::LabelKind::kWithoutMotion;
    pipeline.push(input);
    while (pipeline.try_pop(result)) {
    }
  };
  const auto wait_for_snapshot = [&] {
    for (int i = 0; i < 1000; ++i) {
      if (auto points = pipeline.take_map_snapshot()) return points;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return std::optional<std::vector<map::ExportedPoint>>{};
  };
  for (int k = 0; k < 4; ++k) push_scan(k);
  pipeline.request_map_snapshot();  // mapping busy or about to wait: served either way
  for (int k = 4; k < 6; ++k) push_scan(k);
  const auto running = wait_for_snapshot();
  ASSERT_TRUE(running.has_value()) << "no snapshot within 10 s while scans were arriving";
  EXPECT_GT(running->size(), 0U);

  while (pipeline.stats().mapped < 6) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  pipeline.request_map_snapshot();  // mapping idle, waiting for a scan that does not come
  const auto idle = wait_for_snapshot();
  ASSERT_TRUE(idle.has_value()) << "an idle mapping thread did not take the snapshot";
  EXPECT_FALSE(pipeline.take_map_snapshot().has_value()) << "a snapshot is handed over once";
  pipeline.finish();
  while (pipeline.pop(result)) {
  }
  pipeline.join();
  const std::vector<map::ExportedPoint> final_map = map::collect_points(pipeline.mapping().map());
  ASSERT_EQ(idle->size(), final_map.size());
  EXPECT_GE(idle->size(), running->size());
  for (std::size_t i = 0; i < final_map.size(); ++i) {
    ASSERT_EQ((*idle)[i].point.x_m, final_map[i].point.x_m) << i;
    ASSERT_EQ((*idle)[i].point.y_m, final_map[i].point.y_m) << i;
    ASSERT_EQ((*idle)[i].point.z_m, final_map[i].point.z_m) << i;
    ASSERT_EQ((*idle)[i].point.stability, final_map[i].point.stability) << i;
  }
}

// The consumer's wake-up (the daemon's publisher sleeps on it): rung once per result, after the
// result is queued, and once when the results end; result_waiting() says whether to pop.
TEST(Pipeline, RingsTheConsumerWithEachResultAndAtTheEnd) {
  for (const PipelineMode mode : {PipelineMode::kRealTime, PipelineMode::kLockstep}) {
    SCOPED_TRACE(mode == PipelineMode::kRealTime ? "real time" : "lockstep");
    test::Scene scene = test::Scene::street(40.0, 42);
    std::atomic<int> rings{0};
    Pipeline pipeline(synthetic_config(mode), nullptr, [&rings] { rings.fetch_add(1); });
    const auto rung_at_least = [&](int n) {
      const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
      while (rings.load() < n && std::chrono::steady_clock::now() < deadline) {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
      return rings.load() >= n;
    };
    constexpr int kScans = 4;
    ScanInput input;
    ScanResult result;
    for (int k = 0; k < kScans; ++k) {
      EXPECT_FALSE(pipeline.result_waiting());
      const double t = 0.1 * k;
      test::RenderedScan rendered = test::render(scene, test::drive_pose(t, kSpeed, kYawRate), t, test::Sensor{},
                                                 static_cast<std::uint64_t>(k));
      input.scan = std::move(rendered.scan);
      input.labels = std::move(rendered.without_motion);
      input.label_kind = preprocess::LabelKind::kWithoutMotion;
      ASSERT_TRUE(pipeline.push(input));
      ASSERT_TRUE(rung_at_least(k + 1)) << "no ring for scan " << k;
      EXPECT_EQ(rings.load(), k + 1);  // one per result
      EXPECT_TRUE(pipeline.result_waiting());
      ASSERT_TRUE(pipeline.try_pop(result));
      EXPECT_EQ(result.index, static_cast<std::uint64_t>(k));
    }
    EXPECT_FALSE(pipeline.result_waiting());
    pipeline.finish();
    ASSERT_TRUE(rung_at_least(kScans + 1));
    EXPECT_TRUE(pipeline.result_waiting());  // the end: a waiting consumer must look
    EXPECT_FALSE(pipeline.pop(result));
    pipeline.join();
    EXPECT_EQ(rings.load(), kScans + 1);
  }
}

TEST(Pipeline, RefusesAResultQueueTooSmallForLockstep) {
  PipelineConfig config;
  config.input_capacity = 16;
  config.result_capacity = 16;
  EXPECT_THROW(Pipeline{config}, std::invalid_argument);
}

}  // namespace
}  // namespace saloam::pipeline
