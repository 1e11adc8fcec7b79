// Construction of the HIK count tables of one level (kernels/hik_tables.hpp):
// per bin, suffix sums of the value counts, then prefix sums of those,
//   G[v] = sum_{x >= v} C[x],   T[v] = sum_{u = 1..v} G[u] = sum_x min(v, x) C[x],
// and the self sums sum_v C[v] T[v]. Element-wise over the outputs of a
// row (integers: the same on every level).
//
// No standard-library templates here (core/simd.hpp says why).
#include <cstddef>
#include <cstdint>

#include "core/simd.hpp"
#include "kernels/isa_kernels.hpp"

namespace centrist::kernels::detail::CENTRIST_ISA_NAME {
namespace {

using namespace centrist::simd;

// dst = a + b over n entries (dst may be b); n is a multiple of kBlock.
[[gnu::always_inline]] inline void add_row(std::uint32_t* dst, const std::uint32_t* a, const std::uint32_t* b,
                                           int n) noexcept {
  for (int i = 0; i < n; i += kFloatLanes) store(dst + i, load<VU>(a + i) + load<VU>(b + i));
}

void tables_from_counts(const std::uint32_t* counts, int values_per_bin, int mpad, int bin_begin, int bin_end,
                        std::uint32_t* table) noexcept {
  const int V = values_per_bin;
  for (int d = bin_begin; d < bin_end; ++d) {
    const std::ptrdiff_t base = static_cast<std::ptrdiff_t>(d) * V * mpad;
    std::uint32_t* t = table + base;
    const std::uint32_t* c = counts + base;
    for (int m = 0; m < mpad; ++m) t[m] = 0;
    if (V < 2) continue;
    // G[v] = #{x >= v} by a suffix sum, then T[v] = T[v-1] + G[v].
    for (int m = 0; m < mpad; ++m) t[(V - 1) * mpad + m] = c[(V - 1) * mpad + m];
    for (int v = V - 2; v >= 1; --v) add_row(t + v * mpad, t + (v + 1) * mpad, c + v * mpad, mpad);
    for (int v = 2; v < V; ++v) add_row(t + v * mpad, t + (v - 1) * mpad, t + v * mpad, mpad);
  }
}

void self_sums(const std::uint32_t* counts, const std::uint32_t* table, int values_per_bin, int mpad, int bin_begin,
               int bin_end, std::uint64_t* __restrict out) noexcept {
  const std::ptrdiff_t end = static_cast<std::ptrdiff_t>(bin_end) * values_per_bin;
  for (std::ptrdiff_t r = static_cast<std::ptrdiff_t>(bin_begin) * values_per_bin; r < end; ++r) {
    const std::uint32_t* __restrict c = counts + r * mpad;
    const std::uint32_t* __restrict t = table + r * mpad;
    for (int m = 0; m < mpad; ++m) out[m] += static_cast<std::uint64_t>(c[m]) * t[m];
  }
}

}  // namespace

void add_table_kernels(IsaKernels& t) noexcept {
  t.tables_from_counts = tables_from_counts;
  t.self_sums = self_sums;
}

}  // namespace centrist::kernels::detail::CENTRIST_ISA_NAME
