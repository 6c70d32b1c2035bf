#pragma once
// Saving mapping's map atomically in core/map's PCD or PLY: at shutdown (map.save_on_shutdown)
// from the joined pipeline, and on SIGUSR1 from the snapshot the mapping thread takes between
// two scans (Pipeline::request_map_snapshot), written by the supervisor thread.

#include <cstdint>
#include <filesystem>
#include <vector>

#include "core/pipeline/pipeline.hpp"
#include "daemon/settings/daemon_config.hpp"

namespace saloam::app {

struct MapExportSummary {
  std::uint64_t points = 0;
  double elapsed_ms = 0.0;
};

/// Writes the map of a joined pipeline to `path` (temporary file, fsync, rename). Throws
/// std::runtime_error naming the path and the reason.
MapExportSummary export_map(const pipeline::Pipeline& pipeline, const std::filesystem::path& path,
                            settings::MapFormatChoice format);
/// The same for a snapshot's points.
MapExportSummary export_map(const std::vector<map::ExportedPoint>& points, const std::filesystem::path& path,
                            settings::MapFormatChoice format);

}  // namespace saloam::app
