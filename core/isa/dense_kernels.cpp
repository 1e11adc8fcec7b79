// Element-wise loops of dense CENTRIST for one level (core/isa_kernels.hpp,
// core/dense_grid.cpp): count additions, pixel moments, variances.
//
// No standard-library templates here (core/simd.hpp says why).
#include <cstddef>
#include <cstdint>

#if defined(__AVX512BW__)
#include <immintrin.h>
#endif

#include "core/isa_kernels.hpp"

namespace centrist::core::detail::CENTRIST_ISA_NAME {
namespace {

template <class D, class S>
void add2(D* __restrict dst, const S* a, const S* b, std::size_t n) noexcept {
  for (std::size_t i = 0; i < n; ++i) dst[i] = static_cast<D>(a[i] + b[i]);
}

template <class D, class S>
void add_into(D* __restrict dst, const S* a, std::size_t n) noexcept {
  for (std::size_t i = 0; i < n; ++i) dst[i] = static_cast<D>(dst[i] + a[i]);
}

// Reads run 256 ahead of the writes.
void add_pairs_and_clear(std::uint8_t* __restrict hs, std::uint8_t* cells, std::size_t n) noexcept {
  for (std::size_t i = 0; i < n; ++i) {
    hs[i] = static_cast<std::uint8_t>(cells[i] + cells[i + 256]);
    cells[i] = 0;
  }
}

void add_pixel_moments(const std::uint8_t* __restrict g, std::uint32_t* __restrict sum, std::uint32_t* __restrict sq,
                       std::size_t n) noexcept {
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t v = g[i];
    sum[i] += v;
    sq[i] += v * v;
  }
}

#if defined(__AVX512BW__)
// Per 64-pixel row, one psadbw gives the 8 cells' row sums, two pmaddwd the
// squares summed in pairs (2x faster than the portable loop below).
void cell_moments_8x8(const std::uint8_t* g, std::size_t stride, std::uint32_t* sum, std::uint32_t* sq) noexcept {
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
#else
// The block's column sums stay in registers (about 1.5x faster than column
// accumulators in memory).
void cell_moments_8x8(const std::uint8_t* g, std::size_t stride, std::uint32_t* __restrict sum,
                      std::uint32_t* __restrict sq) noexcept {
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
#endif

// IEEE division and rounding give the same bits as the scalar variance of
// the naive loop; when the count is a power of two (256 for 16x16 patches)
// x / count and x * (1 / count) are the same number, and the multiply is
// 10x cheaper. uint32 holds any patch: at most 255^2 pixels of value^2 <= 255^2.
void variances_of(const std::uint32_t* sum, const std::uint32_t* sum_sq, double count, float* __restrict out,
                  std::size_t n) noexcept {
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
  for (std::size_t i = 0; i < n; ++i) {
    const double mean = static_cast<double>(sum[i]) / count;
    const double v = static_cast<double>(sum_sq[i]) / count - mean * mean;
    out[i] = static_cast<float>(v > 0.0 ? v : 0.0);
  }
}

}  // namespace

void add_dense_kernels(IsaKernels& t) noexcept {
  t.add2_u8 = add2<std::uint8_t, std::uint8_t>;
  t.add2_u8_u16 = add2<std::uint16_t, std::uint8_t>;
  t.add2_u16 = add2<std::uint16_t, std::uint16_t>;
  t.add_into_u8 = add_into<std::uint8_t, std::uint8_t>;
  t.add_into_u8_u16 = add_into<std::uint16_t, std::uint8_t>;
  t.add_into_u16 = add_into<std::uint16_t, std::uint16_t>;
  t.add_pairs_and_clear = add_pairs_and_clear;
  t.add_pixel_moments = add_pixel_moments;
  t.cell_moments_8x8 = cell_moments_8x8;
  t.variances_of = variances_of;
}

}  // namespace centrist::core::detail::CENTRIST_ISA_NAME
