#include "core/dense_grid.hpp"

#include <algorithm>
#include <cstring>
#include <iterator>
#include <numeric>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "core/census_transform.hpp"
#include "core/isa_kernels.hpp"
#include "core/patch_variance.hpp"

namespace centrist::core {
namespace {

// Layout shared by both implementations: geometry, centres, variances to
// fill. The naive loop writes histograms in place (zeroed here); the fast
// path appends each patch row once (only reserved here), which saves
// zeroing the whole output first.
DenseDescriptors prepare(const cv::Mat1b& gray, const DenseParams& params, bool zero_histograms) {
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
  if (zero_histograms) {
    d.histograms.assign(n * kCentristBins, 0);
  } else {
    d.histograms.reserve(n * kCentristBins);
  }
  d.centres.resize(n);
  d.variances.assign(n, 0.0f);
  const int half = params.patch_size / 2;
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c)
      d.centres[static_cast<std::size_t>(r) * cols + c] =
          cv::Point(kCensusBorder + c * params.step + half, kCensusBorder + r * params.step + half);
  return d;
}

// The element-wise loops, at the level chosen at start-up (core/isa_kernels.hpp).
const detail::IsaKernels& simd() { return detail::isa_kernels(); }

void add2(std::uint8_t* dst, const std::uint8_t* a, const std::uint8_t* b, std::size_t n) { simd().add2_u8(dst, a, b, n); }
void add2(std::uint16_t* dst, const std::uint8_t* a, const std::uint8_t* b, std::size_t n) {
  simd().add2_u8_u16(dst, a, b, n);
}
void add2(std::uint16_t* dst, const std::uint16_t* a, const std::uint16_t* b, std::size_t n) {
  simd().add2_u16(dst, a, b, n);
}
void add_into(std::uint8_t* dst, const std::uint8_t* a, std::size_t n) { simd().add_into_u8(dst, a, n); }
void add_into(std::uint16_t* dst, const std::uint8_t* a, std::size_t n) { simd().add_into_u8_u16(dst, a, n); }
void add_into(std::uint16_t* dst, const std::uint16_t* a, std::size_t n) { simd().add_into_u16(dst, a, n); }

// Forward iterator over the element-wise sum a[i] + b[i] widened to
// uint16: appending a patch row through it writes the output exactly once
// (std::vector would zero the memory first on resize).
struct SumIterator {
  using iterator_category = std::forward_iterator_tag;
  using value_type = std::uint16_t;
  using difference_type = std::ptrdiff_t;
  using pointer = const std::uint16_t*;
  using reference = std::uint16_t;
  const std::uint8_t* a;
  const std::uint8_t* b;
  std::uint16_t operator*() const { return static_cast<std::uint16_t>(*a + *b); }
  SumIterator& operator++() {
    ++a;
    ++b;
    return *this;
  }
  SumIterator operator++(int) {
    SumIterator old = *this;
    ++*this;
    return old;
  }
  bool operator==(const SumIterator& o) const { return a == o.a; }
  bool operator!=(const SumIterator& o) const { return a != o.a; }
};

// out += a[0..n) + b[0..n) (appended; capacity reserved by the caller).
void append_sum(std::vector<std::uint16_t>& out, const std::uint8_t* a, const std::uint8_t* b, std::size_t n) {
  out.insert(out.end(), SumIterator{a, b}, SumIterator{a + n, b + n});
}

// sum[c] and sq[c], c < n: the sums of the `count` entries of a and of b
// from c * step (pixel moments of cells from columns, of patches from cells).
void window_sums(const std::uint32_t* a, const std::uint32_t* b, int n, int step, int count, std::uint32_t* sum,
                 std::uint32_t* sq) {
  for (int c = 0; c < n; ++c) {
    std::uint32_t x = 0, y = 0;
    for (int k = 0; k < count; ++k) {
      x += a[static_cast<std::size_t>(c * step + k)];
      y += b[static_cast<std::size_t>(c * step + k)];
    }
    sum[c] = x;
    sq[c] = y;
  }
}

// Pixel sums and sums of squares of the cells of one cell row (cell_cols
// cells of cell x cell pixels starting at g).
void cell_moments(const std::uint8_t* g, std::size_t stride, int cell, int cell_cols, std::uint32_t* sum,
                  std::uint32_t* sq, std::vector<std::uint32_t>& col_sum, std::vector<std::uint32_t>& col_sq) {
  if (cell == 8 && cell_cols >= 8) {
    // Blocks of 8 cells; the last block overlaps the previous one.
    const auto moments_8x8 = simd().cell_moments_8x8;
    for (int c = 0;; c += 8) {
      if (c > cell_cols - 8) c = cell_cols - 8;
      moments_8x8(g + static_cast<std::size_t>(c) * 8, stride, sum + c, sq + c);
      if (c == cell_cols - 8) break;
    }
    return;
  }
  const std::size_t px = static_cast<std::size_t>(cell_cols) * cell;
  col_sum.assign(px, 0u);
  col_sq.assign(px, 0u);
  for (int y = 0; y < cell; ++y)
    simd().add_pixel_moments(g + static_cast<std::size_t>(y) * stride, col_sum.data(), col_sq.data(), px);
  window_sums(col_sum.data(), col_sq.data(), cell_cols, cell, cell, sum, sq);
}

// Counts the census values of one cell row (`cell` CT rows from `ct_row0`)
// into the cell histograms h (cell_cols x 256, zeroed by the caller).
// Order: pixel k of every cell, then pixel k + 1..., two CT rows at a time,
// four cells per iteration: consecutive increments go to different cells'
// histograms, so runs of equal census values (flat regions, all 255) do not
// chain store-to-load dependencies on one counter. 1.5-2x faster than the
// plain row order on 15-scene images.
template <class CellT>
void count_cells(const std::uint8_t* ct_row0, std::size_t stride, int cell, int cell_cols, CellT* h) {
  constexpr std::size_t bins = kCentristBins;
  const std::size_t c4 = static_cast<std::size_t>(cell) * 4;
  int y = 0;
  for (; y + 2 <= cell; y += 2) {
    const std::uint8_t* l0 = ct_row0 + static_cast<std::size_t>(y) * stride;
    const std::uint8_t* l1 = l0 + stride;
    for (int k = 0; k < cell; ++k) {
      const std::uint8_t* v = l0 + k;
      const std::uint8_t* w = l1 + k;
      CellT* hh = h;
      int cx = 0;
      for (; cx + 4 <= cell_cols; cx += 4, v += c4, w += c4, hh += 4 * bins) {
        ++hh[v[0]];
        ++hh[bins + v[cell]];
        ++hh[2 * bins + v[2 * cell]];
        ++hh[3 * bins + v[3 * cell]];
        ++hh[w[0]];
        ++hh[bins + w[cell]];
        ++hh[2 * bins + w[2 * cell]];
        ++hh[3 * bins + w[3 * cell]];
      }
      for (; cx < cell_cols; ++cx, v += cell, w += cell, hh += bins) {
        ++hh[*v];
        ++hh[*w];
      }
    }
  }
  for (; y < cell; ++y) {
    const std::uint8_t* l0 = ct_row0 + static_cast<std::size_t>(y) * stride;
    for (int k = 0; k < cell; ++k) {
      const std::uint8_t* v = l0 + k;
      CellT* hh = h;
      for (int cx = 0; cx < cell_cols; ++cx, v += cell, hh += bins) ++hh[*v];
    }
  }
}

// dst = sum of srcs[0..k) (k >= 1), element-wise, widening as needed.
template <class D, class S>
void sum_rows(D* dst, const S* const* srcs, int k, std::size_t n) {
  if (k == 1) {
    if constexpr (std::is_same_v<D, S>) {
      std::memcpy(dst, srcs[0], n * sizeof(D));
    } else {
      std::fill(dst, dst + n, D{0});
      add_into(dst, srcs[0], n);
    }
    return;
  }
  add2(dst, srcs[0], srcs[1], n);
  for (int j = 2; j < k; ++j) add_into(dst, srcs[j], n);
}

// The fast path (see the header): census transform, then one cell row at a
// time: cell histograms (CellT counts) and pixel moments, their horizontal
// patch sums (HsT) kept for the last cells_per_patch cell rows, and every
// patch row summed from those once, straight into the output. CellT / HsT
// are the narrowest types that hold cell*cell and patch*cell counts: uint8
// for the default 16/8 grid, which halves the memory traffic of the adds.
template <class CellT, class HsT>
class DenseFast {
 public:
  DenseFast(const DenseParams& params, DenseDescriptors& d)
      : d_(d),
        p_(params.patch_size),
        cell_(std::gcd(p_, params.step)),
        cpp_(p_ / cell_),
        cps_(params.step / cell_),
        cell_cols_((d.grid_cols - 1) * cps_ + cpp_),
        row_n_(static_cast<std::size_t>(d.grid_cols) * kBins),
        ncols_(static_cast<std::size_t>(d.grid_cols)),
        // Scratch, O(cell_cols * 256 * (1 + cpp)) bytes: about 30 KB for a
        // 300-px-wide image, L1/L2-resident (large buffers would cost page faults).
        cells_(static_cast<std::size_t>(cell_cols_) * kBins),
        ring_(static_cast<std::size_t>(cpp_) * row_n_),
        cell_sum_(static_cast<std::size_t>(cell_cols_)),
        cell_sq_(cell_sum_.size()),
        ring_sum_(static_cast<std::size_t>(cpp_) * ncols_),
        ring_sq_(ring_sum_.size()),
        patch_sum_(ncols_),
        patch_sq_(ncols_),
        rows_of_patch_(static_cast<std::size_t>(cpp_)),
        cells_of_patch_(static_cast<std::size_t>(cpp_)) {}

