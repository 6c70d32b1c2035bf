#include "tools/eval/plot.hpp"

#include <cairo.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>

namespace saloam::eval_tool {

namespace {

using Context = cairo_t*;
struct Rgb {
  double r, g, b;
};

// A viridis-like colour map through five anchors, t in [0, 1].
Rgb colour_map(double t) {
  static constexpr std::array<Rgb, 5> kAnchors = {{{0.267, 0.005, 0.329},
                                                   {0.231, 0.322, 0.545},
                                                   {0.129, 0.569, 0.549},
                                                   {0.369, 0.788, 0.384},
                                                   {0.993, 0.906, 0.144}}};
  t = std::clamp(t, 0.0, 1.0) * (kAnchors.size() - 1);
  const auto i = std::min<std::size_t>(static_cast<std::size_t>(t), kAnchors.size() - 2);
  const double f = t - static_cast<double>(i);
  const Rgb& a = kAnchors[i];
  const Rgb& b = kAnchors[i + 1];
  return {a.r + f * (b.r - a.r), a.g + f * (b.g - a.g), a.b + f * (b.b - a.b)};
}

// Tick positions: a 1-2-5 step giving about `count` ticks over [lo, hi].
std::vector<double> nice_ticks(double lo, double hi, int count) {
  const double raw = (hi - lo) / std::max(count, 1);
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  double step = magnitude;
  for (const double m : {1.0, 2.0, 5.0, 10.0}) {
    step = m * magnitude;
    if (step >= raw) break;
  }
  std::vector<double> ticks;
  for (double v = std::ceil(lo / step) * step; v <= hi + 1e-9 * step; v += step)
    ticks.push_back(std::abs(v) < 1e-12 * step ? 0.0 : v);
  return ticks;
}

// A data rectangle drawn into a pixel rectangle (y up).
struct Panel {
  double left_px, top_px, width_px, height_px;
  double x_min, x_max, y_min, y_max;
  double px(double x) const { return left_px + (x - x_min) / (x_max - x_min) * width_px; }
  double py(double y) const { return top_px + height_px - (y - y_min) / (y_max - y_min) * height_px; }
};

void text(Context cr, double x, double y, const std::string& s, double size, double align_x = 0.0,
          double align_y = 0.0) {
  cairo_set_font_size(cr, size);
  cairo_text_extents_t extents;
  cairo_text_extents(cr, s.c_str(), &extents);
  cairo_move_to(cr, x - align_x * extents.width - extents.x_bearing, y + align_y * extents.height);
  cairo_show_text(cr, s.c_str());
}

std::string tick_label(double v) { return fmt::format("{:g}", v); }

void draw_axes(Context cr, const Panel& p, const std::string& x_label, const std::string& y_label) {
  cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
  cairo_set_line_width(cr, 1.0);
  cairo_rectangle(cr, p.left_px, p.top_px, p.width_px, p.height_px);
  cairo_stroke(cr);
  for (const double v : nice_ticks(p.x_min, p.x_max, 8)) {
    const double x = p.px(v);
    cairo_set_source_rgb(cr, 0.9, 0.9, 0.9);
    cairo_move_to(cr, x, p.top_px);
    cairo_line_to(cr, x, p.top_px + p.height_px);
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
    cairo_move_to(cr, x, p.top_px + p.height_px);
    cairo_line_to(cr, x, p.top_px + p.height_px + 6);
    cairo_stroke(cr);
    text(cr, x, p.top_px + p.height_px + 10, tick_label(v), 13, 0.5, 1.0);
  }
  for (const double v : nice_ticks(p.y_min, p.y_max, 8)) {
    const double y = p.py(v);
    cairo_set_source_rgb(cr, 0.9, 0.9, 0.9);
    cairo_move_to(cr, p.left_px, y);
    cairo_line_to(cr, p.left_px + p.width_px, y);
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
    cairo_move_to(cr, p.left_px - 6, y);
    cairo_line_to(cr, p.left_px, y);
    cairo_stroke(cr);
    text(cr, p.left_px - 9, y, tick_label(v), 13, 1.0, 0.5);
  }
  text(cr, p.left_px + 0.5 * p.width_px, p.top_px + p.height_px + 42, x_label, 15, 0.5, 0.0);
  cairo_save(cr);
  cairo_translate(cr, p.left_px - 62, p.top_px + 0.5 * p.height_px);
  cairo_rotate(cr, -M_PI / 2);
  text(cr, 0, 0, y_label, 15, 0.5, 0.0);
  cairo_restore(cr);
}

void legend_line(Context cr, double x, double y, Rgb colour, double width, const std::string& label) {
  cairo_set_source_rgb(cr, colour.r, colour.g, colour.b);
  cairo_set_line_width(cr, width);
  cairo_move_to(cr, x, y);
  cairo_line_to(cr, x + 30, y);
  cairo_stroke(cr);
  cairo_set_source_rgb(cr, 0, 0, 0);
  text(cr, x + 38, y, label, 13, 0.0, 0.5);
}

// A translucent white box at the panel's top left, behind `rows` legend entries 22 px apart.
void legend_box(Context cr, const Panel& p, double width_px, int rows) {
  cairo_set_source_rgba(cr, 1, 1, 1, 0.85);
  cairo_rectangle(cr, p.left_px + 8, p.top_px + 8, width_px, 22.0 * rows + 10);
  cairo_fill(cr);
}

void dot(Context cr, double x, double y, Rgb colour) {
  cairo_set_source_rgb(cr, colour.r, colour.g, colour.b);
  cairo_arc(cr, x, y, 6, 0, 2 * M_PI);
  cairo_fill(cr);
}

// The top-view coordinates of a pose position for the trajectory's frame.
Eigen::Vector2d plane(const Eigen::Vector3d& p, trajectory::SensorFrame frame) {
  return frame == trajectory::SensorFrame::kCamera ? Eigen::Vector2d(p.x(), p.z()) : Eigen::Vector2d(p.x(), p.y());
}

void draw_trajectories(Context cr, const eval::Evaluation& evaluation, const RunInfo& run, double left, double top,
                       double width, double height) {
  const auto frame = evaluation.association.ref.frame;
  const auto& ref = evaluation.association.ref.poses;
  const auto& est = evaluation.est_aligned.poses;
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(1e300), hi = Eigen::Vector2d::Constant(-1e300);
  for (const auto* poses : {&ref, &est}) {
    for (const auto& pose : *poses) {
      const Eigen::Vector2d q = plane(pose.T_world_sensor.translation(), frame);
      lo = lo.cwiseMin(q);
      hi = hi.cwiseMax(q);
    }
  }
  // Equal scale on both axes: widen the narrower data range to the panel's aspect.
  const Eigen::Vector2d centre = 0.5 * (lo + hi);
  double half_w = std::max(0.5 * (hi.x() - lo.x()), 1.0) * 1.05, half_h = std::max(0.5 * (hi.y() - lo.y()), 1.0) * 1.05;
  if (half_w / half_h < width / height) {
    half_w = half_h * width / height;
  } else {
    half_h = half_w * height / width;
  }
  const Panel p{
      left, top, width, height, centre.x() - half_w, centre.x() + half_w, centre.y() - half_h, centre.y() + half_h};
  const bool camera = frame == trajectory::SensorFrame::kCamera;
  draw_axes(cr, p, "x [m]",
            camera ? "z [m]  (camera frame: x right, z forward)" : "y [m]  (LiDAR frame: x forward, y left)");

  cairo_save(cr);
  cairo_rectangle(cr, p.left_px, p.top_px, p.width_px, p.height_px);
  cairo_clip(cr);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_source_rgb(cr, 0.35, 0.35, 0.35);
  cairo_set_line_width(cr, 2.0);
  for (std::size_t i = 0; i < ref.size(); ++i) {
    const Eigen::Vector2d q = plane(ref[i].T_world_sensor.translation(), frame);
    i == 0 ? cairo_move_to(cr, p.px(q.x()), p.py(q.y())) : cairo_line_to(cr, p.px(q.x()), p.py(q.y()));
  }
  cairo_stroke(cr);
  const auto& error = evaluation.ape.translation_error_m;
  const double max_error = std::max(evaluation.ape.translation_m.max, 1e-9);
  cairo_set_line_width(cr, 2.5);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  for (std::size_t i = 1; i < est.size(); ++i) {
    const Eigen::Vector2d a = plane(est[i - 1].T_world_sensor.translation(), frame);
    const Eigen::Vector2d b = plane(est[i].T_world_sensor.translation(), frame);
    const Rgb c = colour_map(0.5 * (error[i - 1] + error[i]) / max_error);
    cairo_set_source_rgb(cr, c.r, c.g, c.b);
    cairo_move_to(cr, p.px(a.x()), p.py(a.y()));
    cairo_line_to(cr, p.px(b.x()), p.py(b.y()));
    cairo_stroke(cr);
  }
  const Eigen::Vector2d start = plane(ref.front().T_world_sensor.translation(), frame);
  const Rgb start_colour{0.85, 0.1, 0.1};
  dot(cr, p.px(start.x()), p.py(start.y()), start_colour);
  cairo_restore(cr);

  legend_box(cr, p, 300, 3);
  legend_line(cr, p.left_px + 16, p.top_px + 22, {0.35, 0.35, 0.35}, 2.0, "reference");
  legend_line(cr, p.left_px + 16, p.top_px + 44, colour_map(0.5), 2.5,
              fmt::format("estimate ({} alignment)", to_string(run.config.alignment)));
  dot(cr, p.left_px + 31, p.top_px + 66, start_colour);
  cairo_set_source_rgb(cr, 0, 0, 0);
  text(cr, p.left_px + 54, p.top_px + 66, "start", 13, 0.0, 0.5);

  // Colour bar to the right of the panel.
  const double bar_x = left + width + 18, bar_w = 18;
  for (int k = 0; k < 200; ++k) {
    const Rgb c = colour_map(k / 199.0);
    cairo_set_source_rgb(cr, c.r, c.g, c.b);
    cairo_rectangle(cr, bar_x, top + height * (1.0 - (k + 1) / 200.0), bar_w, height / 200.0 + 0.5);
    cairo_fill(cr);
  }
  const Panel bar{bar_x, top, bar_w, height, 0.0, 1.0, 0.0, max_error};
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 1.0);
  for (const double v : nice_ticks(0.0, max_error, 6)) {
    cairo_move_to(cr, bar_x + bar_w, bar.py(v));
    cairo_line_to(cr, bar_x + bar_w + 5, bar.py(v));
    cairo_stroke(cr);
    text(cr, bar_x + bar_w + 8, bar.py(v), tick_label(v), 12, 0.0, 0.5);
  }
  text(cr, bar_x, top - 10, "APE [m]", 13, 0.0, 0.0);
}

void draw_error_along_path(Context cr, const eval::Evaluation& evaluation, double left, double top, double width,
                           double height) {
  const std::vector<double> distance_m = trajectory::distances_travelled(evaluation.association.ref);
  const auto& error = evaluation.ape.translation_error_m;
  const double max_error = std::max(evaluation.ape.translation_m.max, 1e-9);
  const Panel p{left, top, width, height, 0.0, std::max(distance_m.back(), 1e-9), 0.0, max_error * 1.08};
  draw_axes(cr, p, "distance travelled along the reference [m]", "APE translation error [m]");
  cairo_save(cr);
  cairo_rectangle(cr, p.left_px, p.top_px, p.width_px, p.height_px);
  cairo_clip(cr);
  cairo_set_source_rgb(cr, 0.12, 0.35, 0.75);
  cairo_set_line_width(cr, 1.5);
  for (std::size_t i = 0; i < error.size(); ++i) {
    i == 0 ? cairo_move_to(cr, p.px(distance_m[i]), p.py(error[i]))
           : cairo_line_to(cr, p.px(distance_m[i]), p.py(error[i]));
  }
  cairo_stroke(cr);
  const double rmse = evaluation.ape.translation_m.rmse;
  cairo_set_source_rgb(cr, 0.85, 0.35, 0.0);
  const double dashes[] = {8.0, 5.0};
  cairo_set_dash(cr, dashes, 2, 0.0);
  cairo_move_to(cr, p.left_px, p.py(rmse));
  cairo_line_to(cr, p.left_px + p.width_px, p.py(rmse));
  cairo_stroke(cr);
  cairo_restore(cr);
  legend_box(cr, p, 260, 2);
  legend_line(cr, p.left_px + 16, p.top_px + 22, {0.12, 0.35, 0.75}, 1.5, "APE translation error");
  legend_line(cr, p.left_px + 16, p.top_px + 44, {0.85, 0.35, 0.0}, 1.5, fmt::format("rmse {:.3f} m", rmse));
}

}  // namespace

