#include "tools/run/run_report.hpp"

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <stdexcept>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/trajectory/kitti_io.hpp"
#include "core/trajectory/tum_io.hpp"

namespace saloam::run {
namespace {

struct Stat {
  double mean = 0.0, p50 = 0.0, p95 = 0.0, max = 0.0;
};

Stat stat_of(std::vector<double> values) {
  Stat s;
  if (values.empty()) return s;
  std::sort(values.begin(), values.end());
  double sum = 0.0;
  for (const double v : values) sum += v;
  s.mean = sum / static_cast<double>(values.size());
  const auto at = [&values](double q) {
    return values[std::min(values.size() - 1, static_cast<std::size_t>(q * static_cast<double>(values.size())))];
  };
  s.p50 = at(0.5);
  s.p95 = at(0.95);
  s.max = values.back();
  return s;
}

trajectory::Trajectory make_trajectory() {
  trajectory::Trajectory t;
  t.frame = trajectory::SensorFrame::kLidar;
  t.has_stamps = true;
  return t;
}

// What filter 1 kept of the points, and the shares it dropped and why (those it dropped any
// of): a run whose poses are mostly degenerate often kept too little, through a range gate
// made for another sensor or scene (the ego-vehicle gate of 5 m drops most of an indoor scan).
std::string describe_filter(const std::vector<pipeline::ScanResult>& results, nlohmann::json& json) {
  std::uint64_t input = 0;
  std::vector<std::pair<const char*, std::uint64_t>> dropped = {
      {"not finite", 0}, {"second returns", 0}, {"too close", 0},     {"too far", 0},      {"outliers", 0},
      {"unlabeled", 0},  {"unknown labels", 0}, {"moving", 0},        {"tiny movable clusters", 0}};
  std::uint64_t kept = 0;
  for (const auto& r : results) {
    const preprocess::FilterCounters& f = r.filter;
    input += f.input;
    kept += f.kept;
    const std::uint32_t counts[] = {f.non_finite, f.duplicate_return, f.too_close, f.too_far, f.outlier,
                                    f.unlabeled,  f.unknown_label,    f.moving,    f.tiny_movable_cluster};
    for (std::size_t i = 0; i < dropped.size(); ++i) dropped[i].second += counts[i];
  }
  const auto percent = [input](std::uint64_t n) {
    return input == 0 ? 0.0 : 100.0 * static_cast<double>(n) / static_cast<double>(input);
  };
  json["filter_kept_percent"] = percent(kept);
  const double per_scan = results.empty() ? 0.0 : static_cast<double>(input) / static_cast<double>(results.size());
  std::string text = fmt::format("filter 1: kept {:.1f} % of {:.0f} points a scan", percent(kept), per_scan);
  std::string reasons;
  for (const auto& [reason, count] : dropped) {
    json["filter_dropped_percent"][reason] = percent(count);
    if (count > 0) reasons += fmt::format("{}{} {:.1f} %", reasons.empty() ? "" : ", ", reason, percent(count));
  }
  if (!reasons.empty()) text += "; dropped " + reasons;
  return text;
}

}  // namespace

std::uint64_t resident_kb() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stoull(line.substr(6));
  }
  return 0;
}

namespace {
double cpu_s(clockid_t clock) {
  timespec t{};
  clock_gettime(clock, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}
}  // namespace

double thread_cpu_s() { return cpu_s(CLOCK_THREAD_CPUTIME_ID); }
double process_cpu_s() { return cpu_s(CLOCK_PROCESS_CPUTIME_ID); }

const mapping::MappingOutput* RunReport::report_of(std::uint64_t index) const {
  const auto it = std::lower_bound(reports_.begin(), reports_.end(), index,
                                   [](const mapping::MappingOutput& r, std::uint64_t i) { return r.index < i; });
  return it != reports_.end() && it->index == index ? &*it : nullptr;
}

void RunReport::write_timings(const std::filesystem::path& path) const {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path.string() + ": cannot open for writing");
  out << "index,sequence,stamp_ns,pose_status,odometry_status,mapping_status,degenerate_axes,"
         "labels_ms,filter_ms,features_ms,odometry_association_ms,odometry_solve_ms,odometry_degeneracy_ms,deskew_ms,"
         "odometry_pose_ms,odometry_reference_ms,odometry_ms,map_visibility_ms,map_prepare_ms,map_downsample_ms,map_association_ms,map_solve_ms,"
         "map_degeneracy_ms,map_filter_ms,map_insert_ms,mapping_ms,kept_points,edges,planes,"
         "odometry_correspondences,map_correspondences,map_edges,map_planes,map_cubes,seen_through,"
         "label_conflicts,deleted,movable_held,pending_confirmed,pending_rejected,odometry_rounds\n";
  for (const auto& r : results_) {
    const auto* m = report_of(r.index);
    const mapping::MappingOutput none;
    const mapping::MappingOutput& map = m ? *m : none;
    const auto& o = r.odometry_timings;
    const auto& t = map.timings;
    out << fmt::format("{},{},{},{},{},{},{},", r.index, r.pose.scan_sequence, r.pose.sensor_stamp_ns, r.pose.status,
                       r.odometry_status, m ? static_cast<long long>(map.status) : -1LL, r.pose.degenerate_axes)
        << fmt::format("{:.3f},{:.3f},{:.3f},{:.3f},{:.3f},{:.3f},{:.3f},{:.3f},{:.3f},{:.3f},", r.labels_ms,
                       o.filter_ms, o.features_ms, o.association_ms, o.solve_ms, o.degeneracy_ms, o.deskew_ms,
                       o.pose_ms, o.reference_ms, o.total_ms)
        << fmt::format("{:.3f},{:.3f},{:.3f},{:.3f},{:.3f},{:.3f},{:.3f},{:.3f},{:.3f},", t.visibility_ms,
                       t.prepare_ms, t.downsample_ms, t.association_ms, t.solve_ms, t.degeneracy_ms, t.filter_ms,
                       t.insert_ms, t.total_ms)
        << fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", r.filter.kept, r.edges, r.planes,
                       r.odometry_correspondences.total(), map.correspondences.total(), map.map.edges, map.map.planes,
                       map.map.cubes, map.dynamic.seen_through, map.dynamic.label_conflicts, map.dynamic.deleted,
                       map.dynamic.movable_held, map.dynamic.pending_confirmed, map.dynamic.pending_rejected,
                       r.odometry_rounds);
  }
  if (!out) throw std::runtime_error(path.string() + ": write failed");
}

