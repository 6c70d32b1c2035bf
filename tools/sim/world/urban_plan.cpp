// Urban objects along every road line: parked vehicles in the parking lanes, street lights,
// signs and traffic lights at the curb, trees in the sidewalk, buildings (rows or detached)
// behind the sidewalk with fences and hedges in the gaps, and parks with trees.

#include <algorithm>
#include <cmath>

#include "tools/sim/world/plan_support.hpp"
#include "tools/sim/world/planners.hpp"
#include "tools/sim/world/random.hpp"

namespace saloam::sim {

namespace {

using plan::Footprint;

struct SidePlanner {
  const RoadNetwork& roads;
  const RoadLine& line;
  const WorldPlanConfig& config;
  int side;  // -1 right of the line, +1 left
  Rng& rng;
  plan::Occupancy& occupancy;
  WorldPlan& out;

  double s_begin() const { return line.samples.front().s_m; }
  double s_end() const { return line.samples.back().s_m; }
  std::array<double, RoadProfile::kBands - 1> b() const { return line.profile.boundaries(); }
  // Yaw whose local +y axis points away from the road on this side.
  double away_yaw(double s) const { return plan::heading(line, s) + (side > 0 ? 0.0 : M_PI); }

  PlacedObject& add(ObjectKind kind, const Eigen::Vector2d& xy, double yaw, const Eigen::Vector3d& size) {
    return plan::add_object(out, roads, kind, xy, xy, yaw, size, rng.bits());
  }

  bool point_free(const Eigen::Vector2d& xy, double half, int band) {
    const Footprint f{xy, {half, half}, 0.0};
    if (!plan::footprint_in_band(roads, f, band) || !occupancy.free(f)) return false;
    occupancy.add(f);
    return true;
  }

  void parked_vehicles() {
    if (line.profile.parking_width_m <= 0.0) return;
    const double d = side * (b()[0] + 0.5 * line.profile.parking_width_m);
    for (double s = s_begin() + rng.uniform(0.0, 6.0); s < s_end();) {
      if (rng.chance(std::min(0.9, 0.55 / std::max(config.parked_density, 0.05)))) {
        s += rng.uniform(6.0, 25.0);  // an empty stretch, a driveway
        continue;
      }
      const int model = rng.chance(0.07) ? 3 : rng.integer(0, 2);
      const Eigen::Vector3d size = model == 3 ? Eigen::Vector3d(rng.uniform(6.5, 8.5), 2.35, rng.uniform(2.9, 3.4))
                                   : model == 2 ? Eigen::Vector3d(rng.uniform(4.5, 4.9), 1.86, rng.uniform(1.65, 1.8))
                                                : Eigen::Vector3d(rng.uniform(3.9, 4.7), rng.uniform(1.72, 1.82), rng.uniform(1.42, 1.52));
      const double s_c = s + 0.5 * size.x();
      const Eigen::Vector2d xy = plan::place(line, s_c, d + rng.uniform(-0.12, 0.12));
      // Parked in the direction of travel of that side (right-hand traffic).
      const double yaw = plan::heading(line, s_c) + (side > 0 ? M_PI : 0.0) + rng.normal(0.0, 0.015);
      const Footprint f{xy, {0.5 * size.x(), 0.5 * size.y()}, yaw};
      const Footprint inner{xy, {0.5 * size.x() - 0.2, 0.5 * size.y() - 0.2}, yaw};
      if (plan::footprint_in_band(roads, inner, 1, &line) && plan::distance_to_junction(roads, xy) > 16.0 &&
          occupancy.free(f)) {
        occupancy.add(f);
        PlacedObject& o = add(ObjectKind::kParkedVehicle, xy, yaw, size);
        o.variant = static_cast<std::uint8_t>(model);
        o.instance = out.next_instance++;
      }
      s += size.x() + rng.uniform(0.7, 3.0);
    }
  }

