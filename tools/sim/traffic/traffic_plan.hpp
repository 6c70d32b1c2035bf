#pragma once
// The road users of a drive, planned once from the seed: oncoming traffic, streams in the
// other lanes, the hard cases for odometry (a car alongside at the ego's speed, a queue
// ahead where the ego stops at a junction, pedestrians crossing in front), pedestrians on
// the sidewalks and cyclists. Every actor is checked against the ego and the others over
// its whole life, so nobody drives through anybody.

#include <cstdint>
#include <vector>

#include "tools/sim/motion/ego_path.hpp"
#include "tools/sim/motion/stations.hpp"
#include "tools/sim/traffic/actor.hpp"
#include "tools/sim/world/road_network.hpp"
#include "tools/sim/world/world_plan.hpp"

namespace saloam::sim {

struct TrafficConfig {
  std::uint64_t seed = 1;
  double density = 1.0;           ///< scales every traffic rate (0 = no traffic)
  double pedestrian_density = 1.0;  ///< scales pedestrians and cyclists
  bool alongside_car = true;      ///< a car in the next lane at the ego's speed for ~8 s
  bool junction_queue = true;     ///< cars queued ahead where the ego stops
  double start_s = 0.0, end_s = 30.0;  ///< drive interval (simulation time)
  std::uint16_t first_instance = 1;    ///< instance ids continue the world's
};

/// `world`: the static world; road users keep clear of its parked vehicles (people cross
/// the road between them).
std::vector<Actor> plan_traffic(const EgoPath& ego, const StationLine& stations, const RoadNetwork& roads,
                                const WorldPlan& world, const TrafficConfig& config);

}  // namespace saloam::sim