void RunReport::write(const std::filesystem::path& dir, const std::optional<Eigen::Isometry3d>& T_cam_lidar,
                      const RunSummary& summary) const {
  trajectory::Trajectory published = make_trajectory();
  for (const auto& r : results_) published.poses.push_back({r.pose.sensor_stamp_ns, r.pose.T_world_lidar});
  trajectory::Trajectory mapped = make_trajectory();
  for (const auto& m : reports_) mapped.poses.push_back({m.scan_end_stamp_ns, m.T_world_lidar});
  const auto strictly_increasing = [](const trajectory::Trajectory& t) {
    for (std::size_t i = 1; i < t.poses.size(); ++i) {
      if (t.poses[i].stamp_ns <= t.poses[i - 1].stamp_ns) return false;
    }
    return true;
  };
  for (const auto& [trajectory, name] : {std::pair{&published, "poses"}, std::pair{&mapped, "mapped"}}) {
    if (trajectory->empty()) continue;
    if (strictly_increasing(*trajectory)) {
      trajectory::write_tum(*trajectory, dir / (std::string(name) + ".tum"));
    } else {
      std::fprintf(stderr, "saloam-run: warning: %s stamps do not increase; no %s.tum\n", name, name);
    }
    if (T_cam_lidar) {
      trajectory::write_kitti_poses(trajectory::to_frame(*trajectory, trajectory::SensorFrame::kCamera, *T_cam_lidar),
                                    dir / (std::string(name) + "_kitti.txt"));
    }
  }
  write_timings(dir / "timings.csv");

  // Per-stage figures.
  std::vector<std::pair<std::string, std::vector<double>>> stages = {
      {"labels", {}},          {"filter", {}},      {"features", {}},        {"odometry_pose", {}},
      {"odometry", {}},        {"map_visibility", {}}, {"map_prepare", {}},  {"map_association", {}},
      {"map_solve", {}},       {"map_filter", {}},  {"map_insert", {}},      {"mapping", {}}};
  for (const auto& r : results_) {
    stages[0].second.push_back(r.labels_ms);
    stages[1].second.push_back(r.odometry_timings.filter_ms);
    stages[2].second.push_back(r.odometry_timings.features_ms);
    stages[3].second.push_back(r.odometry_timings.pose_ms);
    stages[4].second.push_back(r.odometry_timings.total_ms);
  }
  for (const auto& m : reports_) {
    stages[5].second.push_back(m.timings.visibility_ms);
    stages[6].second.push_back(m.timings.prepare_ms + m.timings.downsample_ms);
    stages[7].second.push_back(m.timings.association_ms);
    stages[8].second.push_back(m.timings.solve_ms + m.timings.degeneracy_ms);
    stages[9].second.push_back(m.timings.filter_ms);
    stages[10].second.push_back(m.timings.insert_ms);
    stages[11].second.push_back(m.timings.total_ms);
  }
  const double scans_per_s = summary.wall_s > 0.0 ? static_cast<double>(results_.size()) / summary.wall_s : 0.0;
  nlohmann::json json;
  json["input"] = summary.input;
  json["mode"] = summary.mode;
  if (!summary.input_warning.empty()) json["input_warning"] = summary.input_warning;
  json["scans"] = results_.size();
  json["mapped"] = reports_.size();
  json["wall_s"] = summary.wall_s;
  json["scans_per_s"] = scans_per_s;
  if (summary.rss_at_500_kb > 0) json["rss_at_500_kb"] = summary.rss_at_500_kb;  // absent: fewer than 500 scans
  json["rss_end_kb"] = summary.rss_end_kb;
  json["map_points"] = summary.map_points;
  if (summary.have_truth) json["ghost_points"] = summary.ghost_points;
  json["input_dropped"] = summary.stats.input_dropped;
  json["mapping_dropped"] = summary.stats.mapping_dropped;
  json["results_dropped"] = summary.stats.results_dropped;
  json["label_failures"] = summary.stats.label_failures;
  const double scans = std::max<double>(1.0, static_cast<double>(results_.size()));
  const double odometry_cpu_ms = 1e3 * summary.stats.odometry_cpu_s / scans;
  const double mapping_cpu_ms = reports_.empty() ? 0.0 : 1e3 * summary.stats.mapping_cpu_s / static_cast<double>(reports_.size());
  const double reader_cpu_ms = 1e3 * summary.reader_cpu_s / scans;
  // The labeller's and mapping's helper threads (and start-up): the rest of the process's CPU.
  const double helper_cpu_ms =
      std::max(0.0, 1e3 * (summary.process_cpu_s - summary.reader_cpu_s - summary.stats.odometry_cpu_s -
                           summary.stats.mapping_cpu_s) / scans);
  // Two free cores: the busiest thread, or the total shared by two cores.
  const double bound =
      std::min(1e3 / std::max({odometry_cpu_ms, mapping_cpu_ms, reader_cpu_ms, 1e-3}),
               2e3 / std::max(odometry_cpu_ms + mapping_cpu_ms + reader_cpu_ms + helper_cpu_ms, 1e-3));
  json["reader_thread_cpu_ms_per_scan"] = reader_cpu_ms;
  json["odometry_thread_cpu_ms_per_scan"] = odometry_cpu_ms;
  json["mapping_thread_cpu_ms_per_scan"] = mapping_cpu_ms;
  json["helper_threads_cpu_ms_per_scan"] = helper_cpu_ms;
  json["cpu_bound_scans_per_s"] = bound;
  std::size_t held = 0, degenerate = 0, lagging = 0;
  for (const auto& r : results_) {
    held += (r.pose.status & kPoseHeld) != 0;
    degenerate += (r.pose.status & kPoseDegenerate) != 0;
    lagging += (r.pose.status & kPoseMappingLagging) != 0;
  }
  json["held_poses"] = held;
  json["degenerate_poses"] = degenerate;
  json["lagging_poses"] = lagging;

  std::printf("saloam-run: %s\n  %s\n", summary.input.c_str(), summary.mode.c_str());
  std::printf("  %zu scans in %.2f s: %.1f scans/s end to end; %zu mapped, %zu held, %zu degenerate, %zu lagging\n",
              results_.size(), summary.wall_s, scans_per_s, reports_.size(), held, degenerate, lagging);
  std::printf("  %s\n", describe_filter(results_, json).c_str());
  if (degenerate * 2 > results_.size()) {
    std::printf("  most poses are degenerate: the scans constrain too few directions (a scene without structure, "
                "or a filter 1 that kept too little: see its gates, filter.min_range_m and max_range_m)\n");
  }
  std::printf("  CPU per scan: reader %.1f ms, odometry thread %.1f ms, mapping thread %.1f ms, helper threads %.1f ms "
              "(bound on two free cores: %.1f scans/s)\n",
              reader_cpu_ms, odometry_cpu_ms, mapping_cpu_ms, helper_cpu_ms, bound);
  std::printf("  %-16s %8s %8s %8s %8s\n", "stage (ms)", "mean", "p50", "p95", "max");
  for (const auto& [name, values] : stages) {
    const Stat s = stat_of(values);
    json["stages_ms"][name] = {{"mean", s.mean}, {"p50", s.p50}, {"p95", s.p95}, {"max", s.max}};
    std::printf("  %-16s %8.2f %8.2f %8.2f %8.2f\n", name.c_str(), s.mean, s.p50, s.p95, s.max);
  }
  if (summary.rss_at_500_kb > 0) {
    const double growth = 100.0 * (static_cast<double>(summary.rss_end_kb) / static_cast<double>(summary.rss_at_500_kb) - 1.0);
    json["rss_growth_percent"] = growth;
    std::printf("  RSS: %.1f MiB at scan 500, %.1f MiB at the end (%+.1f %%)", summary.rss_at_500_kb / 1024.0,
                summary.rss_end_kb / 1024.0, growth);
  } else {
    std::printf("  RSS: %.1f MiB at the end (the growth is measured from scan 500)", summary.rss_end_kb / 1024.0);
  }
  std::printf("\n  map: %zu points", summary.map_points);
  if (summary.have_truth) std::printf(", %zu ghost points of moving objects", summary.ghost_points);
  std::printf("\n");
  std::ofstream out(dir / "summary.json");
  out << json.dump(2) << "\n";
  if (!out) throw std::runtime_error((dir / "summary.json").string() + ": write failed");
}

}  // namespace saloam::run
