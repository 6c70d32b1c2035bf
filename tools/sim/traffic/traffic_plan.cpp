// Vehicles: oncoming traffic, streams in the other lanes, the car alongside, the queue at a
// junction, a leader ahead on the highway; and the checks that keep them apart.

#include "tools/sim/traffic/traffic_plan.hpp"

#include <algorithm>
#include <cmath>

#include "tools/sim/traffic/planner.hpp"
#include "tools/sim/world/plan_support.hpp"

namespace saloam::sim {

namespace traffic {

namespace {

constexpr double kCheckStep_s = 0.2;

plan::Footprint footprint(const Eigen::Isometry3d& T, const Eigen::Vector3d& size, double margin) {
  const Eigen::Vector2d x = T.linear().col(0).head<2>();
  return {T.translation().head<2>(), 0.5 * size.head<2>() + Eigen::Vector2d(margin, margin), std::atan2(x.y(), x.x())};
}

}  // namespace

Planner::Planner(const EgoPath& ego, const StationLine& stations, const RoadNetwork& roads, const WorldPlan& world,
                 const TrafficConfig& config)
    : ego_(ego), stations_(stations), roads_(roads), config_(config), next_instance_(config.first_instance) {
  for (const auto& o : world.objects) {
    if (o.kind == ObjectKind::kParkedVehicle) parked_.add({o.xy, 0.5 * o.size.head<2>(), o.yaw});
  }
}

double Planner::ego_sigma(double t) const {
  const double t0 = ego_.start_s(), t1 = ego_.end_s();
  const double s = stations_.s_at_time(std::clamp(t, t0, t1));
  if (t > t1) return s + (t - t1) * ego_.velocity_world(t1).head<2>().norm();
  if (t < t0) return s - (t0 - t) * ego_.velocity_world(t0).head<2>().norm();
  return s;
}

Lane Planner::lane(double centre_offset, bool reversed) const {
  return make_lane(stations_, roads_, lateral(centre_offset), reversed);
}

ActorModel Planner::vehicle_model(Rng& rng, double truck_share) const {
  if (rng.chance(truck_share)) return ActorModel::kTruck;
  return static_cast<ActorModel>(rng.integer(0, 2));
}

double Planner::headway(Rng& rng, double mean) const {
  // Exponential gaps (Poisson arrivals), at least 1.5 s.
  return std::max(1.5, -std::log(1.0 - rng.uniform()) * mean / std::max(config_.density, 1e-3));
}

std::pair<double, double> Planner::stop_interval(double stop_sigma) const {
  const auto& st = stations_.stations();
  for (std::size_t k = 1; k < st.size(); ++k) {
    if (std::abs(st[k - 1].s_m - stop_sigma) < 1e-6) return {st[k - 1].t_s, st[k].t_s};
  }
  return {-1.0, -1.0};
}

std::pair<double, double> Planner::near_times(double sigma, double reach) const {
  const double length = stations_.length_m();
  const double lo = sigma - reach <= 0.0 ? config_.start_s - 1.0 : ego_time(std::min(sigma - reach, length));
  const double hi = sigma + reach >= length ? config_.end_s + 1.0 : ego_time(std::max(sigma + reach, 0.0));
  return {lo - 5.0, hi + 5.0};
}

bool Planner::add(const GroundPath& path, ActorModel model, const std::string& role,
                  const std::function<double(double)>& s_of_t, Rng& rng, double t_lo, double t_hi) {
  std::vector<double> t, s;
  double first_near = -1.0, last_near = -1.0;
  const double begin = std::max(config_.start_s - 1.0, t_lo), end = std::min(config_.end_s + 1.0, t_hi);
  if (!(end > begin + kProfileStep_s)) return false;
  for (double time = begin; time <= end + 1e-9; time += kProfileStep_s) {
    const double path_s = std::max(s.empty() ? -1e18 : s.back(), s_of_t(time));
    const Eigen::Vector3d p = path.position(path_s);
    if ((p - ego_.pose(time).translation()).head<2>().norm() < kReach_m) {
      if (first_near < 0.0) first_near = time;
      last_near = time;
    }
    t.push_back(time);
    s.push_back(path_s);
  }
  if (first_near < 0.0) return false;
  Actor actor;
  actor.model = model;
  actor.size = typical_size(model);
  const bool person = model == ActorModel::kPedestrian || model == ActorModel::kCyclist;
  (person ? actor.size.z() : actor.size.x()) *= rng.uniform(0.92, 1.06);
  actor.light_paint = rng.chance(0.5);
  actor.role = role;
  actor.path = path;
  actor.profile = SpeedProfile(std::move(t), std::move(s));
  actor.t_begin = first_near;
  actor.t_end = last_near;
  if (!conflict_free(actor)) return false;
  actor.instance = next_instance_++;
  for (double time = actor.t_begin; time <= actor.t_end + 1.0; time += 1.0) {
    const auto second = static_cast<std::size_t>(std::max(0.0, time - config_.start_s));
    if (active_by_second_.size() <= second) active_by_second_.resize(second + 1);
    auto& bucket = active_by_second_[second];
    if (bucket.empty() || bucket.back() != actors_.size()) bucket.push_back(static_cast<std::uint32_t>(actors_.size()));
  }
  actors_.push_back(std::move(actor));
  return true;
}

bool Planner::conflict_free(const Actor& a) const {
  for (double t = a.t_begin; t <= a.t_end + 1e-9; t += kCheckStep_s) {
    const plan::Footprint fa = footprint(a.pose(t), a.size, 0.15);
    if (plan::overlap(fa, footprint(ego_.pose(t), {4.7, 1.9, 1.5}, 0.3)) || !parked_.free(fa)) return false;
    const auto second = static_cast<std::size_t>(std::max(0.0, t - config_.start_s));
    if (second >= active_by_second_.size()) continue;
    for (std::uint32_t i : active_by_second_[second]) {
      const Actor& b = actors_[i];
      if (b.active(t) && plan::overlap(fa, footprint(b.pose(t), b.size, 0.15))) return false;
    }
  }
  return true;
}

void Planner::oncoming(Rng& rng, double headway_s, double v_lo, double v_hi, double truck_share) {
  for (int k = 0; k < profile().lanes_per_direction; ++k) {
    const Lane l = lane(-profile().lane_offset_m(k), true);
    const double v = rng.uniform(v_lo, v_hi);
    for (double t_meet = config_.start_s - 15.0; t_meet < config_.end_s + 15.0; t_meet += headway(rng, headway_s)) {
      const double meet = ego_sigma(t_meet);
      add_on_lane(l, vehicle_model(rng, truck_share), "oncoming", [=](double t) { return meet - v * (t - t_meet); }, rng,
                  t_meet - 60.0, t_meet + 60.0);
    }
  }
}

void Planner::streams(Rng& rng, double headway_m, double v_lo, double v_hi, double truck_share, int skip_lane) {
  const int ego_lane = profile().lanes_per_direction - 1;
  for (int k = 0; k < profile().lanes_per_direction; ++k) {
    if (k == ego_lane || k == skip_lane) continue;
    const Lane l = lane(profile().lane_offset_m(k), false);
    const double v = rng.uniform(v_lo, v_hi);
    const double t0 = config_.start_s;
    const double span = (config_.end_s - t0) * std::max(v, 30.0) + 2.0 * kReach_m;
    for (double s0 = ego_sigma(t0) - span; s0 < ego_sigma(t0) + span; s0 += headway_m * rng.uniform(0.6, 1.6) / std::max(config_.density, 1e-3)) {
      add_on_lane(l, vehicle_model(rng, truck_share), "stream", [=](double t) { return s0 + v * (t - t0); }, rng);
    }
  }
}

void Planner::alongside(Rng& rng) {
  if (!config_.alongside_car || profile().lanes_per_direction < 2) return;
  // One per minute of driving: in each minute, the straightest stretch (up to 8 s) where the
  // ego moves; the car catches up from behind, stays abreast, then pulls ahead.
  const double window = std::min(8.0, config_.end_s - config_.start_s - 3.0);
  if (window < 3.0) return;
  const Lane l = lane(profile().lane_offset_m(profile().lanes_per_direction - 2), false);
  for (double block = config_.start_s; block + window + 1.0 < config_.end_s; block += 60.0) {
    double best_t = -1.0, best_turn = 1e9;
    for (double t = block + 1.0; t + window < std::min(block + 60.0, config_.end_s); t += 0.5) {
      const Eigen::Vector2d h0 = ego_.pose(t).linear().col(0).head<2>().normalized();
      const Eigen::Vector2d h1 = ego_.pose(t + window).linear().col(0).head<2>().normalized();
      const double turn = std::acos(std::clamp(h0.dot(h1), -1.0, 1.0));
      const bool moving = ego_.velocity_world(t).head<2>().norm() > 4.0 && ego_.velocity_world(t + window).head<2>().norm() > 4.0;
      if (moving && turn < best_turn) {
        best_turn = turn;
        best_t = t;
      }
    }
    if (best_t < 0.0) continue;
    const double t_a = best_t, t_b = best_t + window, delta = rng.uniform(-1.0, 1.0), v_rel = 2.5;
    add_on_lane(l, static_cast<ActorModel>(rng.integer(0, 2)), "alongside", [=, this](double t) {
      const double offset = t < t_a ? -v_rel * (t_a - t) : t > t_b ? v_rel * (t - t_b) : 0.0;
      return ego_sigma(t) + delta + offset;
    }, rng, t_a - 70.0, t_b + 70.0);
  }
}

void Planner::queues(Rng& rng) {
  if (!config_.junction_queue) return;
  const Lane l = lane(profile().ego_offset_m(), false);
  for (const Junction& j : roads_.junctions()) {
    if (j.ego_stop_s_m < 0.0) continue;
    const double t_go = stop_interval(j.ego_stop_s_m).second;
    if (t_go < config_.start_s) continue;
    const int n = rng.integer(2, 3);
    for (int i = 1; i <= n; ++i) {
      // Car i waits 7.2 m * i ahead of the ego, leaves 1.4 s * i before it, then repeats
      // the ego's own departure 15 % faster (it never comes closer to the ego).
      const double stop_sigma = j.ego_stop_s_m + 7.2 * i, t_dep = t_go - 1.4 * i, ego_stop = j.ego_stop_s_m;
      add_on_lane(l, static_cast<ActorModel>(rng.integer(0, 2)), "queue", [=, this](double t) {
        return t <= t_dep ? stop_sigma : stop_sigma + ego_sigma(t_go + 1.15 * (t - t_dep)) - ego_stop;
      }, rng);
    }
  }
}

void Planner::leader(Rng& rng, double time_gap_s, double gap_m) {
  // A vehicle ahead in the ego's lane repeating the ego's motion time_gap_s earlier.
  const Lane l = lane(profile().ego_offset_m(), false);
  add_on_lane(l, vehicle_model(rng, 0.4), "leader", [=, this](double t) { return ego_sigma(t + time_gap_s) + gap_m; }, rng);
}

}  // namespace traffic

std::vector<Actor> plan_traffic(const EgoPath& ego, const StationLine& stations, const RoadNetwork& roads,
                                const WorldPlan& world, const TrafficConfig& config) {
  traffic::Planner planner(ego, stations, roads, world, config);
  if (config.density <= 0.0) return {};
  Rng rng(hash_key(config.seed, 0x7AFF1C));
  const bool highway = roads.config().main_profile.type == SceneType::kHighway;
  // The hard cases first, so that background traffic makes room for them.
  planner.queues(rng);
  planner.alongside(rng);
  if (highway) {
    planner.leader(rng, 2.5, 10.0);
    planner.oncoming(rng, 3.0, 24.0, 34.0, 0.25);
    planner.streams(rng, 70.0, 22.0, 33.0, 0.3, roads.config().main_profile.lanes_per_direction - 2);
  } else {
    // People first: cars that would run into them are the ones dropped.
    if (config.pedestrian_density > 0.0) {
      planner.crossings(rng);
      planner.cyclists(rng);
    }
    planner.oncoming(rng, 6.0, 8.5, 13.5, 0.08);
    if (config.pedestrian_density > 0.0) planner.walkers(rng);
  }
  return planner.take();
}

}  // namespace saloam::sim
