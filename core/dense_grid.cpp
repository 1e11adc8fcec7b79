#include "core/dense_grid.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>
#include <string>

#include "core/census_transform.hpp"

namespace centrist::core {
namespace {

// Layout shared by both implementations (histograms zeroed, variances to fill).
DenseDescriptors prepare(const cv::Mat1b& gray, const DenseParams& params) {
  params.validate();
  const int cols = patches_along(gray.cols, params);
  const int rows = patches_along(gray.rows, params);
  if (cols == 0 || rows == 0) {
    throw std::invalid_argument("dense_centrist: image " + std::to_string(gray.cols) + "x" +
                                std::to_string(gray.rows) + " is smaller than one " +
                                std::to_string(params.patch_size) + "x" + std::to_string(params.patch_size) +
                                " patch plus the census border");
  }
  DenseDescriptors d;
  d.image_width = gray.cols;
  d.image_height = gray.rows;
  d.grid_cols = cols;
  d.grid_rows = rows;
  d.patch_size = params.patch_size;
  const std::size_t n = static_cast<std::size_t>(cols) * rows;
  d.histograms.assign(n * kCentristBins, 0);
  d.centres.resize(n);
  d.variances.assign(n, 0.0f);
  const int half = params.patch_size / 2;
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c)
      d.centres[static_cast<std::size_t>(r) * cols + c] =
          cv::Point(kCensusBorder + c * params.step + half, kCensusBorder + r * params.step + half);
  return d;
}

float variance_of(double sum, double sum_sq, double count) {
  const double mean = sum / count;
  return static_cast<float>(std::max(0.0, sum_sq / count - mean * mean));
}

}  // namespace

void DenseParams::validate() const {
  if (patch_size < 2 || patch_size > 255) {
    throw std::invalid_argument("DenseParams: patch_size must be in [2, 255], got " + std::to_string(patch_size));
  }
  if (step < 1) throw std::invalid_argument("DenseParams: step must be >= 1, got " + std::to_string(step));
}

int patches_along(int image_side, const DenseParams& params) {
  const int ct_side = image_side - 2 * kCensusBorder;
  if (ct_side < params.patch_size) return 0;
  return (ct_side - params.patch_size) / params.step + 1;
}