void write_plot(const eval::Evaluation& evaluation, const RunInfo& run, const std::filesystem::path& path,
                const PlotConfig& config) {
  if (config.width_px < kMinPlotWidthPx || config.height_px < kMinPlotHeightPx || config.width_px > kMaxPlotSidePx ||
      config.height_px > kMaxPlotSidePx) {
    throw std::runtime_error(fmt::format("{}: plot size {}x{} is not within {}x{} .. {}x{}", path.string(),
                                         config.width_px, config.height_px, kMinPlotWidthPx, kMinPlotHeightPx,
                                         kMaxPlotSidePx, kMaxPlotSidePx));
  }
  std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> surface(
      cairo_image_surface_create(CAIRO_FORMAT_RGB24, config.width_px, config.height_px), cairo_surface_destroy);
  std::unique_ptr<cairo_t, decltype(&cairo_destroy)> context(cairo_create(surface.get()), cairo_destroy);
  Context cr = context.get();
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_source_rgb(cr, 0, 0, 0);
  const double w = config.width_px, h = config.height_px;
  const std::string estimate = std::filesystem::path(run.est_path).filename().string();
  const std::string reference = std::filesystem::path(run.ref_path).filename().string();
  std::string title = fmt::format("{} vs {}: APE rmse {:.3f} m ({} alignment)", estimate, reference,
                                  evaluation.ape.translation_m.rmse, to_string(run.config.alignment));
  if (evaluation.kitti) {
    title += fmt::format(", KITTI t_err {:.3f} %, r_err {:.3f} deg/100 m", evaluation.kitti->t_err_percent,
                         evaluation.kitti->r_err_deg_per_100m);
  }
  text(cr, 0.5 * w, 28, title, 17, 0.5, 0.5);
  const double top = 60, bottom = 70, plot_h = h - top - bottom;
  const double left_w = 0.5 * w - 190;
  draw_trajectories(cr, evaluation, run, 85, top, left_w, plot_h);
  draw_error_along_path(cr, evaluation, 0.5 * w + 80, top, 0.5 * w - 110, plot_h);
  cairo_surface_flush(surface.get());
  if (const cairo_status_t status = cairo_surface_write_to_png(surface.get(), path.c_str());
      status != CAIRO_STATUS_SUCCESS) {
    throw std::runtime_error(
        fmt::format("{}: cannot write the plot: {}", path.string(), cairo_status_to_string(status)));
  }
}

}  // namespace saloam::eval_tool
