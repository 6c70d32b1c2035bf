#pragma once
// The method's keys (odometry: filter 1, features, frame-to-frame; mapping; the published pose),
// bound to the stages' own config structs like every other section (daemon_config.cpp).

#include "core/odometry/lidar_odometry.hpp"
#include "core/pipeline/pipeline.hpp"
#include "daemon/settings/config_visitor.hpp"

namespace saloam::settings {

void bind_odometry(ConfigVisitor& visitor, odometry::LidarOdometryConfig& config);
/// mapping.enabled and the mapping thread's keys.
void bind_mapping(ConfigVisitor& visitor, pipeline::PipelineConfig& config);
void bind_pose(ConfigVisitor& visitor, pipeline::PoseComposerConfig& config);

}  // namespace saloam::settings