  void run(const cv::Mat1b& gray, const cv::Mat1b& ct) {
    const int cell_rows = (d_.grid_rows - 1) * cps_ + cpp_;
    for (int cy = 0; cy < cell_rows; ++cy) {
      // Cell rows that no patch row covers (step > patch) are skipped.
      if (cps_ > cpp_ && cy % cps_ >= cpp_) continue;
      const auto slot = static_cast<std::size_t>(cy % cpp_);
      if (!cleared_) std::fill(cells_.begin(), cells_.end(), CellT{0});
      cleared_ = false;
      count_cells(ct.ptr(cy * cell_), ct.step, cell_, cell_cols_, cells_.data());
      cell_moments(gray.ptr(cy * cell_ + kCensusBorder) + kCensusBorder, gray.step, cell_, cell_cols_,
                   cell_sum_.data(), cell_sq_.data(), col_sum_, col_sq_);
      horizontal_sums(ring_.data() + slot * row_n_);
      horizontal_moments(slot);
      // Patch row r covers cell rows r*cps .. r*cps + cpp - 1: complete now?
      const int first = cy - cpp_ + 1;
      if (first < 0 || first % cps_ != 0 || first / cps_ >= d_.grid_rows) continue;
      patch_row(first);
    }
  }

 private:
  static constexpr std::size_t kBins = kCentristBins;

