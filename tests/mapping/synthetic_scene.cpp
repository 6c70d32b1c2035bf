#include "tests/mapping/synthetic_scene.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "core/semantic/semantic_class.hpp"

namespace saloam::test {
namespace {

constexpr double kNoHit = std::numeric_limits<double>::infinity();

// Slab test: distance along the unit ray to the box, or inf.
double hit_box(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  double t_near = 0.0;
  double t_far = kNoHit;
  for (int a = 0; a < 3; ++a) {
    if (std::fabs(d[a]) < 1e-12) {
      if (o[a] < lo[a] || o[a] > hi[a]) return kNoHit;
      continue;
    }
    double t0 = (lo[a] - o[a]) / d[a];
    double t1 = (hi[a] - o[a]) / d[a];
    if (t0 > t1) std::swap(t0, t1);
    t_near = std::max(t_near, t0);
    t_far = std::min(t_far, t1);
    if (t_near > t_far) return kNoHit;
  }
  return t_near > 1e-6 ? t_near : kNoHit;
}

double hit_pole(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Pole& pole) {
  const Eigen::Vector2d oc(o.x() - pole.center.x(), o.y() - pole.center.y());
  const Eigen::Vector2d dh(d.x(), d.y());
  const double a = dh.squaredNorm();
  if (a < 1e-12) return kNoHit;
  const double b = 2.0 * oc.dot(dh);
  const double c = oc.squaredNorm() - pole.radius_m * pole.radius_m;
  const double disc = b * b - 4.0 * a * c;
  if (disc < 0.0) return kNoHit;
  const double t = (-b - std::sqrt(disc)) / (2.0 * a);
  if (t <= 1e-6) return kNoHit;
  const double z = o.z() + t * d.z();
  return z >= 0.0 && z <= pole.height_m ? t : kNoHit;
}

}  // namespace

Scene Scene::street(double length_m, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Scene scene;
  // A cross street at x in [kCrossStreetBegin, kCrossStreetEnd] and a facade closing the street
  // beyond its end, so that what crosses is seen against something.
  const auto in_cross_street = [](double x0, double x1) { return x1 > kCrossStreetBegin && x0 < kCrossStreetEnd; };
  Box end_facade;
  end_facade.min = Eigen::Vector3d(length_m + 30.0, -40.0, 0.0);
  end_facade.max = Eigen::Vector3d(length_m + 42.0, 40.0, 12.0);
  end_facade.label = semantic::kBuilding;
  scene.boxes.push_back(end_facade);
  for (const double side : {1.0, -1.0}) {
    for (double x = -60.0; x < length_m + 30.0;) {
      const double width = 8.0 + 12.0 * unit(rng);
      const double recess = 3.0 * unit(rng);
      const double height = 6.0 + 10.0 * unit(rng);
      const double near = 11.0 + recess;
      Box b;
      b.min = Eigen::Vector3d(x, side > 0 ? near : -near - 12.0, 0.0);
      b.max = Eigen::Vector3d(x + width, side > 0 ? near + 12.0 : -near, height);
      b.label = semantic::kBuilding;
      if (!in_cross_street(x, x + width)) scene.boxes.push_back(b);
      x += width + (unit(rng) < 0.3 ? 2.0 + 4.0 * unit(rng) : 0.0);
    }
    for (double x = -50.0; x < length_m + 25.0; x += 12.0 + 10.0 * unit(rng)) {
      if (in_cross_street(x, x)) continue;
      scene.poles.push_back({Eigen::Vector2d(x, side * 7.5), 0.15, 6.0, semantic::kPole});
    }
    for (double x = -40.0; x < length_m + 25.0; x += 15.0 + 25.0 * unit(rng)) {
      if (in_cross_street(x, x + 4.5)) continue;
      const double y = side * 5.6;
      Box car;
      car.min = Eigen::Vector3d(x, y - 0.9, 0.2);
      car.max = Eigen::Vector3d(x + 4.5, y + 0.9, 1.6);
      car.label = semantic::make_label(semantic::kCar, static_cast<std::uint16_t>(scene.boxes.size() + 1));
      scene.boxes.push_back(car);
    }
  }
  return scene;
}

void Scene::add_traffic(double ego_speed_mps) {
  const auto mover = [this](const Eigen::Vector3d& min, const Eigen::Vector3d& size, const Eigen::Vector3d& v) {
    const auto instance = static_cast<std::uint16_t>(1000 + movers.size());
    Mover m;
    m.box.min = min;
    m.box.max = min + size;
    m.box.label = semantic::make_label(semantic::kMovingCar, instance);
    m.static_label = semantic::make_label(semantic::kCar, instance);
    m.velocity_mps = v;
    movers.push_back(m);
  };
  const Eigen::Vector3d car(4.5, 1.8, 1.4);
  mover({6.0, -3.4, 0.2}, car, {ego_speed_mps, 0.0, 0.0});           // alongside, ahead-right
  mover({150.0, 2.0, 0.2}, car, {-8.0, 0.0, 0.0});                    // oncoming
  mover({0.5 * (kCrossStreetBegin + kCrossStreetEnd) - 0.9, -30.0, 0.2}, {1.8, 4.5, 1.4}, {0.0, 6.0, 0.0});  // crossing
  mover({25.0, -1.4, 0.2}, car, {ego_speed_mps + 2.0, 0.0, 0.0});    // ahead in lane, faster
}

Eigen::Isometry3d drive_pose(double time_s, double speed_mps, double yaw_rate_radps) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  // Arc of constant curvature: exact integration of x' = v cos(yaw), y' = v sin(yaw).
  const double yaw = yaw_rate_radps * time_s;
  double x = speed_mps * time_s;
  double y = 0.0;
  if (std::fabs(yaw_rate_radps) > 1e-9) {
    x = speed_mps / yaw_rate_radps * std::sin(yaw);
    y = speed_mps / yaw_rate_radps * (1.0 - std::cos(yaw));
  }
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(x, y, 1.73);
  return T;
}

