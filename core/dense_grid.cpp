#include "core/dense_grid.hpp"

#include <algorithm>
#include <cstring>
#include <iterator>
#include <numeric>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "core/census_transform.hpp"
#include "core/simd.hpp"

// Hand-written AVX-512 pixel moments, chosen at run time; a build with
// -DCENTRIST_NO_MULTIVERSION uses (and tests) the portable loops only.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(CENTRIST_NO_MULTIVERSION)
#include <immintrin.h>
#define CENTRIST_HAVE_AVX512_MOMENTS 1
#else
#define CENTRIST_HAVE_AVX512_MOMENTS 0
#endif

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

inline float variance_of(double sum, double sum_sq, double count) {
  const double mean = sum / count;
  const double v = sum_sq / count - mean * mean;
  return static_cast<float>(v > 0.0 ? v : 0.0);
}

// variance_of over arrays of exact integer sums (vectorised). IEEE
// division and rounding give the same bits as the scalar calls of the naive
// loop; when the count is a power of two (256 for 16x16 patches) x / count
// and x * (1 / count) are the same number, and the multiply is 10x cheaper.
// uint32 holds any patch: at most 255^2 pixels of value^2 <= 255^2.
CENTRIST_MULTIVERSION
void variances_of(const std::uint32_t* sum, const std::uint32_t* sum_sq, double count, float* __restrict out,
                  std::size_t n) {
  const auto whole = static_cast<std::uint64_t>(count);
  if ((whole & (whole - 1)) == 0) {
    const double inv = 1.0 / count;
    for (std::size_t i = 0; i < n; ++i) {
      const double mean = static_cast<double>(sum[i]) * inv;
      const double v = static_cast<double>(sum_sq[i]) * inv - mean * mean;
      out[i] = static_cast<float>(v > 0.0 ? v : 0.0);
    }
    return;
  }
  for (std::size_t i = 0; i < n; ++i)
    out[i] = variance_of(static_cast<double>(sum[i]), static_cast<double>(sum_sq[i]), count);
}

// ---- Element-wise kernels (vectorised by GCC, one clone per ISA level) ----
// dst = a + b and dst += a for the three count widths the fast path uses.

CENTRIST_MULTIVERSION
void add2(std::uint8_t* __restrict dst, const std::uint8_t* a, const std::uint8_t* b, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) dst[i] = static_cast<std::uint8_t>(a[i] + b[i]);
}
CENTRIST_MULTIVERSION
void add2(std::uint16_t* __restrict dst, const std::uint8_t* a, const std::uint8_t* b, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) dst[i] = static_cast<std::uint16_t>(a[i] + b[i]);
}
CENTRIST_MULTIVERSION
void add2(std::uint16_t* __restrict dst, const std::uint16_t* a, const std::uint16_t* b, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) dst[i] = static_cast<std::uint16_t>(a[i] + b[i]);
}
CENTRIST_MULTIVERSION
void add_into(std::uint8_t* __restrict dst, const std::uint8_t* a, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) dst[i] = static_cast<std::uint8_t>(dst[i] + a[i]);
}
CENTRIST_MULTIVERSION
void add_into(std::uint16_t* __restrict dst, const std::uint8_t* a, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) dst[i] = static_cast<std::uint16_t>(dst[i] + a[i]);
}
CENTRIST_MULTIVERSION
void add_into(std::uint16_t* __restrict dst, const std::uint16_t* a, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) dst[i] = static_cast<std::uint16_t>(dst[i] + a[i]);
}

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
CENTRIST_MULTIVERSION
void append_sum(std::vector<std::uint16_t>& out, const std::uint8_t* a, const std::uint8_t* b, std::size_t n) {
  out.insert(out.end(), SumIterator{a, b}, SumIterator{a + n, b + n});
}

// hs[i] = cells[i] + cells[i + 256] for the default grid (patch = 2 cells
// of one step), clearing cells[i] on the way: the cell histograms are then
// zero again for the next cell row without a separate memset pass (the
// caller clears the last 256 counts). Reads run 256 ahead of the writes.
CENTRIST_MULTIVERSION
void add_pairs_and_clear(std::uint8_t* __restrict hs, std::uint8_t* cells, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    hs[i] = static_cast<std::uint8_t>(cells[i] + cells[i + kCentristBins]);
    cells[i] = 0;
  }
}

