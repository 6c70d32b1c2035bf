// Runtime of the rule-based labeller on the real KITTI scans (HDL-64E, about 124 k points),
// one thread: the whole labeller per scan, and its range-image and ground stages alone.
// Run: build/bench/bench_labeller (reads SALOAM_DATA_DIR, default ../shared/data).

#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "core/kitti/kitti_scan.hpp"
#include "core/labeller/labeller.hpp"

namespace {

using namespace saloam;

std::filesystem::path data_dir() {
  const char* env = std::getenv("SALOAM_DATA_DIR");
  return env ? std::filesystem::path(env) : std::filesystem::path(SALOAM_DEFAULT_DATA_DIR);
}

const std::vector<Scan>& scans() {
  static const std::vector<Scan> loaded = [] {
    std::vector<Scan> out;
    for (int f = 0; f < 6; ++f) {
      char name[64];
      std::snprintf(name, sizeof(name), "semantickitti_seq00/sequences/00/velodyne/%06d.bin", f);
      const auto path = data_dir() / name;
      if (!std::filesystem::exists(path)) break;
      out.push_back(kitti::to_scan(kitti::read_velodyne_bin(path), static_cast<std::uint64_t>(f)));
    }
    return out;
  }();
  return loaded;
}

bool have_scan(benchmark::State& state, std::size_t frame) {
  if (frame < scans().size()) return true;
  state.SkipWithError(("KITTI scan " + std::to_string(frame) + " not found below SALOAM_DATA_DIR='" +
                       data_dir().string() + "'")
                          .c_str());
  return false;
}

void BM_Labeller(benchmark::State& state) {
  const auto frame = static_cast<std::size_t>(state.range(0));
  if (!have_scan(state, frame)) return;
  labeller::RuleBasedLabeller labeller;
  std::vector<semantic::LabelWord> labels;
  for (auto _ : state) {
    labeller.label(scans()[frame], labels);
    benchmark::DoNotOptimize(labels.data());
  }
  state.counters["points"] = static_cast<double>(scans()[frame].points.size());
}
BENCHMARK(BM_Labeller)->DenseRange(0, 5)->Unit(benchmark::kMillisecond);

void BM_RangeImage(benchmark::State& state) {
  if (!have_scan(state, 0)) return;
  range_image::RangeImage image;
  for (auto _ : state) {
    image.build(scans()[0]);
    benchmark::DoNotOptimize(image.order().data());
  }
}
BENCHMARK(BM_RangeImage)->Unit(benchmark::kMillisecond);

void BM_Ground(benchmark::State& state) {
  if (!have_scan(state, 0)) return;
  range_image::RangeImage image;
  image.build(scans()[0]);
  ground::GroundSegmenter segmenter;
  ground::GroundResult result;
  for (auto _ : state) {
    segmenter.segment(image, result);
    benchmark::DoNotOptimize(result.ground.data());
  }
}
BENCHMARK(BM_Ground)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
