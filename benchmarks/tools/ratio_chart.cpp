#include "benchmarks/tools/ratio_chart.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <opencv2/imgproc.hpp>

namespace centrist::bench {
namespace {

constexpr int kWidth = 1400;
constexpr int kLabelWidth = 660;  // left column for the bar labels
constexpr int kRight = 30;
constexpr int kTop = 76;
constexpr int kBottom = 50;
constexpr int kGroupPitch = 26;  // header line of a program
constexpr int kBarPitch = 42;
constexpr int kBarHeight = 24;
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr double kScale = 0.45;

const cv::Scalar kBlack(0, 0, 0);
const cv::Scalar kGrey(110, 110, 110);
const cv::Scalar kGrid(220, 220, 220);
const cv::Scalar kFaster(80, 160, 60);  // BGR green: ours faster
const cv::Scalar kSlower(60, 80, 210);  // BGR red: ours slower

int text_width(const std::string& text, double scale = kScale, int thickness = 1) {
  int base = 0;
  return cv::getTextSize(text, kFont, scale, thickness, &base).width;
}

// Shortens text at its end until it fits max_px ("head...").
std::string fit(const std::string& text, int max_px) {
  if (text_width(text) <= max_px) return text;
  for (std::size_t keep = text.size(); keep > 0; --keep) {
    const std::string s = text.substr(0, keep - 1) + "...";
    if (text_width(s) <= max_px) return s;
  }
  return "...";
}

std::string ratio_text(double r) {
  char buf[32];
  std::snprintf(buf, sizeof buf, r >= 100 ? "%.0fx" : r >= 10 ? "%.1fx" : r >= 0.1 ? "%.2fx" : "%.3fx", r);
  return buf;
}

std::string tick_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace

cv::Mat3b draw_ratio_chart(const std::vector<RatioBar>& bars, const std::string& title) {
  // Rows: a header per run of bars with the same group, then the bars.
  int groups = 0;
  for (std::size_t i = 0; i < bars.size(); ++i)
    if (i == 0 || bars[i].group != bars[i - 1].group) ++groups;
  const int n = static_cast<int>(bars.size());
  const int plot_height = std::max(1, n) * kBarPitch + groups * kGroupPitch;
  const int height = kTop + plot_height + kBottom;
  cv::Mat3b img(height, kWidth, cv::Vec3b(255, 255, 255));

  // Range in log10 covering 1 and every ratio, with a margin for the values.
  double lo = 0, hi = 0;
  for (const RatioBar& b : bars) {
    if (b.ratio > 0) {
      lo = std::min(lo, std::log10(b.ratio));
      hi = std::max(hi, std::log10(b.ratio));
    }
  }
  if (hi - lo < 1.0) {
    const double grow = (1.0 - (hi - lo)) / 2;
    lo -= grow;
    hi += grow;
  }
  const double pad = 0.12 * (hi - lo);
  lo -= pad;
  hi += pad;
  const int x0 = kLabelWidth, x1 = kWidth - kRight;
  const int plot_top = kTop - 6, plot_bottom = kTop + plot_height;
  auto x_of = [&](double ratio) {
    return x0 + static_cast<int>(std::lround((std::log10(ratio) - lo) / (hi - lo) * (x1 - x0)));
  };

  cv::putText(img, title, {(kWidth - text_width(title, 0.75, 2)) / 2, 32}, kFont, 0.75, kBlack, 2, cv::LINE_AA);
  const std::string axis = "time ours / time peer, log scale (left of 1: ours faster)";
  cv::putText(img, axis, {x0 + (x1 - x0 - text_width(axis)) / 2, 58}, kFont, kScale, kGrey, 1, cv::LINE_AA);

  // Grid at 1, 2 and 5 times each power of ten inside the range.
  for (int e = static_cast<int>(std::floor(lo)); e <= static_cast<int>(std::ceil(hi)); ++e) {
    for (double m : {1.0, 2.0, 5.0}) {
      const double v = m * std::pow(10.0, e);
      const double lv = std::log10(v);
      if (lv < lo || lv > hi) continue;
      const int x = x_of(v);
      cv::line(img, {x, plot_top}, {x, plot_bottom}, kGrid, 1);
      const std::string label = tick_text(v);
      cv::putText(img, label, {x - text_width(label) / 2, plot_bottom + 20}, kFont, kScale,
                  m == 1.0 ? kBlack : kGrey, 1, cv::LINE_AA);
    }
  }

  int y = kTop;
  for (int i = 0; i < n; ++i) {
    const RatioBar& b = bars[static_cast<std::size_t>(i)];
    if (i == 0 || b.group != bars[static_cast<std::size_t>(i) - 1].group) {
      cv::putText(img, fit(b.group, kLabelWidth - 20), {10, y + 17}, kFont, 0.5, kBlack, 2, cv::LINE_AA);
      cv::line(img, {10, y + 22}, {x1, y + 22}, kGrid, 1);
      y += kGroupPitch;
    }
    // Two-line label, right-aligned: the stage, then "vs <peer>".
    const std::string stage = fit(b.stage, kLabelWidth - 40);
    const std::string peer = fit("vs " + b.peer, kLabelWidth - 40);
    cv::putText(img, stage, {kLabelWidth - 12 - text_width(stage), y + 10}, kFont, kScale, kBlack, 1, cv::LINE_AA);
    cv::putText(img, peer, {kLabelWidth - 12 - text_width(peer), y + 27}, kFont, kScale, kGrey, 1, cv::LINE_AA);
    if (!(b.ratio > 0)) {
      cv::putText(img, "n/a", {x_of(1.0) + 6, y + 18}, kFont, kScale, kBlack, 1, cv::LINE_AA);
    } else {
      const int xa = x_of(1.0), xb = x_of(b.ratio);
      cv::rectangle(img, cv::Rect(std::min(xa, xb), y + 2, std::max(1, std::abs(xb - xa)), kBarHeight),
                    b.ratio < 1 ? kFaster : kSlower, cv::FILLED);
      // The value beside the free end of the bar (the margin leaves room).
      const std::string value = ratio_text(b.ratio);
      const int tx = b.ratio < 1 ? xb - 6 - text_width(value) : xb + 6;
      cv::putText(img, value, {tx, y + 19}, kFont, kScale, kBlack, 1, cv::LINE_AA);
    }
    y += kBarPitch;
  }
  // The line at ratio 1, over the bars.
  cv::line(img, {x_of(1.0), plot_top}, {x_of(1.0), plot_bottom}, kBlack, 2);
  if (n == 0) cv::putText(img, "no comparison rows", {x0 + 20, kTop + 18}, kFont, kScale, kBlack, 1, cv::LINE_AA);
  return img;
}

}  // namespace centrist::bench
