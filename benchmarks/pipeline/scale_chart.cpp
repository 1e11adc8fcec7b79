// The chart of the scale benchmark: reads its CSV (scale_benchmark.sh:
// `run,n,seconds,peak_kb` per line, run = "<stage>" or "<stage> (<classifier>)")
// and draws two log-log panels, wall time and peak resident memory against
// the number of training images, one line per run, with dashed n and
// n log n guides through each panel's first point of the `train (hik-linear)`
// run. Drawn with OpenCV, as benchmarks/ draws its other charts.
//
//   scale_chart results.csv chart.png "title"
//
// Cost: drawing a 1200 x 560 image.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace {

struct Point {
  double n, seconds, peak_mb;
};
using Series = std::map<std::string, std::vector<Point>>;

Series read_csv(const char* file) {
  std::ifstream in(file);
  Series s;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line.rfind("run,", 0) == 0) continue;
    std::stringstream row(line);
    std::string run, n, sec, kb;
    if (!std::getline(row, run, ',') || !std::getline(row, n, ',') || !std::getline(row, sec, ',') ||
        !std::getline(row, kb, ','))
      continue;
    s[run].push_back({std::stod(n), std::stod(sec), std::stod(kb) / 1024.0});
  }
  for (auto& [run, points] : s) std::sort(points.begin(), points.end(), [](auto& a, auto& b) { return a.n < b.n; });
  return s;
}

const cv::Scalar kColours[] = {{180, 119, 31}, {14, 127, 255}, {44, 160, 44}, {40, 39, 214}, {189, 103, 148},
                               {75, 86, 140},  {194, 119, 227}, {127, 127, 127}, {34, 189, 188}, {207, 190, 23}};

struct Panel {
  cv::Rect area;
  double x0, x1, y0, y1;  // log10 ranges
  cv::Point at(double x, double y) const {
    const double fx = (std::log10(x) - x0) / (x1 - x0), fy = (std::log10(y) - y0) / (y1 - y0);
    return {area.x + static_cast<int>(fx * area.width), area.y + area.height - static_cast<int>(fy * area.height)};
  }
};

void draw_axes(cv::Mat3b& img, const Panel& p, const std::string& ylabel) {
  cv::rectangle(img, p.area, {0, 0, 0}, 1);
  for (int e = static_cast<int>(std::floor(p.y0)); e <= static_cast<int>(std::ceil(p.y1)); ++e) {
    for (int m : {1, 2, 5}) {
      const double v = m * std::pow(10.0, e);
      if (std::log10(v) < p.y0 || std::log10(v) > p.y1) continue;
      const cv::Point a = p.at(std::pow(10.0, p.x0), v);
      cv::line(img, a, {p.area.x + p.area.width, a.y}, {225, 225, 225}, 1);
      char t[32];
      std::snprintf(t, sizeof t, "%g", v);
      cv::putText(img, t, {a.x - 48, a.y + 4}, cv::FONT_HERSHEY_SIMPLEX, 0.38, {0, 0, 0}, 1, cv::LINE_AA);
    }
  }
  for (double n : {1500.0, 5000.0, 20000.0, 60000.0}) {
    if (std::log10(n) < p.x0 || std::log10(n) > p.x1) continue;
    const cv::Point a = p.at(n, std::pow(10.0, p.y0));
    cv::line(img, a, {a.x, p.area.y}, {225, 225, 225}, 1);
    cv::putText(img, std::to_string(static_cast<int>(n)), {a.x - 18, a.y + 16}, cv::FONT_HERSHEY_SIMPLEX, 0.38,
                {0, 0, 0}, 1, cv::LINE_AA);
  }
  cv::putText(img, ylabel, {p.area.x, p.area.y - 8}, cv::FONT_HERSHEY_SIMPLEX, 0.5, {0, 0, 0}, 1, cv::LINE_AA);
  cv::putText(img, "training images (log)", {p.area.x + p.area.width / 2 - 70, p.area.y + p.area.height + 34},
              cv::FONT_HERSHEY_SIMPLEX, 0.42, {0, 0, 0}, 1, cv::LINE_AA);
}

