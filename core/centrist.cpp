#include "core/centrist.hpp"

#include <opencv2/imgproc.hpp>

namespace centrist::core {

Histogram256 centrist_histogram(const cv::Mat1b& ct, cv::Rect rect) {
  rect &= cv::Rect(0, 0, ct.cols, ct.rows);
  Histogram256 h{};
  for (int y = rect.y; y < rect.y + rect.height; ++y) {
    const std::uint8_t* row = ct.ptr(y) + rect.x;
    for (int x = 0; x < rect.width; ++x) ++h[row[x]];
  }
  return h;
}

cv::Mat1b sobel_magnitude(const cv::Mat1b& gray) {
  cv::Mat1f gx, gy, magnitude;
  cv::Sobel(gray, gx, CV_32F, 1, 0, 3, 1.0, 0.0, cv::BORDER_REPLICATE);
  cv::Sobel(gray, gy, CV_32F, 0, 1, 3, 1.0, 0.0, cv::BORDER_REPLICATE);
  cv::magnitude(gx, gy, magnitude);
  double max_value = 0.0;
  cv::minMaxLoc(magnitude, nullptr, &max_value);
  cv::Mat1b out;
  magnitude.convertTo(out, CV_8U, max_value > 0.0 ? 255.0 / max_value : 0.0);
  return out;
}

}  // namespace centrist::core
