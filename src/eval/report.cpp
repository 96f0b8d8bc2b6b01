#include "aploop/eval/report.hpp"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "aploop/core/error.hpp"
#include "aploop/core/image_io.hpp"
#include "aploop/core/output.hpp"
#include "aploop/core/text.hpp"

namespace aploop::eval {
namespace {

// "Nice" tick step for a range (1, 2 or 5 times a power of ten).
double tick_step(double range, int target) {
  const double raw = range / std::max(1, target);
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * p >= raw) return m * p;
  }
  return 10 * p;
}

// Calls `draw(v)` for each multiple of `step` in [lo, hi], at most 64 times.
// The ticks are counted as integers: stepping a coordinate far from the
// origin (1e9 + 1e-7 == 1e9 in double) never reached the end and hung.
template <class Draw>
void for_each_tick(double lo, double hi, double step, Draw&& draw) {
  if (!(std::isfinite(lo) && std::isfinite(hi) && step > 0 && std::isfinite(step))) return;
  const double first = std::ceil(lo / step), last = std::floor(hi / step);
  if (!(last >= first && last - first <= 64)) return;
  const auto count = static_cast<int>(last - first);
  for (int i = 0; i <= count; ++i) draw((first + i) * step);
}

// A range wide enough to plot: a flat range (one value, or values that differ
// only in their last bits far from the origin) gets a width of at least
// 1e-9 and at least 1e-9 of its magnitude.
void widen_flat_range(double& lo, double& hi) {
  const double min_width = std::max(1e-9, 1e-9 * std::max(std::abs(lo), std::abs(hi)));
  if (hi - lo < min_width) {
    const double mid = 0.5 * (lo + hi);
    lo = mid - std::max(0.5, 0.5 * min_width);
    hi = mid + std::max(0.5, 0.5 * min_width);
  }
}

// Maps data coordinates to a plot area with margins, draws a frame, ticks
// and labels. With `equal` the two axes share one scale (top views).
struct Axes {
  cv::Rect area;
  double x0, x1, y0, y1;
  cv::Point to_px(double x, double y) const {
    return {
        area.x + static_cast<int>(std::lround((x - x0) / (x1 - x0) * area.width)),
        area.y + area.height - static_cast<int>(std::lround((y - y0) / (y1 - y0) * area.height))};
  }
};

Axes draw_axes(cv::Mat& img, double x0, double x1, double y0, double y1, bool equal,
               const std::string& xlabel, const std::string& ylabel, const std::string& title) {
  const int left = 80, right = 20, top = 40, bottom = 60;
  Axes ax;
  ax.area = cv::Rect(left, top, img.cols - left - right, img.rows - top - bottom);
  widen_flat_range(x0, x1);
  widen_flat_range(y0, y1);
  const double px = 0.05 * (x1 - x0), py = 0.05 * (y1 - y0);
  x0 -= px;
  x1 += px;
  y0 -= py;
  y1 += py;
  if (equal) {
    const double sx = (x1 - x0) / ax.area.width, sy = (y1 - y0) / ax.area.height;
    const double s = std::max(sx, sy);
    const double cx = 0.5 * (x0 + x1), cy = 0.5 * (y0 + y1);
    x0 = cx - 0.5 * s * ax.area.width;
    x1 = cx + 0.5 * s * ax.area.width;
    y0 = cy - 0.5 * s * ax.area.height;
    y1 = cy + 0.5 * s * ax.area.height;
  }
  ax.x0 = x0;
  ax.x1 = x1;
  ax.y0 = y0;
  ax.y1 = y1;
  const cv::Scalar grid(225, 225, 225), ink(40, 40, 40);
  const int font = cv::FONT_HERSHEY_SIMPLEX;
  const double sx = tick_step(x1 - x0, 8), sy = tick_step(y1 - y0, 8);
  for_each_tick(x0, x1, sx, [&](double x) {
    const cv::Point p = ax.to_px(x, y0);
    cv::line(img, {p.x, ax.area.y}, {p.x, ax.area.y + ax.area.height}, grid, 1);
    cv::putText(img, format_fixed(std::abs(x) < 1e-12 ? 0.0 : x, sx < 1 ? (sx < 0.1 ? 2 : 1) : 0),
                {p.x - 15, ax.area.y + ax.area.height + 20}, font, 0.45, ink, 1, cv::LINE_AA);
  });
  for_each_tick(y0, y1, sy, [&](double y) {
    const cv::Point p = ax.to_px(x0, y);
    cv::line(img, {ax.area.x, p.y}, {ax.area.x + ax.area.width, p.y}, grid, 1);
    cv::putText(img, format_fixed(std::abs(y) < 1e-12 ? 0.0 : y, sy < 1 ? (sy < 0.1 ? 3 : 2) : 0),
                {8, p.y + 5}, font, 0.45, ink, 1, cv::LINE_AA);
  });
  cv::rectangle(img, ax.area, ink, 1);
  cv::putText(img, xlabel, {ax.area.x + ax.area.width / 2 - 40, img.rows - 15}, font, 0.55, ink, 1,
              cv::LINE_AA);
  cv::putText(img, ylabel, {8, 25}, font, 0.55, ink, 1, cv::LINE_AA);
  cv::putText(img, title, {ax.area.x + 120, 25}, font, 0.6, ink, 1, cv::LINE_AA);
  return ax;
}