void draw_guides(cv::Mat3b& img, const Panel& p, const Point& from, double y_from) {
  for (int k = 0; k < 2; ++k) {
    std::vector<cv::Point> pts;
    for (double n = from.n; n <= std::pow(10.0, p.x1) * 1.0001; n *= 1.05) {
      const double ratio = n / from.n;
      const double y = y_from * (k == 0 ? ratio : ratio * std::log(n) / std::log(from.n));
      if (std::log10(y) > p.y1) break;
      pts.push_back(p.at(n, y));
    }
    for (std::size_t i = 0; i + 1 < pts.size(); i += 2) cv::line(img, pts[i], pts[i + 1], {150, 150, 150}, 1, cv::LINE_AA);
    if (!pts.empty())
      cv::putText(img, k == 0 ? "n" : "n log n", pts.back() + cv::Point(4, k == 0 ? 12 : -4), cv::FONT_HERSHEY_SIMPLEX,
                  0.38, {110, 110, 110}, 1, cv::LINE_AA);
  }
}

Panel panel_for(const Series& s, cv::Rect area, bool memory) {
  double lo = 1e300, hi = 0, nlo = 1e300, nhi = 0;
  for (const auto& [run, points] : s) {
    for (const Point& q : points) {
      const double v = std::max(memory ? q.peak_mb : q.seconds, 1e-3);
      lo = std::min(lo, v);
      hi = std::max(hi, v);
      nlo = std::min(nlo, q.n);
      nhi = std::max(nhi, q.n);
    }
  }
  return {area, std::log10(nlo) - 0.05, std::log10(std::max(nhi, nlo * 2)) + 0.05, std::floor(std::log10(lo)),
          std::ceil(std::log10(hi) + 0.05)};
}

void draw_panel(cv::Mat3b& img, const Series& s, const Panel& p, bool memory) {
  draw_axes(img, p, memory ? "peak resident memory (MB, log)" : "wall time (s, log)");
  auto it = s.find("train (hik-linear)");
  if (it != s.end() && !it->second.empty())
    draw_guides(img, p, it->second.front(), memory ? it->second.front().peak_mb : it->second.front().seconds);
  int c = 0;
  for (const auto& [run, points] : s) {
    const cv::Scalar colour = kColours[c++ % 10];
    for (std::size_t i = 0; i < points.size(); ++i) {
      const cv::Point a = p.at(points[i].n, std::max(memory ? points[i].peak_mb : points[i].seconds, 1e-3));
      cv::circle(img, a, 3, colour, cv::FILLED, cv::LINE_AA);
      if (i + 1 < points.size()) {
        const Point& q = points[i + 1];
        cv::line(img, a, p.at(q.n, std::max(memory ? q.peak_mb : q.seconds, 1e-3)), colour, 2, cv::LINE_AA);
      }
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: scale_chart results.csv chart.png [title]\n");
    return 2;
  }
  const Series s = read_csv(argv[1]);
  if (s.empty()) {
    std::fprintf(stderr, "scale_chart: no rows in %s\n", argv[1]);
    return 1;
  }
  cv::Mat3b img(600, 1220, cv::Vec3b(255, 255, 255));
  cv::putText(img, argc > 3 ? argv[3] : "scale benchmark", {20, 28}, cv::FONT_HERSHEY_SIMPLEX, 0.6, {0, 0, 0}, 1,
              cv::LINE_AA);
  const cv::Rect left(70, 70, 430, 420), right(590, 70, 430, 420);
  draw_panel(img, s, panel_for(s, left, false), false);
  draw_panel(img, s, panel_for(s, right, true), true);
  int c = 0, y = 80;
  for (const auto& [run, points] : s) {
    cv::line(img, {1040, y - 4}, {1065, y - 4}, kColours[c++ % 10], 2, cv::LINE_AA);
    cv::putText(img, run, {1070, y}, cv::FONT_HERSHEY_SIMPLEX, 0.4, {0, 0, 0}, 1, cv::LINE_AA);
    y += 20;
  }
  if (!cv::imwrite(argv[2], img)) {
    std::fprintf(stderr, "scale_chart: cannot write %s\n", argv[2]);
    return 1;
  }
  return 0;
}
