// Frame-to-map mapping on the six real KITTI scans (odometry run once up front): the whole
// sequence per iteration, from an empty map, per mode. Figures in BENCHMARK.md ("Mapping").

#include <benchmark/benchmark.h>

#include "core/mapping/frame_to_map.hpp"
#include "core/odometry/lidar_odometry.hpp"
#include "tests/odometry/kitti_frames.hpp"

namespace saloam::mapping {
namespace {

std::vector<MappingInput> prepare(features::FeatureMode mode, int frames, bool labels) {
  odometry::LidarOdometryConfig config;
  config.features.mode = mode;
  config.odometry.deskew = false;
  odometry::LidarOdometry odometry(config);
  std::vector<MappingInput> inputs(static_cast<std::size_t>(frames));
  for (int frame = 0; frame < frames; ++frame) {
    const auto bin = test::data_file(test::kitti_scan_path(frame));
    if (bin.empty()) return {};
    const Scan scan = test::load_kitti_scan(bin, frame);
    std::vector<std::uint32_t> words;
    if (labels) words = kitti::read_label_file(test::data_file(test::kitti_label_path(frame)), scan.points.size());
    MappingInput& input = inputs[static_cast<std::size_t>(frame)];
    input.index = static_cast<std::uint64_t>(frame);
    odometry.process(scan, words, labels ? preprocess::LabelKind::kWithMotion : preprocess::LabelKind::kNone,
                     input.odometry);
    input.scan = scan;
    input.labels = words;
    input.use_firing_times = false;  // KITTI scans are motion-compensated
  }
  return inputs;
}

void run_sequence(benchmark::State& state, features::FeatureMode mode, int frames, bool labels) {
  const auto inputs = prepare(mode, frames, labels);
  if (inputs.empty()) {
    state.SkipWithError("KITTI scans not found below SALOAM_DATA_DIR");
    return;
  }
  MappingOutput out;
  MappingTimings sum;
  std::size_t scans = 0;
  for (auto _ : state) {
    FrameToMap mapping;
    for (const auto& input : inputs) {
      mapping.process(input, out);
      if (input.index == 0) continue;  // the first scan only inserts
      sum.prepare_ms += out.timings.prepare_ms + out.timings.downsample_ms;
      sum.association_ms += out.timings.association_ms;
      sum.solve_ms += out.timings.solve_ms + out.timings.degeneracy_ms;
      sum.filter_ms += out.timings.filter_ms;
      sum.insert_ms += out.timings.insert_ms;
      sum.total_ms += out.timings.total_ms;
      ++scans;
    }
    benchmark::DoNotOptimize(out);
  }
  const double n = static_cast<double>(std::max<std::size_t>(scans, 1));
  state.counters["ms_per_scan"] = sum.total_ms / n;
  state.counters["prepare_ms"] = sum.prepare_ms / n;
  state.counters["association_ms"] = sum.association_ms / n;
  state.counters["solve_ms"] = sum.solve_ms / n;
  state.counters["filter2_ms"] = sum.filter_ms / n;
  state.counters["insert_ms"] = sum.insert_ms / n;
  state.counters["correspondences"] = static_cast<double>(out.correspondences.total());
  state.counters["map_points"] = static_cast<double>(out.map.edges + out.map.planes);
}

void BM_MappingGeometric(benchmark::State& state) {
  run_sequence(state, features::FeatureMode::kGeometric, test::kKittiFrames, false);
}
void BM_MappingSemanticGroundTruth(benchmark::State& state) {
  run_sequence(state, features::FeatureMode::kSemantic, test::kKittiLabelledFrames, true);
}
BENCHMARK(BM_MappingGeometric)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MappingSemanticGroundTruth)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace saloam::mapping

BENCHMARK_MAIN();
