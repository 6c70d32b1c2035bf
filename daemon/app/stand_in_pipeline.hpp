#pragma once
// STAND-IN for core/pipeline (task H), used only until that is merged: the same interface
// (push a scan with its labels, pop one result per scan), one thread, and no odometry at all:
// every pose is the identity without kPoseValid. It lets the daemon's receiver, decoder,
// labeller hand-over, publishers, status, watchdog and shutdown be built and tested.

#include <atomic>
#include <cstdint>
#include <thread>
#include <utility>
#include <vector>

#include "core/pose/pose_estimate.hpp"
#include "core/preprocess/filter.hpp"
#include "core/ring/spsc_ring.hpp"
#include "core/scan/scan.hpp"

namespace saloam::app::standin {

enum class PipelineMode : std::uint8_t { kLockstep, kRealTime };
using LabelKind = preprocess::LabelKind;

struct PipelineConfig {
  PipelineMode mode = PipelineMode::kRealTime;
  std::size_t input_capacity = 4;
  std::size_t result_capacity = 64;
};

struct ScanInput {
  Scan scan;
  std::vector<std::uint32_t> labels;
  LabelKind label_kind = LabelKind::kNone;
};

struct ScanResult {
  std::uint64_t index = 0;
  PoseEstimate pose;
};

struct PipelineStats {
  std::uint64_t pushed = 0;
  std::uint64_t input_dropped = 0;
  std::uint64_t odometry_done = 0;
  std::uint64_t mapping_dropped = 0;
  std::uint64_t mapped = 0;
  std::uint64_t results_dropped = 0;
};

/// A ring slot for types whose constructors are not declared noexcept (Eigen members).
template <typename T>
struct Boxed {
  T value;
  Boxed() noexcept {}
  Boxed(Boxed&& other) noexcept : value(std::move(other.value)) {}
  Boxed& operator=(Boxed&& other) noexcept {
    value = std::move(other.value);
    return *this;
  }
};

class Pipeline {
 public:
  explicit Pipeline(PipelineConfig config = {});
  ~Pipeline();
  Pipeline(const Pipeline&) = delete;
  Pipeline& operator=(const Pipeline&) = delete;

  bool push(ScanInput& input);
  void finish();
  bool try_pop(ScanResult& out);
  bool pop(ScanResult& out);
  void join();
  PipelineStats stats() const;

 private:
  void run();
  PipelineConfig config_;
  ring::SpscRing<Boxed<ScanInput>> input_;
  ring::SpscRing<Boxed<ScanResult>> results_;
  std::atomic<std::uint64_t> pushed_{0};
  std::atomic<std::uint64_t> input_dropped_{0};
  std::atomic<std::uint64_t> done_{0};
  std::atomic<bool> finished_{false};
  std::atomic<bool> stopped_{false};  // the thread has pushed its last result
  std::thread thread_;
};

}  // namespace saloam::app::standin
