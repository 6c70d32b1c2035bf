#pragma once
// Saving mapping's map (at shutdown, map.save_on_shutdown), atomically, in core/map's PCD or PLY.
// core/pipeline gives the map only once its threads are stopped (Pipeline::mapping() after
// join()): a SIGUSR1 while running is refused until the pipeline offers a snapshot.

#include <cstdint>
#include <filesystem>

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

}  // namespace saloam::app
