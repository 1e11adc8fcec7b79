#include "benchmarks/core/bench_images.hpp"

#include <cmath>

#include <opencv2/imgproc.hpp>

#include "benchmarks/tools/comparison.hpp"
#include "core/image.hpp"
#include "core/random.hpp"

namespace centrist::bench {
namespace {

cv::Mat1b synthetic(int rows, int cols) {
  core::Rng rng(2024);
  cv::Mat1b m(rows, cols);
  for (int y = 0; y < rows; ++y) {
    for (int x = 0; x < cols; ++x) {
      double v = 90 + 60 * std::sin(x * 0.05) * std::cos(y * 0.03);  // shading
      if ((x / 37 + y / 29) % 3 == 0) v += 70;                        // blocks with edges
      v += static_cast<double>(rng.below(9)) - 4;                     // sensor noise
      m(y, x) = cv::saturate_cast<unsigned char>(v);
    }
  }
  return m;
}

}  // namespace

cv::Mat1b bench_image(int rows, int cols, std::string* source) {
  cv::Mat1b base;
  if (const auto root = scene15_dir()) {
    const auto files = scene15_sample(*root, 1);
    if (!files.empty()) {
      base = core::load_gray(files.front());
      if (source) *source = files.front().string();
    }
  }
  if (base.empty()) {
    if (source) *source = "synthetic scene (15-scene dataset not found)";
    return synthetic(rows, cols);
  }
  if (base.rows == rows && base.cols == cols) return base;
  cv::Mat1b out;
  const bool shrink = rows * cols < base.rows * base.cols;
  cv::resize(base, out, cv::Size(cols, rows), 0, 0, shrink ? cv::INTER_AREA : cv::INTER_LINEAR);
  return out;
}

}  // namespace centrist::bench