  void street_furniture() {
    const double d_curb = side * (b()[1] + 0.45);
    for (double s = s_begin() + rng.uniform(4.0, 30.0); s < s_end(); s += rng.uniform(25.0, 36.0)) {
      const Eigen::Vector2d xy = plan::place(line, s, d_curb);
      if (!point_free(xy, 0.3, 2)) continue;
      // The arm reaches over the road.
      add(ObjectKind::kStreetLight, xy, plan::heading(line, s) + (side < 0 ? M_PI_2 : -M_PI_2),
          {0.0, 0.0, rng.uniform(7.0, 9.0)});
    }
    for (double s = s_begin() + rng.uniform(10.0, 60.0); s < s_end(); s += rng.uniform(40.0, 100.0)) {
      const Eigen::Vector2d xy = plan::place(line, s, d_curb);
      if (!point_free(xy, 0.3, 2)) continue;
      // Faces the traffic that drives on this side.
      const double facing = plan::heading(line, s) + (side < 0 ? M_PI : 0.0);
      PlacedObject& o = add(ObjectKind::kSignPost, xy, facing, {rng.uniform(0.6, 0.9), 0.0, rng.uniform(2.4, 3.1)});
      o.variant = static_cast<std::uint8_t>(rng.integer(0, 2));
    }
    if (!line.ego_path) return;
    for (const auto& junction : roads.junctions()) {
      const double s = junction.s_m + (side < 0 ? -13.0 : 13.0);
      if (s < s_begin() || s > s_end()) continue;
      const Eigen::Vector2d xy = plan::place(line, s, d_curb);
      if (!point_free(xy, 0.3, 2)) continue;
      add(ObjectKind::kTrafficLight, xy, plan::heading(line, s) + (side < 0 ? M_PI : 0.0), {0.0, 0.0, rng.uniform(3.6, 4.2)});
    }
  }

  bool tree_at(const Eigen::Vector2d& xy, int band, double scale) {
    if (plan::distance_to_junction(roads, xy) < 12.0) return false;
    const Footprint f{xy, {1.1, 1.1}, 0.0};
    if (!plan::footprint_in_band(roads, Footprint{xy, {0.4, 0.4}, 0.0}, band) || !occupancy.free(f)) return false;
    occupancy.add(f);
    const double height = scale * rng.uniform(6.0, 12.0);
    PlacedObject& o = add(ObjectKind::kTree, xy, rng.uniform(0.0, 2.0 * M_PI),
                          {std::min(0.4 * height, rng.uniform(2.0, 3.6)), rng.uniform(0.12, 0.24), height});
    o.variant = static_cast<std::uint8_t>(rng.integer(0, 3));
    return true;
  }

  void sidewalk_trees() {
    const double d = side * (b()[1] + 0.62 * line.profile.sidewalk_width_m);
    for (double stretch = s_begin(); stretch < s_end();) {
      const double length = rng.uniform(60.0, 160.0);
      if (rng.chance(std::min(0.95, 0.7 * config.tree_density))) {
        for (double s = stretch + rng.uniform(2.0, 8.0); s < std::min(stretch + length, s_end()); s += rng.uniform(7.0, 11.0)) {
          tree_at(plan::place(line, s, d), 2, 1.0);
        }
      }
      stretch += length;
    }
  }

  void linear(ObjectKind kind, double s_a, double s_b, double d, const Eigen::Vector3d& size, std::uint8_t variant) {
    // Pieces of at most 8 m follow the curve of the road.
    const int pieces = std::max(1, static_cast<int>(std::ceil((s_b - s_a) / 8.0)));
    for (int i = 0; i < pieces; ++i) {
      const double sa = s_a + (s_b - s_a) * i / pieces, sb = s_a + (s_b - s_a) * (i + 1) / pieces;
      const Eigen::Vector2d a = plan::place(line, sa, d), e = plan::place(line, sb, d);
      const Footprint f{0.5 * (a + e), {0.5 * (e - a).norm(), 0.5 * std::max(size.y(), 0.1)}, std::atan2((e - a).y(), (e - a).x())};
      if (!plan::footprint_in_band(roads, f, 3) || !occupancy.free(f)) continue;
      occupancy.add(f);
      plan::add_object(out, roads, kind, a, e, f.yaw, size, rng.bits()).variant = variant;
    }
  }

