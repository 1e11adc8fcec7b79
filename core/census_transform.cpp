#include "core/census_transform.hpp"

#include <cstdint>
#include <stdexcept>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "core/isa_kernels.hpp"

namespace centrist::core {

cv::Mat1b census_transform(const cv::Mat1b& gray) {
  if (gray.rows < 3 || gray.cols < 3) {
    throw std::invalid_argument("census_transform: image must be at least 3x3, got " +
                                std::to_string(gray.cols) + "x" + std::to_string(gray.rows));
  }
  const int out_rows = gray.rows - 2;
  const int out_cols = gray.cols - 2;
  cv::Mat1b ct(out_rows, out_cols);
  const auto census_row = detail::isa_kernels().census_row;
  auto rows = [&](int begin, int end) {
    for (int y = begin; y < end; ++y) census_row(gray.ptr(y), gray.ptr(y + 1), gray.ptr(y + 2), ct.ptr(y), out_cols);
  };
  // A 300x250 image takes a few microseconds: parallelism only pays for
  // large images, and then per band of rows (the output does not depend on it).
  if (static_cast<long>(out_rows) * out_cols < (1 << 20)) {
    rows(0, out_rows);
  } else {
    tbb::parallel_for(tbb::blocked_range<int>(0, out_rows, 64),
                      [&](const tbb::blocked_range<int>& r) { rows(r.begin(), r.end()); });
  }
  return ct;
}

unsigned char census_at(const cv::Mat1b& gray, int y, int x) {
  static constexpr int dy[8] = {-1, -1, -1, 0, 0, 1, 1, 1};
  static constexpr int dx[8] = {-1, 0, 1, -1, 1, -1, 0, 1};
  const unsigned char c = gray(y, x);
  unsigned value = 0;
  for (int k = 0; k < 8; ++k) {
    value = (value << 1) | (c >= gray(y + dy[k], x + dx[k]) ? 1u : 0u);
  }
  return static_cast<unsigned char>(value);
}

}  // namespace centrist::core