RenderedScan render(const Scene& scene, const Eigen::Isometry3d& T_world_lidar, double time_s, const Sensor& sensor,
                    std::uint64_t sequence, std::mt19937_64* noise) {
  RenderedScan out;
  out.scan.sequence = sequence;
  out.scan.device_stamp_ns = static_cast<std::int64_t>(std::llround(time_s * 1e9));
  std::normal_distribution<double> gauss(0.0, sensor.range_noise_m > 0.0 ? sensor.range_noise_m : 1.0);
  std::vector<Box> movers;
  for (const auto& m : scene.movers) {
    Box b = m.box;
    b.min += m.velocity_mps * time_s;
    b.max += m.velocity_mps * time_s;
    movers.push_back(b);
  }
  const Eigen::Vector3d o = T_world_lidar.translation();
  const Eigen::Matrix3d R = T_world_lidar.rotation();
  std::vector<double> elevations(sensor.rings);
  for (int r = 0; r < sensor.rings; ++r) {
    elevations[r] = (sensor.min_elevation_deg +
                     (sensor.max_elevation_deg - sensor.min_elevation_deg) * r / std::max(1, sensor.rings - 1)) *
                    std::numbers::pi / 180.0;
  }
  for (int step = 0; step < sensor.azimuth_steps; ++step) {
    // Clockwise seen from above, as a Velodyne turns.
    const double azimuth = std::numbers::pi - 2.0 * std::numbers::pi * (step + 0.5) / sensor.azimuth_steps;
    for (int ring = 0; ring < sensor.rings; ++ring) {
      const double e = elevations[ring];
      const Eigen::Vector3d d_lidar(std::cos(e) * std::cos(azimuth), std::cos(e) * std::sin(azimuth), std::sin(e));
      const Eigen::Vector3d d = R * d_lidar;
      double best = kNoHit;
      std::uint32_t truth = 0;
      std::uint32_t without = 0;
      const auto consider = [&](double t, std::uint32_t label, std::uint32_t label_without) {
        if (t < best) {
          best = t;
          truth = label;
          without = label_without;
        }
      };
      if (d.z() < -1e-9) consider(-o.z() / d.z(), scene.ground_label, scene.ground_label);
      for (const auto& b : scene.boxes) consider(hit_box(o, d, b.min, b.max), b.label, b.label);
      for (const auto& p : scene.poles) consider(hit_pole(o, d, p), p.label, p.label);
      for (std::size_t m = 0; m < movers.size(); ++m) {
        consider(hit_box(o, d, movers[m].min, movers[m].max), movers[m].label, scene.movers[m].static_label);
      }
      if (!(best >= sensor.min_range_m && best <= sensor.max_range_m)) continue;
      const double range = best + (noise && sensor.range_noise_m > 0.0 ? gauss(*noise) : 0.0);
      LidarPoint p;
      const Eigen::Vector3d q = range * d_lidar;
      p.x_m = static_cast<float>(q.x());
      p.y_m = static_cast<float>(q.y());
      p.z_m = static_cast<float>(q.z());
      p.range_m = static_cast<float>(range);
      p.intensity = 50.0F;
      double cdeg = -azimuth * 18000.0 / std::numbers::pi;
      if (cdeg < 0.0) cdeg += 36000.0;
      p.azimuth_cdeg = static_cast<std::uint16_t>(std::min(35999.0, std::floor(cdeg)));
      p.ring = static_cast<std::uint8_t>(ring);
      p.laser_id = static_cast<std::uint8_t>(ring);
      out.scan.points.push_back(p);
      out.truth.push_back(truth);
      out.without_motion.push_back(without);
    }
  }
  return out;
}

}  // namespace saloam::test