// Column sums of one image row into per-column accumulators:
// sum[x] += g[x], sq[x] += g[x]^2 (any cell size).
CENTRIST_MULTIVERSION
void add_pixel_moments(const std::uint8_t* __restrict g, std::uint32_t* __restrict sum, std::uint32_t* __restrict sq,
                       std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t v = g[i];
    sum[i] += v;
    sq[i] += v * v;
  }
}

// Pixel sums and sums of squares of 8 neighbouring 8x8 cells (a 64 x 8
// block starting at g), portable version: the block's column sums stay in
// registers (about 1.5x faster than column accumulators in memory).
CENTRIST_MULTIVERSION
void cell_moments_8x8(const std::uint8_t* g, std::size_t stride, std::uint32_t* __restrict sum,
                      std::uint32_t* __restrict sq) {
  std::uint16_t s[64] = {};
  std::uint32_t q[64] = {};
  for (int y = 0; y < 8; ++y) {
    const std::uint8_t* row = g + static_cast<std::size_t>(y) * stride;
    for (int i = 0; i < 64; ++i) {
      const std::uint16_t v = row[i];
      const auto v2 = static_cast<std::uint16_t>(v * v);  // <= 255^2: a 16-bit multiply
      s[i] = static_cast<std::uint16_t>(s[i] + v);
      q[i] += v2;
    }
  }
  for (int c = 0; c < 8; ++c) {
    std::uint32_t a = 0, b = 0;
    for (int k = 0; k < 8; ++k) {
      a += s[8 * c + k];
      b += q[8 * c + k];
    }
    sum[c] = a;
    sq[c] = b;
  }
}

#if CENTRIST_HAVE_AVX512_MOMENTS
// The same with AVX-512BW, 2x faster again: per 64-pixel row, one psadbw
// gives the 8 cells' row sums, two pmaddwd the squares summed in pairs.
__attribute__((target("avx512f,avx512bw"))) void cell_moments_8x8_avx512(const std::uint8_t* g, std::size_t stride,
                                                                         std::uint32_t* sum, std::uint32_t* sq) {
  const __m512i zero = _mm512_setzero_si512();
  __m512i s = zero, qa = zero, qb = zero;
  for (int y = 0; y < 8; ++y) {
    const std::uint8_t* row = g + static_cast<std::size_t>(y) * stride;
    const __m512i v = _mm512_loadu_si512(row);
    s = _mm512_add_epi64(s, _mm512_sad_epu8(v, zero));  // 64-bit lane c: cell c
    const __m512i lo = _mm512_cvtepu8_epi16(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(row)));
    const __m512i hi = _mm512_cvtepu8_epi16(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(row + 32)));
    qa = _mm512_add_epi32(qa, _mm512_madd_epi16(lo, lo));  // dwords 4c..4c+3: cell c (0..3)
    qb = _mm512_add_epi32(qb, _mm512_madd_epi16(hi, hi));  // cells 4..7
  }
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(sum), _mm512_maskz_cvtepi64_epi32(0xFF, s));
  // Dword pairs -> 64-bit lanes (2 per cell), then the two lanes of each cell.
  const __m512i low32 = _mm512_set1_epi64(0xFFFFFFFF);
  const __m512i a = _mm512_add_epi64(_mm512_and_si512(qa, low32), _mm512_maskz_srli_epi64(0xFF, qa, 32));
  const __m512i b = _mm512_add_epi64(_mm512_and_si512(qb, low32), _mm512_maskz_srli_epi64(0xFF, qb, 32));
  const __m512i even = _mm512_set_epi64(14, 12, 10, 8, 6, 4, 2, 0);
  const __m512i odd = _mm512_set_epi64(15, 13, 11, 9, 7, 5, 3, 1);
  const __m512i q = _mm512_add_epi64(_mm512_permutex2var_epi64(a, even, b), _mm512_permutex2var_epi64(a, odd, b));
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(sq), _mm512_maskz_cvtepi64_epi32(0xFF, q));
}

bool use_avx512_moments() {
  static const bool yes = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw");
  return yes;
}
#endif