  void boundary(double s_a, double s_b, double d) {
    if (s_b - s_a < 1.5) return;
    if (rng.chance(0.5)) {
      const auto type = static_cast<std::uint8_t>(rng.integer(0, 2));
      linear(ObjectKind::kFence, s_a, s_b, d, {0.0, 0.06, rng.uniform(1.0, 1.9)}, type);
    } else if (rng.chance(0.5)) {
      linear(ObjectKind::kHedge, s_a, s_b, d + side * 0.4, {0.0, rng.uniform(0.6, 1.0), rng.uniform(0.8, 1.7)}, 0);
    }
  }

  void buildings() {
    const double yard_start = b()[2];
    const double front = side * (yard_start + 0.35);
    for (double stretch = s_begin(); stretch < s_end();) {
      const double length = rng.uniform(80.0, 200.0);
      const double stretch_end = std::min(stretch + length, s_end());
      const double pick = rng.uniform();
      const double open_share = 0.2 / std::max(config.building_density, 0.05);
      if (pick < open_share) {  // a park: trees and hedges
        for (double s = stretch + rng.uniform(3.0, 10.0); s < stretch_end; s += rng.uniform(7.0, 16.0)) {
          tree_at(plan::place(line, s, side * (yard_start + rng.uniform(3.0, 18.0))), 3, 1.1);
        }
        boundary(stretch, stretch_end, front);
      } else {
        const bool row = pick < open_share + 0.35;
        const double setback = row ? rng.uniform(0.3, 1.2) : rng.uniform(2.0, 7.0);
        double previous_end = stretch;
        for (double s = stretch + rng.uniform(0.0, 4.0); s < stretch_end;) {
          const double width = row ? rng.uniform(10.0, 20.0) : rng.uniform(9.0, 16.0);
          const double depth = rng.uniform(9.0, 15.0);
          const int floors = row ? rng.integer(3, 6) : rng.integer(2, 3);
          const double s_c = s + 0.5 * width;
          const double d_c = side * (yard_start + setback + 0.5 * depth);
          const double yaw = away_yaw(s_c);
          const Footprint f{plan::place(line, s_c, d_c), {0.5 * width, 0.5 * depth}, yaw};
          const Footprint probe{f.centre, f.half - Eigen::Vector2d(0.05, 0.05), yaw};
          if (!plan::footprint_in_band(roads, f, 3) || !occupancy.free(probe)) {
            s += 2.5;
            continue;
          }
          occupancy.add(probe);
          const double low = plan::lowest_ground(roads, f) - 0.3;
          PlacedObject& o = add(ObjectKind::kBuilding, f.centre, yaw, {width, depth, floors * 3.0 + rng.uniform(0.4, 1.2)});
          o.size.z() += roads.ground_height_m(f.centre) - low;
          o.base_z = low;
          o.end_z = roads.ground_height_m(plan::place(line, s_c, side * (yard_start + setback - 0.3)));
          o.variant = static_cast<std::uint8_t>(floors);
          if (!row) {
            boundary(previous_end + 0.5, s - 0.5, front);
            // A front garden: a tree or two between the sidewalk and the house.
            if (setback > 3.5 && rng.chance(0.6 * config.tree_density)) {
              const int trees = rng.integer(1, 2);
              for (int k = 0; k < trees; ++k) {
                tree_at(plan::place(line, s + rng.uniform(1.0, width - 1.0), side * (yard_start + rng.uniform(1.2, setback - 1.0))), 3, 0.8);
              }
            }
          }
          previous_end = s + width;
          s += width + (row ? rng.uniform(0.0, 0.4) : rng.uniform(3.0, 10.0));
        }
      }
      stretch += length;
    }
  }
};

}  // namespace

void plan_urban(const RoadNetwork& roads, const WorldPlanConfig& config, plan::Occupancy& occupancy, WorldPlan& out) {
  for (std::size_t i = 0; i < roads.lines().size(); ++i) {
    const RoadLine& line = roads.lines()[i];
    for (int side : {-1, 1}) {
      Rng rng(hash_key(config.seed, 0xC17E, i, static_cast<std::uint64_t>(side + 1)));
      SidePlanner planner{roads, line, config, side, rng, occupancy, out};
      planner.parked_vehicles();
      planner.street_furniture();
      planner.sidewalk_trees();
      planner.buildings();
    }
  }
}

}  // namespace saloam::sim
