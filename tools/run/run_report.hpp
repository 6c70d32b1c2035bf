#pragma once
// What saloam-run keeps of a run and writes at the end: the published and the mapped
// trajectories (TUM; KITTI camera frame with a calib.txt), per-scan timings (CSV), a summary
// (scans/s, per-stage ms, RSS) as text and JSON.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "core/mapping/mapping_output.hpp"
#include "core/pipeline/pipeline.hpp"

namespace saloam::run {

/// Resident set size of this process, kB (/proc/self/status VmRSS); 0 if unknown.
std::uint64_t resident_kb();
/// CPU time of the calling thread, s.
double thread_cpu_s();
/// CPU time of the whole process so far, s.
double process_cpu_s();

struct RunSummary {
  std::string input;             ///< what was run
  std::string mode;              ///< semantic / geometric, labels, pipeline mode
  std::string input_warning;     ///< ScanSource::warning(): empty, or what was wrong with the input
  double wall_s = 0.0;           ///< first push to last result
  std::uint64_t rss_at_500_kb = 0;  ///< RSS when the 500th result came (0 if fewer scans)
  std::uint64_t rss_end_kb = 0;
  double reader_cpu_s = 0.0;     ///< CPU of the thread that reads and decodes the input and takes the results, s
  double process_cpu_s = 0.0;    ///< CPU of the whole process once the pipeline has stopped (helpers included), s
  std::size_t map_points = 0;
  std::size_t ghost_points = 0;  ///< map points whose ground truth is a moving id
  bool have_truth = false;       ///< ghost_points is meaningful
  pipeline::PipelineStats stats;
};

class RunReport {
 public:
  void add(const pipeline::ScanResult& result) { results_.push_back(result); }
  void add(const mapping::MappingOutput& report) { reports_.push_back(report); }
  std::size_t results() const { return results_.size(); }

  /// Writes poses.tum, mapped.tum, (poses_kitti.txt, mapped_kitti.txt with T_cam_lidar),
  /// timings.csv and summary.json into `dir`; prints the summary to stdout.
  void write(const std::filesystem::path& dir, const std::optional<Eigen::Isometry3d>& T_cam_lidar,
             const RunSummary& summary) const;

 private:
  void write_timings(const std::filesystem::path& path) const;
  const mapping::MappingOutput* report_of(std::uint64_t index) const;

  std::vector<pipeline::ScanResult> results_;
  std::vector<mapping::MappingOutput> reports_;  // by index, possibly with gaps (real time)
};

}  // namespace saloam::run