DenseDescriptors dense_centrist(const cv::Mat1b& gray, const DenseParams& params) {
  DenseDescriptors d = prepare(gray, params);
  const cv::Mat1b ct = census_transform(gray);
  const int p = params.patch_size;
  const int cell = std::gcd(p, params.step);
  const int cells_per_patch = p / cell;
  const int cells_per_step = params.step / cell;
  // Cells actually covered by patches (the grid may leave a margin unused).
  const int cell_cols = (d.grid_cols - 1) * cells_per_step + cells_per_patch;
  const int cell_rows = (d.grid_rows - 1) * cells_per_step + cells_per_patch;

  // One cell row at a time: its cell histograms (and pixel sums, for the
  // variances), then its horizontal patch sums, which are added into every
  // patch row that covers this cell row. Scratch is O(cell_cols * 256): a
  // few tens of KB that stay in L1/L2, instead of image-sized buffers whose
  // page faults would cost more than the counting.
  std::vector<std::uint16_t> cells(static_cast<std::size_t>(cell_cols) * kCentristBins);
  std::vector<std::uint16_t> hsum(static_cast<std::size_t>(d.grid_cols) * kCentristBins);
  std::vector<std::uint32_t> cell_sum(static_cast<std::size_t>(cell_cols));
  std::vector<std::uint32_t> cell_sq(static_cast<std::size_t>(cell_cols));
  std::vector<double> patch_sum(d.count(), 0.0), patch_sq(d.count(), 0.0);
  const std::size_t hrow = hsum.size();

  for (int cy = 0; cy < cell_rows; ++cy) {
    std::fill(cells.begin(), cells.end(), 0);
    std::fill(cell_sum.begin(), cell_sum.end(), 0);
    std::fill(cell_sq.begin(), cell_sq.end(), 0);
    for (int y = cy * cell; y < (cy + 1) * cell; ++y) {
      const std::uint8_t* line = ct.ptr(y);
      const std::uint8_t* pixels = gray.ptr(y + kCensusBorder) + kCensusBorder;
      for (int cx = 0; cx < cell_cols; ++cx) {
        std::uint16_t* h = cells.data() + static_cast<std::size_t>(cx) * kCentristBins;
        const std::uint8_t* v = line + cx * cell;
        const std::uint8_t* g = pixels + cx * cell;
        std::uint32_t s = 0, q = 0;
        for (int k = 0; k < cell; ++k) {
          ++h[v[k]];
          s += g[k];
          q += static_cast<std::uint32_t>(g[k]) * g[k];
        }
        cell_sum[static_cast<std::size_t>(cx)] += s;
        cell_sq[static_cast<std::size_t>(cx)] += q;
      }
    }
    for (int c = 0; c < d.grid_cols; ++c) {
      std::uint16_t* dst = hsum.data() + static_cast<std::size_t>(c) * kCentristBins;
      const std::uint16_t* src = cells.data() + static_cast<std::size_t>(c) * cells_per_step * kCentristBins;
      std::copy(src, src + kCentristBins, dst);
      for (int k = 1; k < cells_per_patch; ++k) {
        const std::uint16_t* s = src + static_cast<std::size_t>(k) * kCentristBins;
        for (int b = 0; b < kCentristBins; ++b) dst[b] = static_cast<std::uint16_t>(dst[b] + s[b]);
      }
    }
    // Patch rows r with r*cells_per_step <= cy < r*cells_per_step + cells_per_patch.
    const int r_first = std::max(0, (cy - cells_per_patch) / cells_per_step + ((cy - cells_per_patch) >= 0 ? 1 : 0));
    for (int r = r_first; r < d.grid_rows && r * cells_per_step <= cy; ++r) {
      if (cy >= r * cells_per_step + cells_per_patch) continue;
      std::uint16_t* out = d.histograms.data() + static_cast<std::size_t>(r) * hrow;
      for (std::size_t b = 0; b < hrow; ++b) out[b] = static_cast<std::uint16_t>(out[b] + hsum[b]);
      for (int c = 0; c < d.grid_cols; ++c) {
        const std::size_t i = static_cast<std::size_t>(r) * d.grid_cols + c;
        for (int k = 0; k < cells_per_patch; ++k) {
          patch_sum[i] += cell_sum[static_cast<std::size_t>(c * cells_per_step + k)];
          patch_sq[i] += cell_sq[static_cast<std::size_t>(c * cells_per_step + k)];
        }
      }
    }
  }
  const double area = static_cast<double>(p) * p;
  for (std::size_t i = 0; i < d.count(); ++i) d.variances[i] = variance_of(patch_sum[i], patch_sq[i], area);
  return d;
}

DenseDescriptors dense_centrist_naive(const cv::Mat1b& gray, const DenseParams& params) {
  DenseDescriptors d = prepare(gray, params);
  const cv::Mat1b ct = census_transform(gray);
  for (int r = 0; r < d.grid_rows; ++r) {
    for (int c = 0; c < d.grid_cols; ++c) {
      const Histogram256 h =
          centrist_histogram(ct, cv::Rect(c * params.step, r * params.step, params.patch_size, params.patch_size));
      std::uint16_t* dst = d.histograms.data() + (static_cast<std::size_t>(r) * d.grid_cols + c) * kCentristBins;
      std::copy(h.begin(), h.end(), dst);
      double sum = 0, sum_sq = 0;
      for (int y = 0; y < params.patch_size; ++y) {
        for (int x = 0; x < params.patch_size; ++x) {
          const double v = gray(kCensusBorder + r * params.step + y, kCensusBorder + c * params.step + x);
          sum += v;
          sum_sq += v * v;
        }
      }
      d.variances[static_cast<std::size_t>(r) * d.grid_cols + c] =
          variance_of(sum, sum_sq, static_cast<double>(params.patch_size) * params.patch_size);
    }
  }
  return d;
}

}  // namespace centrist::core
