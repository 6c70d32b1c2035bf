#include "core/ground/ground_segmenter.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "core/parallel/counting_sort.hpp"

namespace saloam::ground {
namespace {

void mean_stdev(const std::vector<float>& v, float& mean, float& stdev) {
  mean = 0.0F;
  stdev = 0.0F;
  if (v.empty()) return;
  double s = 0.0;
  for (float x : v) s += x;
  const double m = s / static_cast<double>(v.size());
  double q = 0.0;
  for (float x : v) q += (x - m) * (x - m);
  mean = static_cast<float>(m);
  stdev = v.size() > 1 ? static_cast<float>(std::sqrt(q / static_cast<double>(v.size() - 1))) : 0.0F;
}

GroundReference flat_ground(float sensor_height_m) {
  GroundReference g;
  g.plane.normal = Eigen::Vector3f::UnitZ();
  g.plane.d = sensor_height_m;
  g.plane.mean = Eigen::Vector3f(0.0F, 0.0F, -sensor_height_m);
  g.c = -sensor_height_m;
  return g;
}

GroundReference make_reference(const Plane& plane, const Bin& bin, float max_slope) {
  GroundReference g;
  g.plane = plane;
  g.inner_m = bin.inner_m;
  g.outer_m = bin.outer_m;
  const float nz = std::max(plane.normal.z(), 1e-3F);
  g.a = -plane.normal.x() / nz;
  g.b = -plane.normal.y() / nz;
  const float slope = std::hypot(g.a, g.b);
  if (slope > max_slope) {
    g.a *= max_slope / slope;
    g.b *= max_slope / slope;
  }
  g.c = plane.mean.z() - g.a * plane.mean.x() - g.b * plane.mean.y();
  return g;
}

}  // namespace

bool is_accepted(BinState s) { return s == BinState::kGround || s == BinState::kReverted; }

GroundSegmenter::GroundSegmenter(const GroundConfig& config, parallel::HelperThread* helper)
    : config_(config), helper_(helper), zones_(config.zones) {
  if (config.min_bin_points < 3 || config.seed_points < 1 || config.fit_iterations < 1) {
    throw std::invalid_argument("ground: min_bin_points >= 3, seed_points >= 1 and fit_iterations >= 1 are required");
  }
  if (config.elevation_rings < 0 || config.elevation_rings > 4) {
    throw std::invalid_argument("ground: elevation_rings must be 0..4, not " + std::to_string(config.elevation_rings));
  }
}

// Seeds by z, as Patchwork++ does. (Seeds by height above the inner ring's plane follow long
// slopes better on synthetic ground but cost 0.05-0.1 F1 on the real KITTI scans.)
float GroundSegmenter::seed_height(const range_image::RangeImage& image, std::span<const std::uint32_t> points,
                                   std::vector<float>& z) const {
  z.resize(points.size());
  for (std::size_t k = 0; k < points.size(); ++k) z[k] = image.z(points[k]);
  if (z.empty()) return std::numeric_limits<float>::quiet_NaN();
  const std::size_t k = std::min<std::size_t>(static_cast<std::size_t>(config_.seed_points), z.size());
  std::nth_element(z.begin(), z.begin() + static_cast<std::ptrdiff_t>(k - 1), z.end());
  double sum = 0.0;
  for (std::size_t j = 0; j < k; ++j) sum += z[j];
  return static_cast<float>(sum / static_cast<double>(k));
}

void GroundSegmenter::fit_bin(const range_image::RangeImage& image, int bin, const GroundReference& prior,
                              FitScratch& scratch, BinFit& fit) const {
  std::vector<std::uint32_t>& candidates = scratch.candidates;
  const std::span<const std::uint32_t> points(bin_points_.data() + bin_begin_[bin], bin_begin_[bin + 1] - bin_begin_[bin]);
  const int zone = zones_.bin(bin).zone;
  fit.valid = false;
  fit.inliers.clear();
  // Returns far below the ground of the inner ring are reflections: never seeds nor ground.
  // Written by index, as the inliers below (so that the loop makes no call).
  candidates.resize(points.size());
  std::size_t kept = 0;
  for (std::uint32_t i : points) {
    const float floor_z = prior.height_at(image.x(i), image.y(i), image.range_xy(i)) - config_.seed_floor_m -
                          config_.seed_floor_per_m * image.range_xy(i);
    if (image.z(i) >= floor_z) candidates[kept++] = i;
  }
  candidates.resize(kept);

  // R-VPF: near the sensor the lowest points of a bin can be the foot of a wall; peel off
  // vertical planes found among them before fitting the ground.
  if (zone == 0) {
    for (int it = 0; it < config_.fit_iterations; ++it) {
      const float h = seed_height(image, candidates, scratch.z);
      if (std::isnan(h)) break;
      Moments m;
      for (std::uint32_t i : candidates) {
        if (image.z(i) < h + config_.wall_seed_height_m) {
          m.add(image.x(i), image.y(i), image.z(i));
        }
      }
      if (m.n < 3.0) break;
      const Plane wall = fit_plane(m);
      if (wall.normal.z() >= config_.min_uprightness) break;
      scratch.kept.resize(candidates.size());
      std::size_t off_wall = 0;
      for (std::uint32_t i : candidates) {
        if (std::fabs(wall.signed_distance(image.x(i), image.y(i), image.z(i))) >= config_.wall_inlier_distance_m) {
          scratch.kept[off_wall++] = i;
        }
      }
      scratch.kept.resize(off_wall);
      candidates.swap(scratch.kept);
    }
  }

  // R-GPF: seed plane from the lowest points, then grow it over the inliers.
  const float h = seed_height(image, candidates, scratch.z);
  if (std::isnan(h)) return;
  Moments seeds;
  for (std::uint32_t i : candidates) {
    const float z = image.z(i);
    if (z < h + config_.seed_height_m) {
      seeds.add(image.x(i), image.y(i), z);
    }
  }
  if (seeds.n < 3.0) return;
  Plane plane = fit_plane(seeds);
  for (int it = 0; it < config_.fit_iterations; ++it) {
    Moments m;
    // Inliers written by index, not pushed: with no call in the loop the compiler keeps the
    // image's arrays and the moments' sums in registers (a push_back may allocate, so they went
    // to memory and back for every point).
    fit.inliers.resize(candidates.size());
    std::uint32_t* const inliers = fit.inliers.data();
    std::size_t count = 0;
    for (std::uint32_t i : candidates) {
      if (plane.signed_distance(image.x(i), image.y(i), image.z(i)) < config_.inlier_distance_m) {
        m.add(image.x(i), image.y(i), image.z(i));
        inliers[count++] = i;
      }
    }
    fit.inliers.resize(count);
    if (m.n < 3.0) break;
    plane = fit_plane(m);
  }
  fit.plane = plane;
  fit.valid = true;
}

void GroundSegmenter::segment(const range_image::RangeImage& image, GroundResult& out) {
  const std::size_t n = image.point_count();
  const int bins = zones_.bin_count();
  out.ground.assign(n, 0);
  out.height_m.assign(n, 0.0F);
  out.bin_plane.assign(static_cast<std::size_t>(bins), Plane{});
  out.bin_state.assign(static_cast<std::size_t>(bins), BinState::kEmpty);
  out.reference.assign(static_cast<std::size_t>(bins), flat_ground(config_.sensor_height_m));

  // Counting sort of the points into their bins, in range-image order (deterministic), in
  // halves of that order.
  const std::span<const std::uint32_t> order = image.order();
  bin_of_.assign(n, -1);
  bin_points_.resize(order.size());  // room for every point; trimmed to those in a bin below
  parallel::counting_sort_in_halves(
      helper_, order.size(), static_cast<std::size_t>(bins), bin_cursor_, bin_begin_,
      [&](std::size_t begin, std::size_t end, std::vector<std::uint32_t>& counts) {
        for (std::size_t k = begin; k < end; ++k) {
          const std::uint32_t i = order[k];
          const int b = zones_.bin_of(image.range_xy(i), image.azimuth(i));
          bin_of_[i] = b;
          if (b >= 0) ++counts[static_cast<std::size_t>(b)];
        }
      },
      [&](std::size_t begin, std::size_t end, std::vector<std::uint32_t>& cursor) {
        for (std::size_t k = begin; k < end; ++k) {
          const std::uint32_t i = order[k];
          if (bin_of_[i] >= 0) bin_points_[cursor[static_cast<std::size_t>(bin_of_[i])]++] = i;
        }
      });
  bin_points_.resize(bin_begin_[static_cast<std::size_t>(bins)]);

  std::vector<float> ring_flatness;
  for (int k = 0; k < zones_.concentric_ring_count(); ++k) {
    const int first = zones_.ring_first_bin(k);
    const int sectors = zones_.ring_sectors(k);
    if (static_cast<int>(ring_fits_.size()) < sectors) ring_fits_.resize(static_cast<std::size_t>(sectors));
    const bool checked = k < config_.elevation_rings;
    ring_flatness.clear();
    std::vector<int> elevated;
    // A bin's fit reads only the references of the ring inside: the ring's sectors in halves.
    const auto fit_sectors = [&](int begin, int end, FitScratch& scratch) {
      for (int s = begin; s < end; ++s) {
        const int b = first + s;
        BinFit& fit = ring_fits_[static_cast<std::size_t>(s)];
        fit.valid = false;
        if (bin_begin_[b + 1] - bin_begin_[b] < static_cast<std::uint32_t>(config_.min_bin_points)) continue;
        const int inner = zones_.inner_neighbour(b);
        fit_bin(image, b, out.reference[static_cast<std::size_t>(inner >= 0 ? inner : b)], scratch, fit);
      }
    };
    // Split where half of the ring's points lie: a scan labelled in parts (core/labeller's
    // SectorLabelling) fills only the sectors of its arc, which a split at half of the
    // sectors would hand to one thread.
    const std::uint32_t ring_points = bin_begin_[first + sectors] - bin_begin_[first];
    int split = 0;
    while (split < sectors && 2 * (bin_begin_[first + split] - bin_begin_[first]) < ring_points) ++split;
    parallel::fork_join(
        helper_, [&] { fit_sectors(0, split, here_); }, [&] { fit_sectors(split, sectors, helper_scratch_); });
    for (int s = 0; s < sectors; ++s) {
      const int b = first + s;
      const BinFit& fit = ring_fits_[static_cast<std::size_t>(s)];
      const std::uint32_t count = bin_begin_[b + 1] - bin_begin_[b];
      BinState& state = out.bin_state[static_cast<std::size_t>(b)];
      if (count == 0) continue;
      state = BinState::kSparse;
      if (!fit.valid) continue;
      const Plane& p = fit.plane;
      out.bin_plane[static_cast<std::size_t>(b)] = p;
      const bool upright = p.normal.z() > config_.min_uprightness;
      const bool below_sensor = p.d > 0.0F;  // the sensor origin is above the plane
      const bool low = checked && p.mean.z() < -config_.sensor_height_m + config_.max_elevation_m[k];
      const bool flat = checked && p.eigenvalues[0] < config_.max_flatness_m2[k];
      if (upright && low && checked) ring_flatness.push_back(p.eigenvalues[0]);
      if (!upright) {
        state = BinState::kNotUpright;
      } else if (!checked) {
        state = BinState::kGround;
      } else if (!below_sensor) {
        state = BinState::kAbove;
      } else if (low || flat) {
        state = BinState::kGround;
      } else {
        state = BinState::kElevated;
        elevated.push_back(s);
      }
    }
    // Revert elevated bins that are as flat as this ring's ground (a raised but level area).
    if (!elevated.empty()) {
      float mean = 0.0F, stdev = 0.0F;
      mean_stdev(ring_flatness, mean, stdev);
      const float mu = mean + config_.revert_sigmas * stdev;
      for (int s : elevated) {
        const BinFit& fit = ring_fits_[static_cast<std::size_t>(s)];
        const Plane& p = fit.plane;
        float prob = mu > 0.0F ? 1.0F / (1.0F + std::exp((p.eigenvalues[0] - mu) / (mu / 10.0F))) : 0.0F;
        if (static_cast<int>(fit.inliers.size()) > config_.revert_dense_points &&
            p.eigenvalues[0] < config_.inlier_distance_m * config_.inlier_distance_m) {
          prob = 1.0F;
        }
        const float line = p.eigenvalues[1] > 0.0F ? p.eigenvalues[2] / p.eigenvalues[1] : 1e30F;
        if (line > config_.max_line_ratio) prob = 0.0F;
        if (prob > 0.5F) out.bin_state[static_cast<std::size_t>(first + s)] = BinState::kReverted;
      }
    }
    for (int s = 0; s < sectors; ++s) {
      const int b = first + s;
      const BinFit& fit = ring_fits_[static_cast<std::size_t>(s)];
      if (!is_accepted(out.bin_state[static_cast<std::size_t>(b)])) continue;
      for (std::uint32_t i : fit.inliers) out.ground[i] = 1;
      out.reference[static_cast<std::size_t>(b)] = make_reference(fit.plane, zones_.bin(b), config_.max_extrapolated_slope);
    }
    // A bin without ground of its own (a car's shadow, a hedge) borrows the ground of an
    // accepted neighbour in its ring, else of the bin inside it.
    for (int s = 0; s < sectors; ++s) {
      const int b = first + s;
      if (is_accepted(out.bin_state[static_cast<std::size_t>(b)])) continue;
      int donor = -1;
      for (int step = 1; step <= config_.reference_sector_reach && donor < 0; ++step) {
        for (const int side : {s - step, s + step}) {
          const int nb = first + (side + sectors) % sectors;
          // Only a level neighbour: a steep accepted patch (a verge, a ramp) says little here.
          const GroundReference& r = out.reference[static_cast<std::size_t>(nb)];
          if (is_accepted(out.bin_state[static_cast<std::size_t>(nb)]) &&
              std::hypot(r.plane.normal.x(), r.plane.normal.y()) < config_.max_extrapolated_slope * r.plane.normal.z()) {
            donor = nb;
            break;
          }
        }
      }
      if (donor < 0) donor = zones_.inner_neighbour(b);
      if (donor >= 0) out.reference[static_cast<std::size_t>(b)] = out.reference[static_cast<std::size_t>(donor)];
    }
  }

  // Heights above the local ground: the bin's reference plane; near the sensor the flat
  // plane at -sensor height; beyond the zones the outermost ring's plane.
  const GroundReference near_ground = flat_ground(config_.sensor_height_m);
  const int last_ring = zones_.concentric_ring_count() - 1;
  const int last_sectors = zones_.ring_sectors(last_ring);
  parallel::for_halves(helper_, order.size(), [&](std::size_t begin, std::size_t end) {
    for (std::size_t k = begin; k < end; ++k) {
      const std::uint32_t i = order[k];
      const float x = image.x(i), y = image.y(i), z = image.z(i);
      int b = bin_of_[i];
      if (b < 0 && image.range_xy(i) > config_.zones.min_range_m) {
        const int s = std::min(static_cast<int>(image.azimuth(i) * static_cast<float>(last_sectors) / 6.2831853F), last_sectors - 1);
        b = zones_.ring_first_bin(last_ring) + s;
      }
      const GroundReference& ref = b >= 0 ? out.reference[static_cast<std::size_t>(b)] : near_ground;
      out.height_m[i] = z - ref.height_at(x, y, image.range_xy(i));
    }
  });
}

}  // namespace saloam::ground