void polyline(cv::Mat& img, const Axes& ax, const std::vector<cv::Point2d>& pts,
              const cv::Scalar& colour, int thickness) {
  std::vector<cv::Point> px;
  px.reserve(pts.size());
  for (const auto& p : pts) px.push_back(ax.to_px(p.x, p.y));
  if (px.size() >= 2) cv::polylines(img, px, false, colour, thickness, cv::LINE_AA);
}

void legend(cv::Mat& img, const Axes& ax,
            const std::vector<std::pair<std::string, cv::Scalar>>& items) {
  int y = ax.area.y + 20;
  for (const auto& [label, colour] : items) {
    cv::line(img, {ax.area.x + ax.area.width - 190, y}, {ax.area.x + ax.area.width - 160, y},
             colour, 3);
    cv::putText(img, label, {ax.area.x + ax.area.width - 150, y + 5}, cv::FONT_HERSHEY_SIMPLEX, 0.5,
                {40, 40, 40}, 1, cv::LINE_AA);
    y += 22;
  }
}

}  // namespace

std::string format_summary(const EvalResult& r) {
  std::string s;
  s += "matched poses        " + std::to_string(r.matched) + "\n";
  s += "alignment            " + to_string(r.alignment) + " (scale " + format_fixed(r.scale, 6) +
       ")\n";
  s += "ATE RMSE             " + format_fixed(r.ate_rmse_m, 4) + " m (mean " +
       format_fixed(r.ate_mean_m, 4) + ", median " + format_fixed(r.ate_median_m, 4) + ", max " +
       format_fixed(r.ate_max_m, 4) + ")\n";
  s += "path length          " + format_fixed(r.path_length_m, 3) + " m\n";
  s += "final displacement   " + format_fixed(r.final_displacement_m, 4) + " m (start-aligned; " +
       format_fixed(r.final_displacement_global_m, 4) + " m after global alignment)\n";
  s += "drift                " + format_fixed(r.drift_percent, 3) + " % of the path length\n";
  s += "scale error (Sim3)   " + format_fixed(r.scale_error_percent, 3) + " %\n";
  for (const auto& seg : r.rpe) {
    s += "RPE " + format_fixed(seg.length_m, 2) + " m  " + format_fixed(seg.trans_rmse_m, 4) +
         " m RMSE, " + format_fixed(seg.trans_mean_percent, 3) + " %, " +
         format_fixed(seg.rot_mean_deg, 3) + " deg (" + std::to_string(seg.count) + " segments)\n";
  }
  return s;
}

std::string format_markdown(const EvalResult& r) {
  std::string s = "| metric | value |\n|---|---|\n";
  s += "| matched poses | " + std::to_string(r.matched) + " |\n";
  s += "| alignment | " + to_string(r.alignment) + " |\n";
  s += "| ATE RMSE [m] | " + format_fixed(r.ate_rmse_m, 4) + " |\n";
  s += "| path length [m] | " + format_fixed(r.path_length_m, 3) + " |\n";
  s += "| final displacement [m] | " + format_fixed(r.final_displacement_m, 4) + " |\n";
  s += "| drift [%] | " + format_fixed(r.drift_percent, 3) + " |\n";
  s += "| scale | " + format_fixed(r.scale, 6) + " |\n";
  s += "| scale error [%] | " + format_fixed(r.scale_error_percent, 3) + " |\n";
  if (!r.rpe.empty()) {
    s += "\n| RPE segment [m] | segments | RMSE [m] | mean [%] | rotation [deg] "
         "|\n|---|---|---|---|---|\n";
    for (const auto& seg : r.rpe) {
      s += "| " + format_fixed(seg.length_m, 2) + " | " + std::to_string(seg.count) + " | " +
           format_fixed(seg.trans_rmse_m, 4) + " | " + format_fixed(seg.trans_mean_percent, 3) +
           " | " + format_fixed(seg.rot_mean_deg, 3) + " |\n";
    }
  }
  return s;
}