  // The patches' horizontal sums of this cell row's histograms into hs.
  void horizontal_sums(HsT* hs) {
    if constexpr (std::is_same_v<CellT, std::uint8_t> && std::is_same_v<HsT, std::uint8_t>) {
      if (cps_ == 1 && cpp_ == 2) {
        // The default grid (cell_cols = grid_cols + 1), clearing the cells on the way.
        simd().add_pairs_and_clear(hs, cells_.data(), row_n_);
        std::fill(cells_.begin() + static_cast<std::ptrdiff_t>(row_n_), cells_.end(), CellT{0});
        cleared_ = true;
        return;
      }
    }
    std::vector<const CellT*>& cells_of_patch = cells_of_patch_;
    if (cps_ == 1) {
      // Patch c covers cells c .. c + cpp - 1: whole-row shifted sums.
      for (int k = 0; k < cpp_; ++k) cells_of_patch[static_cast<std::size_t>(k)] = cells_.data() + k * kBins;
      sum_rows(hs, cells_of_patch.data(), cpp_, row_n_);
      return;
    }
    for (int c = 0; c < d_.grid_cols; ++c) {
      for (int k = 0; k < cpp_; ++k)
        cells_of_patch[static_cast<std::size_t>(k)] = cells_.data() + static_cast<std::size_t>(c * cps_ + k) * kBins;
      sum_rows(hs + static_cast<std::size_t>(c) * kBins, cells_of_patch.data(), cpp_, kBins);
    }
  }