// Pixel sums and sums of squares of the cells of one cell row (cell_cols
// cells of cell x cell pixels starting at g).
void cell_moments(const std::uint8_t* g, std::size_t stride, int cell, int cell_cols, std::uint32_t* sum,
                  std::uint32_t* sq, std::vector<std::uint32_t>& col_sum, std::vector<std::uint32_t>& col_sq) {
  if (cell == 8 && cell_cols >= 8) {
    // Blocks of 8 cells; the last block overlaps the previous one.
#if CENTRIST_HAVE_AVX512_MOMENTS
    const bool avx512 = use_avx512_moments();
#else
    constexpr bool avx512 = false;
#endif
    for (int c = 0;; c += 8) {
      if (c > cell_cols - 8) c = cell_cols - 8;
      const std::uint8_t* block = g + static_cast<std::size_t>(c) * 8;
#if CENTRIST_HAVE_AVX512_MOMENTS
      if (avx512) {
        cell_moments_8x8_avx512(block, stride, sum + c, sq + c);
      } else
#endif
      {
        cell_moments_8x8(block, stride, sum + c, sq + c);
      }
      if (c == cell_cols - 8) break;
    }
    return;
  }
  const std::size_t px = static_cast<std::size_t>(cell_cols) * cell;
  col_sum.assign(px, 0u);
  col_sq.assign(px, 0u);
  for (int y = 0; y < cell; ++y) add_pixel_moments(g + static_cast<std::size_t>(y) * stride, col_sum.data(), col_sq.data(), px);
  for (int c = 0; c < cell_cols; ++c) {
    std::uint32_t a = 0, b = 0;
    for (int k = 0; k < cell; ++k) {
      a += col_sum[static_cast<std::size_t>(c * cell + k)];
      b += col_sq[static_cast<std::size_t>(c * cell + k)];
    }
    sum[c] = a;
    sq[c] = b;
  }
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
void dense_fast(const cv::Mat1b& gray, const cv::Mat1b& ct, const DenseParams& params, DenseDescriptors& d) {
  const int p = params.patch_size;
  const int cell = std::gcd(p, params.step);
  const int cpp = p / cell;            // cells per patch side
  const int cps = params.step / cell;  // cells per step
  const int cell_cols = (d.grid_cols - 1) * cps + cpp;
  const int cell_rows = (d.grid_rows - 1) * cps + cpp;
  const auto bins = static_cast<std::size_t>(kCentristBins);
  const std::size_t cells_n = static_cast<std::size_t>(cell_cols) * bins;
  const std::size_t row_n = static_cast<std::size_t>(d.grid_cols) * bins;
  const auto ncols = static_cast<std::size_t>(d.grid_cols);

  // Scratch, O(cell_cols * 256 * (1 + cpp)) bytes: about 30 KB for a
  // 300-px-wide image, L1/L2-resident (large buffers would cost page faults).
  std::vector<CellT> cells(cells_n);
  std::vector<HsT> ring(static_cast<std::size_t>(cpp) * row_n);
  std::vector<std::uint32_t> cell_sum(static_cast<std::size_t>(cell_cols)), cell_sq(cell_sum.size());
  std::vector<std::uint32_t> col_sum, col_sq;  // only for cells other than 8x8
  std::vector<std::uint32_t> ring_sum(static_cast<std::size_t>(cpp) * ncols), ring_sq(ring_sum.size());
  std::vector<const HsT*> rows_of_patch(static_cast<std::size_t>(cpp));
  std::vector<const CellT*> cells_of_patch(static_cast<std::size_t>(cpp));
  std::vector<std::uint32_t> patch_sum(ncols), patch_sq(ncols);
  const double area = static_cast<double>(p) * p;
  bool cleared = true;  // cells are zero (fresh, or cleared by the last horizontal pass)

  for (int cy = 0; cy < cell_rows; ++cy) {
    // Cell rows that no patch row covers (step > patch) are skipped.
    if (cps > cpp && cy % cps >= cpp) continue;
    const auto slot = static_cast<std::size_t>(cy % cpp);
    if (!cleared) std::fill(cells.begin(), cells.end(), CellT{0});
    cleared = false;
    count_cells(ct.ptr(cy * cell), ct.step, cell, cell_cols, cells.data());
    cell_moments(gray.ptr(cy * cell + kCensusBorder) + kCensusBorder, gray.step, cell, cell_cols, cell_sum.data(),
                 cell_sq.data(), col_sum, col_sq);

    // Horizontal patch sums of this cell row: histograms and moments.
    HsT* hs = ring.data() + slot * row_n;
    if constexpr (std::is_same_v<CellT, std::uint8_t> && std::is_same_v<HsT, std::uint8_t>) {
      if (cps == 1 && cpp == 2) {
        // The default grid: cell_cols = grid_cols + 1.
        add_pairs_and_clear(hs, cells.data(), row_n);
        std::fill(cells.begin() + static_cast<std::ptrdiff_t>(row_n), cells.end(), CellT{0});
        cleared = true;
      }
    }
    if (cleared) {
      // Done above.
    } else if (cps == 1) {
      // Patch c covers cells c .. c + cpp - 1: whole-row shifted sums.
      for (int k = 0; k < cpp; ++k) cells_of_patch[static_cast<std::size_t>(k)] = cells.data() + k * bins;
      sum_rows(hs, cells_of_patch.data(), cpp, row_n);
    } else {
      for (int c = 0; c < d.grid_cols; ++c) {
        for (int k = 0; k < cpp; ++k)
          cells_of_patch[static_cast<std::size_t>(k)] = cells.data() + static_cast<std::size_t>(c * cps + k) * bins;
        sum_rows(hs + static_cast<std::size_t>(c) * bins, cells_of_patch.data(), cpp, bins);
      }
    }
    std::uint32_t* rs = ring_sum.data() + slot * ncols;
    std::uint32_t* rq = ring_sq.data() + slot * ncols;
    for (int c = 0; c < d.grid_cols; ++c) {
      std::uint32_t s = 0, q = 0;
      for (int k = 0; k < cpp; ++k) {
        s += cell_sum[static_cast<std::size_t>(c * cps + k)];
        q += cell_sq[static_cast<std::size_t>(c * cps + k)];
      }
      rs[c] = s;
      rq[c] = q;
    }

    // Patch row r covers cell rows r*cps .. r*cps + cpp - 1: complete now?
    const int first = cy - cpp + 1;
    if (first < 0 || first % cps != 0 || first / cps >= d.grid_rows) continue;
    const int r = first / cps;
    for (int k = 0; k < cpp; ++k)
      rows_of_patch[static_cast<std::size_t>(k)] = ring.data() + static_cast<std::size_t>((first + k) % cpp) * row_n;
    if constexpr (std::is_same_v<HsT, std::uint8_t>) {
      if (cpp == 2) {
        append_sum(d.histograms, rows_of_patch[0], rows_of_patch[1], row_n);
      }
    }
    if (!(std::is_same_v<HsT, std::uint8_t> && cpp == 2)) {
      const std::size_t at = d.histograms.size();
      d.histograms.resize(at + row_n);  // within the reserved capacity: no reallocation
      sum_rows(d.histograms.data() + at, rows_of_patch.data(), cpp, row_n);
    }
    std::fill(patch_sum.begin(), patch_sum.end(), 0u);
    std::fill(patch_sq.begin(), patch_sq.end(), 0u);
    for (int k = 0; k < cpp; ++k) {
      const std::size_t base = static_cast<std::size_t>((first + k) % cpp) * ncols;
      for (std::size_t c = 0; c < ncols; ++c) {
        patch_sum[c] += ring_sum[base + c];
        patch_sq[c] += ring_sq[base + c];
      }
    }
    variances_of(patch_sum.data(), patch_sq.data(), area, d.variances.data() + static_cast<std::size_t>(r) * ncols, ncols);
  }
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
  DenseDescriptors d = prepare(gray, params, /*zero_histograms=*/false);
  const cv::Mat1b ct = census_transform(gray);
  const int cell = std::gcd(params.patch_size, params.step);
  if (cell * cell <= 255 && params.patch_size * cell <= 255) {
    dense_fast<std::uint8_t, std::uint8_t>(gray, ct, params, d);
  } else if (cell * cell <= 255) {
    dense_fast<std::uint8_t, std::uint16_t>(gray, ct, params, d);
  } else {
    dense_fast<std::uint16_t, std::uint16_t>(gray, ct, params, d);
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
          variance_of(sum, sum_sq, static_cast<double>(params.patch_size) * params.patch_size);
    }
  }
  return d;
}

}  // namespace centrist::core
