#pragma once
// The traffic planner's internals (traffic_plan.cpp: vehicles, people.cpp: pedestrians and
// cyclists). Every candidate actor is simulated over the drive and kept only if it comes
// within reach of the ego and never overlaps the ego or another actor.

#include <functional>
#include <string>
#include <vector>

#include "tools/sim/traffic/lanes.hpp"
#include "tools/sim/traffic/traffic_plan.hpp"
#include "tools/sim/world/plan_support.hpp"
#include "tools/sim/world/random.hpp"

namespace saloam::sim::traffic {

inline constexpr double kReach_m = 160.0;  // actors exist while this close to the ego
inline constexpr double kProfileStep_s = 0.1;

class Planner {
 public:
  Planner(const EgoPath& ego, const StationLine& stations, const RoadNetwork& roads, const WorldPlan& world,
          const TrafficConfig& config);

  std::vector<Actor> take() { return std::move(actors_); }

  // Vehicles (traffic_plan.cpp).
  void oncoming(Rng& rng, double headway_s, double v_lo, double v_hi, double truck_share);
  void streams(Rng& rng, double headway_m, double v_lo, double v_hi, double truck_share, int skip_lane);
  void alongside(Rng& rng);
  void queues(Rng& rng);
  void leader(Rng& rng, double time_gap_s, double gap_m);
  // People (people.cpp).
  void crossings(Rng& rng);
  void walkers(Rng& rng);
  void cyclists(Rng& rng);

 private:
  const RoadProfile& profile() const { return roads_.config().main_profile; }
  /// The ego's arc length at t; beyond the path's ends it goes on at the end speeds, so
  /// that actors repeating the ego's motion later (the queue) do not stop at the path end.
  double ego_sigma(double t) const;
  double ego_time(double sigma) const { return stations_.at(sigma).t_s; }
  /// Lateral offset from the ego lane centre of a place `centre_offset` from the road centre.
  double lateral(double centre_offset) const { return centre_offset - profile().ego_offset_m(); }
  Lane lane(double centre_offset, bool reversed) const;
  /// Time the ego leaves the stop at ego arc length `stop_sigma` (stop interval [first, second]).
  std::pair<double, double> stop_interval(double stop_sigma) const;
  ActorModel vehicle_model(Rng& rng, double truck_share) const;
  double headway(Rng& rng, double mean) const;

  /// Adds an actor on `path` at arc length s(t) if it comes within reach of the ego and
  /// overlaps nobody; returns whether it was kept.
  /// The actor can only come near the ego within [t_lo, t_hi] (a hint that keeps long
  /// drives cheap; the whole drive by default).
  bool add(const GroundPath& path, ActorModel model, const std::string& role, const std::function<double(double)>& s_of_t,
           Rng& rng, double t_lo = -1e300, double t_hi = 1e300);
  bool add_on_lane(const Lane& lane, ActorModel model, const std::string& role,
                   const std::function<double(double)>& sigma_of_t, Rng& rng, double t_lo = -1e300, double t_hi = 1e300) {
    return add(lane.path, model, role, [&](double t) { return lane.path_s(sigma_of_t(t)); }, rng, t_lo, t_hi);
  }
  bool conflict_free(const Actor& actor) const;
  /// Times the ego is within `reach` (along its path) of arc length sigma.
  std::pair<double, double> near_times(double sigma, double reach) const;

  const EgoPath& ego_;
  const StationLine& stations_;
  const RoadNetwork& roads_;
  const TrafficConfig& config_;
  std::vector<Actor> actors_;
  std::vector<std::vector<std::uint32_t>> active_by_second_;  // actors alive in each second of the drive
  plan::Occupancy parked_;                                    // parked vehicles of the world
  std::uint16_t next_instance_;
};

}  // namespace saloam::sim::traffic
