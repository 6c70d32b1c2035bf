#include "tools/kitti2pcap/laser_fit.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace saloam::kitti2pcap {

namespace {

constexpr int kLasers = 64;

double angle_deg(const kitti::KittiPoint& p) { return std::atan2(p.y_m, p.x_m) * 180.0 / M_PI; }
double rho(const kitti::KittiPoint& p) { return std::hypot(p.x_m, p.y_m); }

}  // namespace

// z = a rho + b by least squares, refitted twice without points more than 3 sigma (at
// least 2 cm) off the line.
void fit_cone(const std::vector<const kitti::KittiPoint*>& points, LaserFit& out) {
  std::vector<bool> keep(points.size(), true);
  double a = 0.0, b = 0.0, sigma = 1.0;
  for (int round = 0; round < 3; ++round) {
    double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (!keep[i]) continue;
      const double x = rho(*points[i]), y = points[i]->z_m;
      n += 1;
      sx += x;
      sy += y;
      sxx += x * x;
      sxy += x * y;
    }
    const double det = n * sxx - sx * sx;
    if (n < 10 || std::abs(det) < 1e-9) break;
    a = (n * sxy - sx * sy) / det;
    b = (sy - a * sx) / n;
    double sum2 = 0.0;
    std::size_t kept = 0;
    const double c = 1.0 / std::sqrt(1.0 + a * a);
    for (std::size_t i = 0; i < points.size(); ++i) {
      const double e = (points[i]->z_m - a * rho(*points[i]) - b) * c;
      if (keep[i]) {
        sum2 += e * e;
        ++kept;
      }
    }
    sigma = std::sqrt(sum2 / std::max<std::size_t>(kept, 1));
    for (std::size_t i = 0; i < points.size(); ++i) {
      keep[i] = std::abs((points[i]->z_m - a * rho(*points[i]) - b) * c) < std::max(3.0 * sigma, 0.02);
    }
  }
  out.vert_correction_rad = std::atan(a);
  out.vert_offset_m = b * std::cos(out.vert_correction_rad);
  out.rms_residual_m = sigma;
  out.points = points.size();
}

LinedScan split_lines(std::vector<kitti::KittiPoint> points) {
  LinedScan scan;
  const kitti::ScanLines lines = kitti::split_scan_lines(points);
  scan.points = std::move(points);
  scan.line = lines.order_index;
  scan.line_count = lines.line_count;
  return scan;
}

CalibrationFit fit_calibration(const std::vector<LinedScan>& scans) {
  CalibrationFit fit;
  std::vector<std::vector<const kitti::KittiPoint*>> by_line(kLasers);
  std::vector<double> steps;
  for (std::size_t s = 0; s < scans.size(); ++s) {
    if (scans[s].line_count != kLasers) {
      throw std::invalid_argument("scan " + std::to_string(s) + " has " + std::to_string(scans[s].line_count) +
                                  " laser lines, not 64: not an HDL-64E scan in KITTI's laser-by-laser order");
    }
    for (std::size_t i = 0; i < scans[s].points.size(); ++i) {
      by_line[scans[s].line[i]].push_back(&scans[s].points[i]);
      if (i > 0 && scans[s].line[i] == scans[s].line[i - 1]) {
        const double d = angle_deg(scans[s].points[i]) - angle_deg(scans[s].points[i - 1]);
        if (d > 0.0 && d < 0.5) steps.push_back(d);
      }
    }
  }
  if (steps.empty()) throw std::invalid_argument("no consecutive points to measure the firing step");
  std::nth_element(steps.begin(), steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2), steps.end());
  fit.firing_step_deg = steps[steps.size() / 2];
  fit.lasers.resize(kLasers);
  for (int k = 0; k < kLasers; ++k) fit_cone(by_line[static_cast<std::size_t>(k)], fit.lasers[static_cast<std::size_t>(k)]);

  // Rotational phase of each line against line 0, modulo the firing step: for each point,
  // the angle to the nearest point of line 0 in the same scan, as a circular mean.
  const double step = fit.firing_step_deg;
  for (int k = 1; k < kLasers; ++k) {
    double sum_cos = 0.0, sum_sin = 0.0;
    for (const LinedScan& scan : scans) {
      std::vector<double> reference;
      for (std::size_t i = 0; i < scan.points.size(); ++i) {
        if (scan.line[i] == 0) reference.push_back(angle_deg(scan.points[i]));
      }
      std::sort(reference.begin(), reference.end());
      if (reference.empty()) continue;
      for (std::size_t i = 0; i < scan.points.size(); ++i) {
        if (scan.line[i] != k) continue;
        const double a = angle_deg(scan.points[i]);
        const auto it = std::lower_bound(reference.begin(), reference.end(), a);
        double nearest = it == reference.end() ? reference.back() : *it;
        if (it != reference.begin() && std::abs(*(it - 1) - a) < std::abs(nearest - a)) nearest = *(it - 1);
        const double phase = 2.0 * M_PI * (a - nearest) / step;
        sum_cos += std::cos(phase);
        sum_sin += std::sin(phase);
      }
    }
    fit.lasers[static_cast<std::size_t>(k)].rot_correction_rad = std::atan2(sum_sin, sum_cos) / (2.0 * M_PI) * step * M_PI / 180.0;
    fit.lasers[static_cast<std::size_t>(k)].phase_coherence = std::hypot(sum_sin, sum_cos) / static_cast<double>(std::max<std::size_t>(fit.lasers[static_cast<std::size_t>(k)].points, 1));
  }

  velodyne::Calibration& cal = fit.calibration;
  cal.distance_resolution_m = 0.002;
  cal.source = "derived from KITTI scans by saloam-kitti2pcap";
  for (int k = 0; k < kLasers; ++k) {
    const LaserFit& f = fit.lasers[static_cast<std::size_t>(k)];
    velodyne::LaserCalibration l;
    l.laser_id = k;
    l.vert_correction_rad = f.vert_correction_rad;
    l.vert_offset_m = f.vert_offset_m;
    l.rot_correction_rad = f.rot_correction_rad;
    cal.lasers.push_back(l);
  }
  velodyne::finalize_calibration(cal, kLasers);
  return fit;
}

}  // namespace saloam::kitti2pcap
