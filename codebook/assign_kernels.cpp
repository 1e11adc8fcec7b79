#include "codebook/assign_kernels.hpp"

#include "core/simd.hpp"

namespace centrist::codebook::detail {

CENTRIST_MULTIVERSION
void dot_float(const std::uint8_t* bins, const std::uint16_t* values, int nnz, const float* table, int kpad,
               float* acc) {
  for (int k = 0; k < kpad; ++k) acc[k] = 0.0f;
  for (int t = 0; t < nnz; ++t) {
    const float x = values[t];
    const float* __restrict row = table + static_cast<std::ptrdiff_t>(bins[t]) * kpad;
    float* __restrict a = acc;
    for (int k = 0; k < kpad; ++k) a[k] += x * row[k];
  }
}

CENTRIST_MULTIVERSION
void table_sum_u32(const std::uint8_t* bins, const std::uint16_t* values, int nnz, const std::uint32_t* table,
                   int stride_v, int kpad, std::uint32_t* acc) {
  for (int k = 0; k < kpad; ++k) acc[k] = 0;
  for (int t = 0; t < nnz; ++t) {
    const std::uint32_t* __restrict row =
        table + (static_cast<std::ptrdiff_t>(bins[t]) * stride_v + values[t]) * kpad;
    std::uint32_t* __restrict a = acc;
    for (int k = 0; k < kpad; ++k) a[k] += row[k];
  }
}

CENTRIST_MULTIVERSION
void hik_tables_from_counts(const std::uint32_t* counts, int stride_v, int kpad, std::uint32_t* table) {
  for (int d = 0; d < 256; ++d) {
    const std::ptrdiff_t base = static_cast<std::ptrdiff_t>(d) * stride_v * kpad;
    // G[v] = #{x_id >= v} by a suffix sum, then T[v] = T[v-1] + G[v].
    std::uint32_t* __restrict t0 = table + base;
    for (int k = 0; k < kpad; ++k) t0[k] = 0;
    if (stride_v < 2) continue;
    {
      std::uint32_t* __restrict top = table + base + static_cast<std::ptrdiff_t>(stride_v - 1) * kpad;
      const std::uint32_t* __restrict c = counts + base + static_cast<std::ptrdiff_t>(stride_v - 1) * kpad;
      for (int k = 0; k < kpad; ++k) top[k] = c[k];
    }
    for (int v = stride_v - 2; v >= 1; --v) {
      std::uint32_t* __restrict g = table + base + static_cast<std::ptrdiff_t>(v) * kpad;
      const std::uint32_t* __restrict above = g + kpad;
      const std::uint32_t* __restrict c = counts + base + static_cast<std::ptrdiff_t>(v) * kpad;
      for (int k = 0; k < kpad; ++k) g[k] = above[k] + c[k];
    }
    for (int v = 2; v < stride_v; ++v) {
      std::uint32_t* __restrict t = table + base + static_cast<std::ptrdiff_t>(v) * kpad;
      const std::uint32_t* __restrict below = t - kpad;
      for (int k = 0; k < kpad; ++k) t[k] += below[k];
    }
  }
}

CENTRIST_MULTIVERSION
void hik_self_sums(const std::uint32_t* counts, const std::uint32_t* table, int stride_v, int kpad, std::uint64_t* b) {
  for (int k = 0; k < kpad; ++k) b[k] = 0;
  const std::ptrdiff_t rows = static_cast<std::ptrdiff_t>(256) * stride_v;
  for (std::ptrdiff_t r = 0; r < rows; ++r) {
    const std::uint32_t* __restrict c = counts + r * kpad;
    const std::uint32_t* __restrict t = table + r * kpad;
    std::uint64_t* __restrict o = b;
    for (int k = 0; k < kpad; ++k) o[k] += static_cast<std::uint64_t>(c[k]) * t[k];
  }
}

int argmin(const double* score, int k) {
  int best = 0;
  double best_score = score[0];
  for (int j = 1; j < k; ++j) {
    if (score[j] < best_score) {
      best_score = score[j];
      best = j;
    }
  }
  return best;
}

}  // namespace centrist::codebook::detail
