#include "tools/sim/scene.hpp"

#include <algorithm>
#include <stdexcept>

#include "core/trajectory/kitti_io.hpp"
#include "tools/sim/motion/parametric_path.hpp"
#include "tools/sim/traffic/traffic_plan.hpp"

namespace saloam::sim {

Eigen::Isometry3d kitti_00_tr() {
  // calib.txt of KITTI odometry sequences 00-02, "Tr" (velodyne -> left camera).
  Eigen::Matrix4d m;
  m << 4.276802385584e-04, -9.999672484946e-01, -8.084491683471e-03, -1.198459927713e-02,  //
      -7.210626507497e-03, 8.081198471645e-03, -9.999413164504e-01, -5.403984729748e-02,   //
      9.999738645903e-01, 4.859485810390e-04, -7.206933692422e-03, -2.921968648686e-01,    //
      0, 0, 0, 1;
  Eigen::Isometry3d T(m);
  // Re-orthonormalise the 7-digit rotation.
  T.linear() = Eigen::Quaterniond(T.linear()).normalized().toRotationMatrix();
  return T;
}

std::vector<PoseSample> load_kitti_path(const PathConfig& config) {
  const trajectory::Trajectory camera = trajectory::read_kitti_poses(config.kitti_poses, config.kitti_times);
  const Eigen::Isometry3d tr = config.kitti_calib.empty() ? kitti_00_tr() : trajectory::read_kitti_calib(config.kitti_calib);
  const trajectory::Trajectory lidar = trajectory::to_frame(camera, trajectory::SensorFrame::kLidar, tr);
  const int n = static_cast<int>(lidar.size());
  const int first = config.first_frame, last = config.last_frame < 0 ? n - 1 : config.last_frame;
  if (first < 0 || last >= n || last - first < 1) {
    throw std::invalid_argument(config.kitti_poses.string() + ": frame range " + std::to_string(first) + ".." +
                                std::to_string(last) + " is not inside 0.." + std::to_string(n - 1) + " (need 2 frames or more)");
  }
  std::vector<PoseSample> samples;
  for (int i = first; i <= last; ++i) {
    const auto& pose = lidar.poses[static_cast<std::size_t>(i)];
    const double t = lidar.has_stamps ? trajectory::ns_to_seconds(pose.stamp_ns - lidar.poses[static_cast<std::size_t>(first)].stamp_ns)
                                      : 0.1 * (i - first);
    samples.push_back({t, pose.T_world_sensor});
  }
  return samples;
}

Scene::Scene(const SceneConfig& config) : config_(config) {
  std::vector<PoseSample> samples;
  double mount = config.path.mount_height_m;
  if (!config.path.kitti_poses.empty()) {
    samples = load_kitti_path(config.path);
  } else {
    ParametricPathConfig parametric = path_preset(config.path.preset);
    parametric.mount_height_m = mount;
    if (config.path.preset == "highway") config_.type = SceneType::kHighway;
    samples = generate_parametric_path(parametric);
  }
  path_ = std::make_unique<EgoPath>(std::move(samples));
  end_s_ = config.duration_s > 0.0 ? std::min(path_->end_s(), path_->start_s() + config.duration_s) : path_->end_s();
  stations_ = std::make_unique<StationLine>(*path_, 0.5, mount);

  RoadNetworkConfig roads;
  roads.main_profile = config_.type == SceneType::kHighway ? RoadProfile::highway() : RoadProfile::urban_avenue();
  roads.seed = config.seed;
  if (config_.type == SceneType::kHighway) roads.side_street_spacing_m = 0.0;
  roads_ = std::make_unique<RoadNetwork>(*stations_, roads);

  WorldPlanConfig world;
  world.type = config_.type;
  world.seed = config.seed;
  world.building_density = config.building_density;
  world.tree_density = config.tree_density;
  world.parked_density = config.parked_density;
  plan_ = plan_world(*roads_, world);
  tiles_ = std::make_unique<TiledWorld>(*roads_, plan_);

  TrafficConfig traffic;
  traffic.seed = config.seed;
  traffic.density = config.traffic_density;
  traffic.pedestrian_density = config.pedestrian_density;
  traffic.alongside_car = config.alongside_car;
  traffic.junction_queue = config.junction_queue;
  traffic.start_s = path_->start_s();
  traffic.end_s = end_s_;
  traffic.first_instance = plan_.next_instance;
  actors_ = plan_traffic(*path_, *stations_, *roads_, plan_, traffic);
}

}  // namespace saloam::sim
