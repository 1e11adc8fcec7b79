// Lane-interleaved linear models of one level (kernels/isa_kernels.hpp):
// the kLinearLanes decision values of a sparse row, and its update of the
// weights. Bound by the weights they stream, kLinearLanes per non-zero.
//
// The dot keeps four partial sums (non-zero k into sum k % 4, added in a
// fixed order at the end): the same bits on every level, and four
// independent chains hide the latency of the additions. No contraction of
// products into fused multiply-adds (the build sets -ffp-contract=off for
// these sources), so every level rounds the same way.
#include <cstddef>
#include <cstdint>

#include "core/simd.hpp"
#include "kernels/isa_kernels.hpp"

namespace centrist::kernels::detail::CENTRIST_ISA_NAME {
namespace {

constexpr std::size_t L = kLinearLanes;

[[gnu::always_inline]] inline void add_product(double v, const float* w, double* acc) noexcept {
  for (std::size_t t = 0; t < L; ++t) acc[t] += v * static_cast<double>(w[t]);
}

void lanes_dot(const std::uint32_t* index, const float* values, std::size_t n, const float* W, double* g) noexcept {
  double acc[4][L] = {};
  std::size_t k = 0;
  for (; k + 4 <= n; k += 4) {
    for (std::size_t u = 0; u < 4; ++u) add_product(values[k + u], W + static_cast<std::size_t>(index[k + u]) * L, acc[u]);
  }
  for (std::size_t u = 0; k < n; ++k, ++u) add_product(values[k], W + static_cast<std::size_t>(index[k]) * L, acc[u]);
  for (std::size_t t = 0; t < L; ++t) g[t] = (acc[0][t] + acc[1][t]) + (acc[2][t] + acc[3][t]);
}

// The local copy of delta (and __restrict__: W aliases neither values nor
// delta) lets the compiler keep the lanes in registers.
void lanes_add(const std::uint32_t* index, const float* values, std::size_t n, const double* delta,
               float* __restrict__ W) noexcept {
  double d[L];
  for (std::size_t t = 0; t < L; ++t) d[t] = delta[t];
  for (std::size_t k = 0; k < n; ++k) {
    const double v = values[k];
    float* __restrict__ w = W + static_cast<std::size_t>(index[k]) * L;
    for (std::size_t t = 0; t < L; ++t) w[t] = static_cast<float>(static_cast<double>(w[t]) + d[t] * v);
  }
}

}  // namespace

void add_lane_kernels(IsaKernels& t) noexcept {
  t.lanes_dot = lanes_dot;
  t.lanes_add = lanes_add;
}

}  // namespace centrist::kernels::detail::CENTRIST_ISA_NAME
