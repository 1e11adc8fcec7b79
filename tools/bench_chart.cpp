#include "tools/bench_chart.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "tools/bench_report.hpp"

namespace centrist::tools {
using namespace centrist::pipeline;
namespace {

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

// Tableau-10 colours (BGR), one per stage in pipeline order.
cv::Scalar stage_colour(BenchStage stage) {
  static const cv::Scalar colours[] = {{180, 119, 31}, {14, 127, 255}, {44, 160, 44},  {40, 39, 214},
                                       {189, 103, 148}, {75, 86, 140}, {194, 119, 227}};
  return colours[static_cast<int>(stage) % 7];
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

}  // namespace

cv::Mat3b draw_bench_chart(const BenchResult& result, const BenchParams& params, const std::string& title) {
  if (result.stages.empty()) throw std::invalid_argument("draw_bench_chart: no stage");
  const std::size_t bars = params.threads.size();
  // medians[b][s]: median time of stage s at thread count b.
  std::vector<std::vector<double>> medians(bars, std::vector<double>(result.stages.size(), 0.0));
  std::vector<double> totals(bars, 0.0);
  for (std::size_t s = 0; s < result.stages.size(); ++s) {
    for (std::size_t b = 0; b < bars && b < result.stages[s].runs.size(); ++b) {
      medians[b][s] = spread_of(result.stages[s].runs[b].seconds).median;
      totals[b] += medians[b][s];
    }
  }
  const double top_value = std::max(*std::max_element(totals.begin(), totals.end()), 1e-9);
  const double step = tick_step(top_value);
  const double axis_max = std::ceil(top_value / step - 1e-9) * step;

  // Legend entries: the stage and its median time at every thread count,
  // so that stages too thin to label in the bars still have their numbers.
  std::vector<std::string> legend_times(result.stages.size());
  int legend_text = 0, name_width = 0;
  for (std::size_t s = 0; s < result.stages.size(); ++s) {
    int name_baseline = 0;
    name_width = std::max(name_width, cv::getTextSize(to_string(result.stages[s].stage), kFont, 0.5, 1, &name_baseline).width);
    for (std::size_t b = 0; b < bars; ++b) legend_times[s] += (b ? " | " : "") + seconds_label(medians[b][s]);
    int baseline = 0;
    legend_text = std::max(legend_text, cv::getTextSize(legend_times[s], kFont, 0.42, 1, &baseline).width);
  }
  const int bar_width = 110, gap = 70, left = 100, plot_top = 70, plot_height = 360;
  const int times_x = 24 + name_width + 14;  // from the legend's left edge
  const int legend_width = std::max(200, times_x + legend_text + 30);
  const int plot_width = static_cast<int>(bars) * (bar_width + gap);
  const int width = left + plot_width + legend_width;
  const int height = plot_top + plot_height + 90;
  const int base_y = plot_top + plot_height;
  cv::Mat3b image(height, width, cv::Vec3b(255, 255, 255));
  const cv::Scalar ink(30, 30, 30), grey(120, 120, 120), grid(225, 225, 225);
  auto y_of = [&](double v) { return base_y - static_cast<int>(std::lround(v / axis_max * plot_height)); };

  cv::putText(image, title, {16, 30}, kFont, 0.65, ink, 1, cv::LINE_AA);
  cv::putText(image, "median time per run of each stage, stacked; bars: TBB thread counts", {16, 54}, kFont, 0.45,
              grey, 1, cv::LINE_AA);

  // Y axis, ticks and grid lines.
  for (double v = 0.0; v <= axis_max + step * 1e-6; v += step) {
    const int y = y_of(v);
    cv::line(image, {left, y}, {left + plot_width, y}, grid, 1);
    cv::line(image, {left - 5, y}, {left, y}, ink, 1);
    const std::string label = seconds_label(v);
    int baseline = 0;
    const cv::Size size = cv::getTextSize(label, kFont, 0.42, 1, &baseline);
    cv::putText(image, label, {left - 9 - size.width, y + 5}, kFont, 0.42, ink, 1, cv::LINE_AA);
  }
  cv::line(image, {left, plot_top - 6}, {left, base_y}, ink, 1);
  cv::line(image, {left, base_y}, {left + plot_width, base_y}, ink, 1);
  {
    // Rotated y-axis label.
    const std::string label = "seconds per run";
    int baseline = 0;
    const cv::Size size = cv::getTextSize(label, kFont, 0.5, 1, &baseline);
    cv::Mat3b text(size.height + baseline + 6, size.width + 6, cv::Vec3b(255, 255, 255));
    cv::putText(text, label, {3, size.height + 2}, kFont, 0.5, ink, 1, cv::LINE_AA);
    cv::Mat3b rotated;
    cv::rotate(text, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
    const int y0 = std::max(0, plot_top + plot_height / 2 - rotated.rows / 2);
    if (y0 + rotated.rows <= height) rotated.copyTo(image(cv::Rect(8, y0, rotated.cols, rotated.rows)));
  }

  // Bars.
  for (std::size_t b = 0; b < bars; ++b) {
    const int x0 = left + gap / 2 + static_cast<int>(b) * (bar_width + gap);
    double below = 0.0;
    for (std::size_t s = 0; s < result.stages.size(); ++s) {
      const int y_top = y_of(below + medians[b][s]);
      const int y_bottom = y_of(below);
      below += medians[b][s];
      if (y_bottom - y_top < 1) continue;
      cv::rectangle(image, cv::Rect(x0, y_top, bar_width, y_bottom - y_top), stage_colour(result.stages[s].stage),
                    cv::FILLED);
      cv::line(image, {x0, y_top}, {x0 + bar_width - 1, y_top}, cv::Scalar(255, 255, 255), 1);
      if (y_bottom - y_top >= 16)
        centred_text(image, seconds_label(medians[b][s]), x0 + bar_width / 2, (y_top + y_bottom) / 2 + 5, 0.42,
                     cv::Scalar(255, 255, 255));
    }
    centred_text(image, seconds_label(totals[b]), x0 + bar_width / 2, y_of(totals[b]) - 8, 0.5, ink);
    const int t = params.threads[b];
    centred_text(image, std::to_string(t) + (t == 1 ? " thread" : " threads"), x0 + bar_width / 2, base_y + 22, 0.5,
                 ink);
    char speed[48];
    std::snprintf(speed, sizeof speed, "speed-up %.2fx", totals[b] > 0 ? totals.front() / totals[b] : 0.0);
    centred_text(image, speed, x0 + bar_width / 2, base_y + 42, 0.42, grey);
  }
  cv::putText(image, "speed-up: total median time against " + std::to_string(params.threads.front()) +
                         (params.threads.front() == 1 ? " thread" : " threads"),
              {left, height - 14}, kFont, 0.42, grey, 1, cv::LINE_AA);

  // Legend, top to bottom in the order the segments are stacked (top first).
  const int legend_x = left + plot_width + 20;
  cv::putText(image, "stage", {legend_x, plot_top + 4}, kFont, 0.5, ink, 1, cv::LINE_AA);
  cv::putText(image, "median per bar", {legend_x + times_x, plot_top + 4}, kFont, 0.42, grey, 1, cv::LINE_AA);
  int y = plot_top + 26;
  for (std::size_t k = result.stages.size(); k-- > 0;) {
    cv::rectangle(image, cv::Rect(legend_x, y - 12, 16, 16), stage_colour(result.stages[k].stage), cv::FILLED);
    cv::putText(image, to_string(result.stages[k].stage), {legend_x + 24, y + 1}, kFont, 0.5, ink, 1, cv::LINE_AA);
    cv::putText(image, legend_times[k], {legend_x + times_x, y + 1}, kFont, 0.42, grey, 1, cv::LINE_AA);
    y += 26;
  }
  return image;
}

}  // namespace centrist::tools
