// Dense pair kernels of one level (kernels/isa_kernels.hpp): float lane
// sums, 8- and 16-bit integer sums, and the element-wise row additions of
// the weighted HIK sums.
//
// Float sums keep 16 independent lane partial sums and add them up in one
// fixed order at the end, so every level gives the same bits (the lanes are
// the same numbers whether they sit in one zmm, two ymm or four xmm
// registers; no contraction, no reassociation). Several pairs share the
// loads of `a`; the number of pairs per pass is what fits the level's
// registers (16 lanes x pairs accumulators plus the loads).
//
// No standard-library templates here (their out-of-line copies would be
// shared with other levels by name; core/simd.hpp).
#include <cstddef>
#include <cstdint>

#include "core/simd.hpp"
#include "kernels/isa_kernels.hpp"
#include "kernels/kernel_terms.hpp"

namespace centrist::kernels::detail::CENTRIST_ISA_NAME {
namespace {

using namespace centrist::simd;
using namespace centrist::kernels::terms;

constexpr std::size_t kLanes = 16;
// Pairs per pass: 4 x 16 float lanes are 4 zmm or 8 ymm registers, but all
// 16 xmm registers at SSE, where 2 pairs keep room for the loads.
constexpr int kPairs = kVectorBytes >= 32 ? 4 : 2;

// out[p] = sum over i of term(a_i, b[p]_i) for P pairs: 16 lane sums each,
// then the lanes in order 0..15 plus the tail.
template <int P, typename Term>
[[gnu::always_inline]] inline void lane_sums(const float* a, const float* const* b, std::size_t n, Term term,
                                             float* out) noexcept {
  float acc[P][kLanes] = {};
  std::size_t i = 0;
  for (; i + kLanes <= n; i += kLanes) {
    for (std::size_t k = 0; k < kLanes; ++k) {
      const float x = a[i + k];
      for (int p = 0; p < P; ++p) acc[p][k] += term(x, b[p][i + k]);
    }
  }
  for (int p = 0; p < P; ++p) {
    float tail = 0.0f;
    for (std::size_t j = i; j < n; ++j) tail += term(a[j], b[p][j]);
    float s = 0.0f;
    for (std::size_t k = 0; k < kLanes; ++k) s += acc[p][k];
    out[p] = s + tail;
  }
}

template <typename Term>
float one_pair(const float* a, const float* b, std::size_t n) noexcept {
  float out;
  lane_sums<1>(a, &b, n, Term{}, &out);
  return out;
}

template <typename Term>
void four_pairs(const float* a, const float* const* b, std::size_t n, float* out) noexcept {
  for (int p = 0; p < 4; p += kPairs) lane_sums<kPairs>(a, b + p, n, Term{}, out + p);
}

// 32 lanes of 16-bit sums per pair, widened every 8192 entries (a lane
// then holds at most 256 values of at most 255).
template <int P>
void hik_u8_pairs(const std::uint8_t* a, const std::uint8_t* const* b, std::size_t n, std::uint32_t* out) noexcept {
  constexpr std::size_t L = 32;
  std::uint32_t total[P] = {};
  std::size_t i = 0;
  const std::size_t whole = n - n % L;
  while (i < whole) {
    const std::size_t stop = whole - i > 8192 ? i + 8192 : whole;
    std::uint16_t acc[P][L] = {};
    for (; i < stop; i += L) {
      for (std::size_t k = 0; k < L; ++k) {
        const std::uint8_t x = a[i + k];
        for (int p = 0; p < P; ++p) {
          const std::uint8_t y = b[p][i + k];
          acc[p][k] = static_cast<std::uint16_t>(acc[p][k] + (y < x ? y : x));
        }
      }
    }
    for (int p = 0; p < P; ++p)
      for (std::size_t k = 0; k < L; ++k) total[p] += acc[p][k];
  }
  for (; i < n; ++i)
    for (int p = 0; p < P; ++p) total[p] += b[p][i] < a[i] ? b[p][i] : a[i];
  for (int p = 0; p < P; ++p) out[p] = total[p];
}

void hik_u8_x4(const std::uint8_t* a, const std::uint8_t* const* b, std::size_t n, std::uint32_t* out) noexcept {
  for (int p = 0; p < 4; p += kPairs) hik_u8_pairs<kPairs>(a, b + p, n, out + p);
}

std::uint32_t dot_u16(const std::uint16_t* a, const std::uint16_t* b, std::size_t n) noexcept {
  std::uint32_t s = 0;
  for (std::size_t i = 0; i < n; ++i) s += static_cast<std::uint32_t>(a[i]) * b[i];
  return s;
}

std::uint32_t hik_u16(const std::uint16_t* a, const std::uint16_t* b, std::size_t n) noexcept {
  std::uint32_t s = 0;
  for (std::size_t i = 0; i < n; ++i) s += a[i] < b[i] ? a[i] : b[i];
  return s;
}

void add_rows(const double* const* rows, const double* s, std::size_t count, std::size_t M, double* out) noexcept {
  for (std::size_t r = 0; r < count; ++r) {
    const double* row = rows[r];
    const double v = s[r];
    for (std::size_t m = 0; m < M; ++m) out[m] += row[m] + v * row[M + m];
  }
}

}  // namespace

void add_pair_kernels(IsaKernels& t) noexcept {
  t.hik = one_pair<MinTerm>;
  t.dot = one_pair<ProductTerm>;
  t.squared_distance = one_pair<SquaredDifferenceTerm>;
  t.chi2 = one_pair<Chi2Term>;
  t.l1_distance = one_pair<AbsoluteDifferenceTerm>;
  t.hik_x4 = four_pairs<MinTerm>;
  t.dot_x4 = four_pairs<ProductTerm>;
  t.squared_distance_x4 = four_pairs<SquaredDifferenceTerm>;
  t.chi2_x4 = four_pairs<Chi2Term>;
  t.hik_u8_x4 = hik_u8_x4;
  t.dot_u16 = dot_u16;
  t.hik_u16 = hik_u16;
  t.add_rows = add_rows;
}

}  // namespace centrist::kernels::detail::CENTRIST_ISA_NAME
