#include "core/working_resolution.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <opencv2/imgproc.hpp>

namespace centrist::core {

cv::Size WorkingResolution::size_for(cv::Size input) const {
  if (native() || input.area() == 0) return input;
  const double scale = side / std::sqrt(static_cast<double>(input.width) * input.height);
  if (scale >= 1.0) return input;  // never enlarged (working_resolution.hpp says why)
  return {std::max(1, static_cast<int>(std::lround(input.width * scale))),
          std::max(1, static_cast<int>(std::lround(input.height * scale)))};
}

cv::Mat1b WorkingResolution::apply(const cv::Mat1b& gray) const {
  const cv::Size target = size_for(gray.size());
  if (target == gray.size()) return gray;
  cv::Mat1b out;
  cv::resize(gray, out, target, 0, 0, cv::INTER_AREA);
  return out;
}

void WorkingResolution::validate() const {
  if (side != 0 && (side < kMinSide || side > kMaxSide)) {
    throw std::invalid_argument("working resolution " + std::to_string(side) + " px: must be 0 (native) or in [" +
                                std::to_string(kMinSide) + ", " + std::to_string(kMaxSide) + "]");
  }
}

WorkingResolution WorkingResolution::median_of(const std::vector<cv::Size>& sizes) {
  if (sizes.empty()) throw std::invalid_argument("WorkingResolution::median_of: no image sizes");
  std::vector<double> sides;
  sides.reserve(sizes.size());
  for (const cv::Size& s : sizes) sides.push_back(std::sqrt(static_cast<double>(s.width) * s.height));
  const std::size_t mid = sides.size() / 2;
  std::nth_element(sides.begin(), sides.begin() + static_cast<std::ptrdiff_t>(mid), sides.end());
  double median = sides[mid];
  if (sides.size() % 2 == 0) {
    median = (median + *std::max_element(sides.begin(), sides.begin() + static_cast<std::ptrdiff_t>(mid))) / 2.0;
  }
  const int rounded = static_cast<int>(std::lround(median / kRounding)) * kRounding;
  return {std::clamp(rounded, kMinSide, kMaxSide)};
}

}  // namespace centrist::core
