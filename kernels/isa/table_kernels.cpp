// Construction of the HIK count tables of one level (kernels/hik_tables.hpp):
// per bin, suffix sums of the value counts, then prefix sums of those,
//   G[v] = sum_{x >= v} C[x],   T[v] = sum_{u = 1..v} G[u] = sum_x min(v, x) C[x],
// and the self sums sum_v C[v] T[v]. Rows of kBlock uint32 lanes,
// element-wise (integers: the same on every level).
//
// No standard-library templates here (core/simd.hpp says why).
#include <cstddef>
#include <cstdint>

#include "core/simd.hpp"
#include "kernels/isa/level.hpp"

namespace centrist::kernels::detail::CENTRIST_ISA_NAME {
namespace {

using namespace centrist::simd;

constexpr int kBlockVectors = kBlock / kFloatLanes;

[[gnu::always_inline]] inline void copy_row(std::uint32_t* __restrict dst, const std::uint32_t* __restrict a) noexcept {
  for (int v = 0; v < kBlockVectors; ++v) store(dst + v * kFloatLanes, load<VU>(a + v * kFloatLanes));
}

// dst = a + b (dst may be b).
[[gnu::always_inline]] inline void add_row(std::uint32_t* dst, const std::uint32_t* a, const std::uint32_t* b) noexcept {
  for (int v = 0; v < kBlockVectors; ++v)
    store(dst + v * kFloatLanes, load<VU>(a + v * kFloatLanes) + load<VU>(b + v * kFloatLanes));
}

void tables_from_counts(const std::uint32_t* counts, int values_per_bin, int bin_begin, int bin_end,
                        std::uint32_t* table) noexcept {
  const int V = values_per_bin;
  for (int d = bin_begin; d < bin_end; ++d) {
    const std::ptrdiff_t base = static_cast<std::ptrdiff_t>(d) * V * kBlock;
    std::uint32_t* t = table + base;
    const std::uint32_t* c = counts + base;
    for (int l = 0; l < kBlock; ++l) t[l] = 0;
    if (V < 2) continue;
    copy_row(t + (V - 1) * kBlock, c + (V - 1) * kBlock);
    for (int v = V - 2; v >= 1; --v) add_row(t + v * kBlock, t + (v + 1) * kBlock, c + v * kBlock);
    for (int v = 2; v < V; ++v) add_row(t + v * kBlock, t + (v - 1) * kBlock, t + v * kBlock);
  }
}

void self_sums(const std::uint32_t* counts, const std::uint32_t* table, int values_per_bin, int bin_begin, int bin_end,
               std::uint64_t* out) noexcept {
  std::uint64_t acc[kBlock] = {};
  const std::ptrdiff_t end = static_cast<std::ptrdiff_t>(bin_end) * values_per_bin * kBlock;
  for (std::ptrdiff_t r = static_cast<std::ptrdiff_t>(bin_begin) * values_per_bin * kBlock; r < end; r += kBlock) {
    const std::uint32_t* __restrict c = counts + r;
    const std::uint32_t* __restrict t = table + r;
    for (int l = 0; l < kBlock; ++l) acc[l] += static_cast<std::uint64_t>(c[l]) * t[l];
  }
  for (int l = 0; l < kBlock; ++l) out[l] += acc[l];
}

}  // namespace

void add_table_kernels(IsaKernels& t) noexcept {
  t.tables_from_counts = tables_from_counts;
  t.self_sums = self_sums;
}

}  // namespace centrist::kernels::detail::CENTRIST_ISA_NAME
