#include "core/kitti/kitti_scan.hpp"

#include <cmath>
#include <fstream>
#include <numbers>
#include <string>

namespace saloam::kitti {
namespace {

std::string describe(const std::filesystem::path& path) { return "'" + path.string() + "'"; }

template <typename T>
std::vector<T> read_records(const std::filesystem::path& path, const char* what) {
  // A directory opens like a file on Linux, and its "size" is no record count.
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) {
    throw KittiFileError(std::string(what) + " file " + describe(path) + " is a directory");
  }
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw KittiFileError("cannot open " + std::string(what) + " file " + describe(path));
  const std::streamoff end = in.tellg();
  if (end < 0) throw KittiFileError("cannot read the size of " + std::string(what) + " file " + describe(path));
  const auto bytes = static_cast<std::size_t>(end);
  if (bytes % sizeof(T) != 0) {
    throw KittiFileError(std::string(what) + " file " + describe(path) + " has " + std::to_string(bytes) +
                         " bytes, not a multiple of the " + std::to_string(sizeof(T)) + "-byte record");
  }
  std::vector<T> records(bytes / sizeof(T));
  in.seekg(0);
  in.read(reinterpret_cast<char*>(records.data()), static_cast<std::streamsize>(bytes));
  if (!in) throw KittiFileError("cannot read " + std::string(what) + " file " + describe(path));
  return records;
}

template <typename T>
void write_records(const std::filesystem::path& path, const std::vector<T>& records, const char* what) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(records.data()), static_cast<std::streamsize>(records.size() * sizeof(T)));
  out.close();  // a full disk shows only when the buffer is flushed
  if (!out) throw KittiFileError("cannot write " + std::string(what) + " file " + describe(path));
}

double azimuth_deg(const KittiPoint& p) { return std::atan2(p.y_m, p.x_m) * 180.0 / std::numbers::pi; }

}  // namespace

static_assert(sizeof(KittiPoint) == 16, "KITTI .bin records are four float32");

std::vector<KittiPoint> read_velodyne_bin(const std::filesystem::path& path) {
  auto points = read_records<KittiPoint>(path, "KITTI velodyne");
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto& p = points[i];
    if (!std::isfinite(p.x_m) || !std::isfinite(p.y_m) || !std::isfinite(p.z_m) || !std::isfinite(p.remission)) {
      throw KittiFileError("KITTI velodyne file " + describe(path) + ": point " + std::to_string(i) +
                           " is not finite");
    }
  }
  return points;
}

void write_velodyne_bin(const std::filesystem::path& path, const std::vector<KittiPoint>& points) {
  write_records(path, points, "KITTI velodyne");
}

std::vector<std::uint32_t> read_label_file(const std::filesystem::path& path, std::size_t expected_points) {
  auto labels = read_records<std::uint32_t>(path, "SemanticKITTI label");
  if (labels.size() != expected_points) {
    throw KittiFileError("SemanticKITTI label file " + describe(path) + " has " + std::to_string(labels.size()) +
                         " labels for a scan of " + std::to_string(expected_points) + " points");
  }
  return labels;
}

void write_label_file(const std::filesystem::path& path, const std::vector<std::uint32_t>& labels) {
  write_records(path, labels, "SemanticKITTI label");
}

ScanLines split_scan_lines(const std::vector<KittiPoint>& points) {
  ScanLines lines;
  lines.order_index.resize(points.size());
  std::size_t line = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (i > 0) {
      const double before = azimuth_deg(points[i - 1]);
      const double now = azimuth_deg(points[i]);
      if (before > -90.0 && before < 0.0 && now >= 0.0 && now < 90.0) ++line;
    }
    lines.order_index[i] = static_cast<std::uint8_t>(std::min<std::size_t>(line, 255));
  }
  lines.line_count = points.empty() ? 0 : line + 1;
  return lines;
}

Scan to_scan(const std::vector<KittiPoint>& points, std::uint64_t sequence) {
  const ScanLines lines = split_scan_lines(points);
  Scan scan;
  scan.sequence = sequence;
  scan.points.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const KittiPoint& k = points[i];
    LidarPoint p;
    p.x_m = k.x_m;
    p.y_m = k.y_m;
    p.z_m = k.z_m;
    p.range_m = std::sqrt(k.x_m * k.x_m + k.y_m * k.y_m + k.z_m * k.z_m);
    p.intensity = k.remission * 255.0F;
    double clockwise_deg = -azimuth_deg(k);
    if (clockwise_deg < 0.0) clockwise_deg += 360.0;
    p.azimuth_cdeg = static_cast<std::uint16_t>(std::lround(clockwise_deg * 100.0) % 36000);
    p.laser_id = lines.order_index[i];
    p.ring = static_cast<std::uint8_t>(lines.line_count - 1 - lines.order_index[i]);
    scan.points.push_back(p);
  }
  return scan;
}

}  // namespace saloam::kitti
