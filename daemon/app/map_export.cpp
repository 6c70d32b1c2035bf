#include "daemon/app/map_export.hpp"

#include <chrono>

#include "core/map/map_export.hpp"
#include "daemon/app/atomic_file.hpp"

namespace saloam::app {

MapExportSummary export_map(const pipeline::Pipeline& pipeline, const std::filesystem::path& path,
                            settings::MapFormatChoice format) {
  return export_map(map::collect_points(pipeline.mapping().map()), path, format);
}

MapExportSummary export_map(const std::vector<map::ExportedPoint>& points, const std::filesystem::path& path,
                            settings::MapFormatChoice format) {
  const auto start = std::chrono::steady_clock::now();
  const map::MapFormat file_format = format == settings::MapFormatChoice::kPly ? map::MapFormat::kPly : map::MapFormat::kPcd;
  write_atomically(path, [&](const std::filesystem::path& temporary) { map::write_map(points, temporary, file_format); });
  MapExportSummary summary;
  summary.points = points.size();
  summary.elapsed_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace saloam::app