  // The same for the pixel moments, into ring slot `slot`.
  void horizontal_moments(std::size_t slot) {
    std::uint32_t* rs = ring_sum_.data() + slot * ncols_;
    std::uint32_t* rq = ring_sq_.data() + slot * ncols_;
    window_sums(cell_sum_.data(), cell_sq_.data(), d_.grid_cols, cps_, cpp_, rs, rq);
  }

  // Patch row first / cps from the ring: histograms appended to the output, variances.
  void patch_row(int first) {
    std::vector<const HsT*>& rows = rows_of_patch_;
    for (int k = 0; k < cpp_; ++k)
      rows[static_cast<std::size_t>(k)] = ring_.data() + static_cast<std::size_t>((first + k) % cpp_) * row_n_;
    bool appended = false;
    if constexpr (std::is_same_v<HsT, std::uint8_t>) {
      if (cpp_ == 2) {
        append_sum(d_.histograms, rows[0], rows[1], row_n_);
        appended = true;
      }
    }
    if (!appended) {
      const std::size_t at = d_.histograms.size();
      d_.histograms.resize(at + row_n_);  // within the reserved capacity: no reallocation
      sum_rows(d_.histograms.data() + at, rows.data(), cpp_, row_n_);
    }
    std::fill(patch_sum_.begin(), patch_sum_.end(), 0u);
    std::fill(patch_sq_.begin(), patch_sq_.end(), 0u);
    for (int k = 0; k < cpp_; ++k) {
      const std::size_t base = static_cast<std::size_t>((first + k) % cpp_) * ncols_;
      for (std::size_t c = 0; c < ncols_; ++c) {
        patch_sum_[c] += ring_sum_[base + c];
        patch_sq_[c] += ring_sq_[base + c];
      }
    }
    const double area = static_cast<double>(p_) * p_;
    simd().variances_of(patch_sum_.data(), patch_sq_.data(), area,
                        d_.variances.data() + static_cast<std::size_t>(first / cps_) * ncols_, ncols_);
  }

  DenseDescriptors& d_;
  const int p_, cell_, cpp_, cps_, cell_cols_;  // cpp: cells per patch side, cps: cells per step
  const std::size_t row_n_, ncols_;
  std::vector<CellT> cells_;
  std::vector<HsT> ring_;
  std::vector<std::uint32_t> cell_sum_, cell_sq_;
  std::vector<std::uint32_t> col_sum_, col_sq_;  // only for cells other than 8x8
  std::vector<std::uint32_t> ring_sum_, ring_sq_;
  std::vector<std::uint32_t> patch_sum_, patch_sq_;
  std::vector<const HsT*> rows_of_patch_;
  std::vector<const CellT*> cells_of_patch_;
  bool cleared_ = true;  // cells are zero (fresh, or cleared by the last horizontal pass)
};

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
  DenseDescriptors d = prepare(gray, params, /*zero_histograms=*/false);
  const cv::Mat1b ct = census_transform(gray);
  const int cell = std::gcd(params.patch_size, params.step);
  if (cell * cell <= 255 && params.patch_size * cell <= 255) {
    DenseFast<std::uint8_t, std::uint8_t>(params, d).run(gray, ct);
  } else if (cell * cell <= 255) {
    DenseFast<std::uint8_t, std::uint16_t>(params, d).run(gray, ct);
  } else {
    DenseFast<std::uint16_t, std::uint16_t>(params, d).run(gray, ct);
  }
  return d;
}

DenseDescriptors dense_centrist_naive(const cv::Mat1b& gray, const DenseParams& params) {
  DenseDescriptors d = prepare(gray, params, /*zero_histograms=*/true);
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
          patch_variance(sum, sum_sq, static_cast<double>(params.patch_size) * params.patch_size);
    }
  }
  return d;
}

}  // namespace centrist::core
