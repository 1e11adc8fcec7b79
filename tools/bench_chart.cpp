#include "tools/bench_chart.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "tools/bench_report.hpp"

namespace centrist::tools {
using namespace centrist::pipeline;
namespace {

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

// Tableau-10 colours (BGR), one per stage in pipeline order (eight stages:
// deploy is not decode's colour again).
cv::Scalar stage_colour(BenchStage stage) {
  static const cv::Scalar colours[] = {{180, 119, 31}, {14, 127, 255}, {44, 160, 44},  {40, 39, 214},
                                       {189, 103, 148}, {75, 86, 140}, {194, 119, 227}, {34, 189, 188}};
  return colours[static_cast<std::size_t>(stage) % std::size(colours)];
}

std::string seconds_label(double s) {
  if (s <= 0.0) return "0";
  char buf[32];
  if (s >= 10) std::snprintf(buf, sizeof buf, "%.0f s", s);
  else if (s >= 1) std::snprintf(buf, sizeof buf, "%.1f s", s);
  else if (s >= 1e-3) std::snprintf(buf, sizeof buf, "%.0f ms", s * 1e3);
  else std::snprintf(buf, sizeof buf, "%.2f ms", s * 1e3);
  return buf;
}

// A tick step of 1, 2 or 5 times a power of ten giving about 5 ticks up to max.
double tick_step(double max) {
  const double raw = max / 5.0;
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double m : {1.0, 2.0, 5.0})
    if (m * power >= raw) return m * power;
  return 10.0 * power;
}

void centred_text(cv::Mat3b& image, const std::string& text, int x, int y, double scale, const cv::Scalar& ink,
                  int thickness = 1) {
  int baseline = 0;
  const cv::Size size = cv::getTextSize(text, kFont, scale, thickness, &baseline);
  cv::putText(image, text, {x - size.width / 2, y}, kFont, scale, ink, thickness, cv::LINE_AA);
}

const cv::Scalar kInk(30, 30, 30), kGrey(120, 120, 120), kGrid(225, 225, 225);

// What the chart shows and where: the median of every stage at every
// thread count, the axis, and the pixel layout.
struct ChartLayout {
  std::vector<std::vector<double>> medians;  // [bar][stage]
  std::vector<double> totals;                // per bar
  std::vector<std::string> legend_times;     // per stage: its median at every thread count
  double step = 0.0, axis_max = 0.0;
  int bar_width = 110, gap = 70, left = 100, plot_top = 70, plot_height = 360;
  int times_x = 0, plot_width = 0, width = 0, height = 0, base_y = 0;
  int y_of(double v) const { return base_y - static_cast<int>(std::lround(v / axis_max * plot_height)); }
};

ChartLayout layout_chart(const BenchResult& result, const BenchParams& params) {
  ChartLayout c;
  const std::size_t bars = params.threads.size();
  c.medians.assign(bars, std::vector<double>(result.stages.size(), 0.0));
  c.totals.assign(bars, 0.0);
  for (std::size_t s = 0; s < result.stages.size(); ++s) {
    for (std::size_t b = 0; b < bars && b < result.stages[s].runs.size(); ++b) {
      c.medians[b][s] = spread_of(result.stages[s].runs[b].seconds).median;
      c.totals[b] += c.medians[b][s];
    }
  }
  const double top_value = std::max(*std::max_element(c.totals.begin(), c.totals.end()), 1e-9);
  c.step = tick_step(top_value);
  c.axis_max = std::ceil(top_value / c.step - 1e-9) * c.step;

  // The legend has every stage's times, so that stages too thin to label
  // in the bars still have their numbers.
  c.legend_times.resize(result.stages.size());
  int legend_text = 0, name_width = 0;
  for (std::size_t s = 0; s < result.stages.size(); ++s) {
    int name_baseline = 0;
    name_width = std::max(name_width, cv::getTextSize(to_string(result.stages[s].stage), kFont, 0.5, 1, &name_baseline).width);
    for (std::size_t b = 0; b < bars; ++b) c.legend_times[s] += (b ? " | " : "") + seconds_label(c.medians[b][s]);
    int baseline = 0;
    legend_text = std::max(legend_text, cv::getTextSize(c.legend_times[s], kFont, 0.42, 1, &baseline).width);
  }
  c.times_x = 24 + name_width + 14;  // from the legend's left edge
  const int legend_width = std::max(200, c.times_x + legend_text + 30);
  c.plot_width = static_cast<int>(bars) * (c.bar_width + c.gap);
  c.width = c.left + c.plot_width + legend_width;
  c.height = c.plot_top + c.plot_height + 90;
  c.base_y = c.plot_top + c.plot_height;
  return c;
}

// The y axis with its ticks, grid lines and rotated label.
void draw_axes(cv::Mat3b& image, const ChartLayout& c) {
  for (double v = 0.0; v <= c.axis_max + c.step * 1e-6; v += c.step) {
    const int y = c.y_of(v);
    cv::line(image, {c.left, y}, {c.left + c.plot_width, y}, kGrid, 1);
    cv::line(image, {c.left - 5, y}, {c.left, y}, kInk, 1);
    const std::string label = seconds_label(v);
    int baseline = 0;
    const cv::Size size = cv::getTextSize(label, kFont, 0.42, 1, &baseline);
    cv::putText(image, label, {c.left - 9 - size.width, y + 5}, kFont, 0.42, kInk, 1, cv::LINE_AA);
  }
  cv::line(image, {c.left, c.plot_top - 6}, {c.left, c.base_y}, kInk, 1);
  cv::line(image, {c.left, c.base_y}, {c.left + c.plot_width, c.base_y}, kInk, 1);
  const std::string label = "seconds per run";
  int baseline = 0;
  const cv::Size size = cv::getTextSize(label, kFont, 0.5, 1, &baseline);
  cv::Mat3b text(size.height + baseline + 6, size.width + 6, cv::Vec3b(255, 255, 255));
  cv::putText(text, label, {3, size.height + 2}, kFont, 0.5, kInk, 1, cv::LINE_AA);
  cv::Mat3b rotated;
  cv::rotate(text, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
  const int y0 = std::max(0, c.plot_top + c.plot_height / 2 - rotated.rows / 2);
  if (y0 + rotated.rows <= c.height) rotated.copyTo(image(cv::Rect(8, y0, rotated.cols, rotated.rows)));
}

// One stacked bar per thread count, its segments labelled where they are tall enough.
void draw_bars(cv::Mat3b& image, const ChartLayout& c, const BenchResult& result, const BenchParams& params) {
  for (std::size_t b = 0; b < params.threads.size(); ++b) {
    const int x0 = c.left + c.gap / 2 + static_cast<int>(b) * (c.bar_width + c.gap);
    double below = 0.0;
    for (std::size_t s = 0; s < result.stages.size(); ++s) {
      const int y_top = c.y_of(below + c.medians[b][s]);
      const int y_bottom = c.y_of(below);
      below += c.medians[b][s];
      if (y_bottom - y_top < 1) continue;
      cv::rectangle(image, cv::Rect(x0, y_top, c.bar_width, y_bottom - y_top), stage_colour(result.stages[s].stage),
                    cv::FILLED);
      cv::line(image, {x0, y_top}, {x0 + c.bar_width - 1, y_top}, cv::Scalar(255, 255, 255), 1);
      if (y_bottom - y_top >= 16)
        centred_text(image, seconds_label(c.medians[b][s]), x0 + c.bar_width / 2, (y_top + y_bottom) / 2 + 5, 0.42,
                     cv::Scalar(255, 255, 255));
    }
    centred_text(image, seconds_label(c.totals[b]), x0 + c.bar_width / 2, c.y_of(c.totals[b]) - 8, 0.5, kInk);
    const int t = params.threads[b];
    centred_text(image, std::to_string(t) + (t == 1 ? " thread" : " threads"), x0 + c.bar_width / 2, c.base_y + 22,
                 0.5, kInk);
    char speed[48];
    std::snprintf(speed, sizeof speed, "speed-up %.2fx", c.totals[b] > 0 ? c.totals.front() / c.totals[b] : 0.0);
    centred_text(image, speed, x0 + c.bar_width / 2, c.base_y + 42, 0.42, kGrey);
  }
  cv::putText(image, "speed-up: total median time against " + std::to_string(params.threads.front()) +
                         (params.threads.front() == 1 ? " thread" : " threads"),
              {c.left, c.height - 14}, kFont, 0.42, kGrey, 1, cv::LINE_AA);
}

// The legend, top to bottom in the order the segments are stacked (top first).
void draw_legend(cv::Mat3b& image, const ChartLayout& c, const BenchResult& result) {
  const int legend_x = c.left + c.plot_width + 20;
  cv::putText(image, "stage", {legend_x, c.plot_top + 4}, kFont, 0.5, kInk, 1, cv::LINE_AA);
  cv::putText(image, "median per bar", {legend_x + c.times_x, c.plot_top + 4}, kFont, 0.42, kGrey, 1, cv::LINE_AA);
  int y = c.plot_top + 26;
  for (std::size_t k = result.stages.size(); k-- > 0;) {
    cv::rectangle(image, cv::Rect(legend_x, y - 12, 16, 16), stage_colour(result.stages[k].stage), cv::FILLED);
    cv::putText(image, to_string(result.stages[k].stage), {legend_x + 24, y + 1}, kFont, 0.5, kInk, 1, cv::LINE_AA);
    cv::putText(image, c.legend_times[k], {legend_x + c.times_x, y + 1}, kFont, 0.42, kGrey, 1, cv::LINE_AA);
    y += 26;
  }
}

}  // namespace

cv::Mat3b draw_bench_chart(const BenchResult& result, const BenchParams& params, const std::string& title) {
  if (result.stages.empty()) throw std::invalid_argument("draw_bench_chart: no stage");
  const ChartLayout layout = layout_chart(result, params);
  cv::Mat3b image(layout.height, layout.width, cv::Vec3b(255, 255, 255));
  cv::putText(image, title, {16, 30}, kFont, 0.65, kInk, 1, cv::LINE_AA);
  cv::putText(image, "median time per run of each stage, stacked; bars: TBB thread counts", {16, 54}, kFont, 0.45,
              kGrey, 1, cv::LINE_AA);
  draw_axes(image, layout);
  draw_bars(image, layout, result, params);
  draw_legend(image, layout, result);
  return image;
}

}  // namespace centrist::tools
