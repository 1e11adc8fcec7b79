#include "benchmarks/tools/ratio_chart.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <opencv2/imgproc.hpp>

namespace centrist::bench {
namespace {

constexpr int kWidth = 1400;
constexpr int kLabelWidth = 640;  // left column for the bar labels
constexpr int kRight = 90;        // room for the value text of the longest bar
constexpr int kTop = 70;
constexpr int kBottom = 60;
constexpr int kBarPitch = 30;
constexpr int kBarHeight = 20;
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr double kScale = 0.45;

const cv::Scalar kBlack(0, 0, 0);
const cv::Scalar kGrid(215, 215, 215);
const cv::Scalar kFaster(80, 160, 60);   // BGR green: ours faster
const cv::Scalar kSlower(60, 80, 210);   // BGR red: ours slower

// Shortens text from the left end until it fits max_px ("...tail").
std::string fit(const std::string& text, int max_px) {
  int base = 0;
  if (cv::getTextSize(text, kFont, kScale, 1, &base).width <= max_px) return text;
  for (std::size_t cut = 1; cut < text.size(); ++cut) {
    const std::string s = "..." + text.substr(cut);
    if (cv::getTextSize(s, kFont, kScale, 1, &base).width <= max_px) return s;
  }
  return "...";
}

std::string ratio_text(double r) {
  char buf[32];
  std::snprintf(buf, sizeof buf, r >= 100 ? "%.0fx" : r >= 10 ? "%.1fx" : r >= 0.1 ? "%.2fx" : "%.3fx", r);
  return buf;
}

}  // namespace

cv::Mat3b draw_ratio_chart(const std::vector<RatioBar>& bars, const std::string& title) {
  const int n = static_cast<int>(bars.size());
  const int height = kTop + std::max(1, n) * kBarPitch + kBottom;
  cv::Mat3b img(height, kWidth, cv::Vec3b(255, 255, 255));

  // Decades covering every ratio and 1.
  double lo = 0, hi = 0;
  for (const RatioBar& b : bars) {
    if (b.ratio > 0) {
      lo = std::min(lo, std::floor(std::log10(b.ratio)));
      hi = std::max(hi, std::ceil(std::log10(b.ratio)));
    }
  }
  if (lo == hi) {
    lo -= 1;
    hi += 1;
  }
  const int x0 = kLabelWidth, x1 = kWidth - kRight;
  const int plot_top = kTop - 8, plot_bottom = kTop + std::max(1, n) * kBarPitch;
  auto x_of = [&](double ratio) {
    return x0 + static_cast<int>(std::lround((std::log10(ratio) - lo) / (hi - lo) * (x1 - x0)));
  };

  int base = 0;
  const cv::Size title_size = cv::getTextSize(title, kFont, 0.75, 2, &base);
  cv::putText(img, title, {(kWidth - title_size.width) / 2, 32}, kFont, 0.75, kBlack, 2, cv::LINE_AA);
  cv::putText(img, "time ours / time peer, log scale (left of 1: ours faster)", {x0, 55}, kFont, kScale,
              kBlack, 1, cv::LINE_AA);

  // Grid: decades labelled, 2x and 5x as light ticks.
  for (int e = static_cast<int>(lo); e <= static_cast<int>(hi); ++e) {
    const double d = std::pow(10.0, e);
    const int x = x_of(d);
    cv::line(img, {x, plot_top}, {x, plot_bottom}, kGrid, 1);
    char label[32];
    std::snprintf(label, sizeof label, e >= 0 ? "%.0f" : "%g", d);
    const cv::Size s = cv::getTextSize(label, kFont, kScale, 1, &base);
    cv::putText(img, label, {x - s.width / 2, plot_bottom + 20}, kFont, kScale, kBlack, 1, cv::LINE_AA);
    for (double m : {2.0, 5.0}) {
      if (e < static_cast<int>(hi)) {
        const int xm = x_of(d * m);
        cv::line(img, {xm, plot_top}, {xm, plot_bottom}, kGrid, 1, cv::LINE_4);
      }
    }
  }

  for (int i = 0; i < n; ++i) {
    const RatioBar& b = bars[static_cast<std::size_t>(i)];
    const int y = kTop + i * kBarPitch;
    const std::string label = fit(b.label, kLabelWidth - 20);
    const cv::Size s = cv::getTextSize(label, kFont, kScale, 1, &base);
    cv::putText(img, label, {kLabelWidth - 12 - s.width, y + kBarHeight / 2 + s.height / 2}, kFont, kScale, kBlack,
                1, cv::LINE_AA);
    if (!(b.ratio > 0)) {
      cv::putText(img, "n/a", {x_of(1.0) + 6, y + kBarHeight / 2 + s.height / 2}, kFont, kScale, kBlack, 1,
                  cv::LINE_AA);
      continue;
    }
    const int xa = x_of(1.0), xb = x_of(b.ratio);
    const cv::Scalar colour = b.ratio < 1 ? kFaster : kSlower;
    cv::rectangle(img, cv::Rect(std::min(xa, xb), y, std::max(1, std::abs(xb - xa)), kBarHeight), colour,
                  cv::FILLED);
    const std::string value = ratio_text(b.ratio);
    const cv::Size vs = cv::getTextSize(value, kFont, kScale, 1, &base);
    // Value beside the free end of the bar, inside the plot when it would overflow.
    int tx = b.ratio < 1 ? xb - 6 - vs.width : xb + 6;
    if (tx < x0 + 2) tx = xb + 6;
    if (tx + vs.width > kWidth - 4) tx = xb - 6 - vs.width;
    cv::putText(img, value, {tx, y + kBarHeight / 2 + vs.height / 2}, kFont, kScale, kBlack, 1, cv::LINE_AA);
  }
  // The line at ratio 1, over the bars.
  cv::line(img, {x_of(1.0), plot_top}, {x_of(1.0), plot_bottom}, kBlack, 2);
  if (n == 0) {
    cv::putText(img, "no comparison rows", {x0 + 20, kTop + 18}, kFont, kScale, kBlack, 1, cv::LINE_AA);
  }
  return img;
}

}  // namespace centrist::bench