std::string format_json(const EvalResult& r) {
  nlohmann::json j;
  j["format"] = "aploop-eval-1";
  j["status"] = r.status == EvalStatus::ok ? "ok" : "too_few_matches";
  j["message"] = r.message;
  j["alignment"] = to_string(r.alignment);
  j["matched_poses"] = r.matched;
  j["ate_rmse_m"] = r.ate_rmse_m;
  j["ate_mean_m"] = r.ate_mean_m;
  j["ate_median_m"] = r.ate_median_m;
  j["ate_max_m"] = r.ate_max_m;
  j["final_displacement_m"] = r.final_displacement_m;
  j["final_displacement_global_m"] = r.final_displacement_global_m;
  j["path_length_m"] = r.path_length_m;
  j["drift_percent"] = r.drift_percent;
  j["scale"] = r.scale;
  j["scale_error_percent"] = r.scale_error_percent;
  nlohmann::json rpe = nlohmann::json::array();
  for (const auto& seg : r.rpe) {
    rpe.push_back({{"length_m", seg.length_m},
                   {"segments", seg.count},
                   {"trans_rmse_m", seg.trans_rmse_m},
                   {"trans_mean_percent", seg.trans_mean_percent},
                   {"rot_mean_deg", seg.rot_mean_deg}});
  }
  j["rpe"] = rpe;
  return j.dump(2) + "\n";
}

cv::Mat plot_top_view(const EvalResult& r, int width, int height) {
  cv::Mat img(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  std::vector<cv::Point2d> g, e;
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (std::size_t k = 0; k < r.gt_positions.size(); ++k) {
    g.emplace_back(r.gt_positions[k].x(), r.gt_positions[k].y());
    e.emplace_back(r.est_positions[k].x(), r.est_positions[k].y());
    for (const auto& p : {g.back(), e.back()}) {
      x0 = std::min(x0, p.x);
      x1 = std::max(x1, p.x);
      y0 = std::min(y0, p.y);
      y1 = std::max(y1, p.y);
    }
  }
  if (g.empty()) {
    x0 = y0 = 0;
    x1 = y1 = 1;
  }
  const Axes ax = draw_axes(img, x0, x1, y0, y1, true, "x [m]", "y [m]",
                            "top view, ATE RMSE " + format_fixed(r.ate_rmse_m, 3) + " m (" +
                                to_string(r.alignment) + ")");
  polyline(img, ax, g, {60, 160, 60}, 5);
  polyline(img, ax, e, {40, 40, 220}, 2);
  if (!g.empty()) cv::circle(img, ax.to_px(g.front().x, g.front().y), 6, {0, 0, 0}, 2, cv::LINE_AA);
  legend(img, ax, {{"ground truth", {60, 160, 60}}, {"estimate", {40, 40, 220}}});
  return img;
}

cv::Mat plot_error_over_distance(const EvalResult& r, int width, int height) {
  cv::Mat img(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  std::vector<cv::Point2d> pts;
  double ymax = 0;
  for (std::size_t k = 0; k < r.error_m.size(); ++k) {
    pts.emplace_back(r.distance_m[k], r.error_m[k]);
    ymax = std::max(ymax, r.error_m[k]);
  }
  const double xmax = r.distance_m.empty() ? 1.0 : std::max(r.distance_m.back(), 1e-6);
  const Axes ax =
      draw_axes(img, 0.0, xmax, 0.0, std::max(ymax, 1e-6), false, "distance travelled [m]",
                "position error [m]", "ATE error over distance");
  polyline(img, ax, pts, {40, 40, 220}, 2);
  return img;
}

void write_report(const EvalResult& r, const std::filesystem::path& dir) {
  write_text_atomically(dir / "summary.json", format_json(r));
  write_text_atomically(dir / "summary.md", "# Trajectory evaluation\n\n" + format_markdown(r));
  write_image_in_staged_folder(dir / "top_view.png", plot_top_view(r));
  write_image_in_staged_folder(dir / "error_over_distance.png", plot_error_over_distance(r));
}

void write_report_folder(const EvalResult& r, const std::filesystem::path& dir,
                         const OutputRules& rules) {
  // The whole folder or nothing: a failure (or a kill) while plotting leaves
  // no summary without its plots.
  StagedFolder staged(dir, rules);
  write_report(r, staged.path());
  staged.commit();
}

}  // namespace aploop::eval
