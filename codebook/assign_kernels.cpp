#include "codebook/assign_kernels.hpp"

#include <cstring>
#include <vector>

#include <tbb/parallel_for.h>

#include "core/simd.hpp"

namespace centrist::codebook::detail {

namespace {

// GCC vector types of 16 lanes: one zmm register with AVX-512, two ymm with
// AVX2, four xmm otherwise (each target_clones version lowers them itself).
// Accumulators live in registers across the loop over non-zero bins.
typedef float v16f __attribute__((vector_size(64)));
typedef std::uint32_t v16u __attribute__((vector_size(64)));
// The same for unaligned loads and stores through any pointer.
typedef float v16f_u __attribute__((vector_size(64), aligned(4), may_alias));
typedef std::uint32_t v16u_u __attribute__((vector_size(64), aligned(4), may_alias));

#define CENTRIST_LOADF(p) (*reinterpret_cast<const v16f_u*>(p))
#define CENTRIST_LOADU(p) (*reinterpret_cast<const v16u_u*>(p))
#define CENTRIST_STORE16(p, v) std::memcpy((p), &(v), sizeof(v))

}  // namespace

CENTRIST_MULTIVERSION
void dot_float(const std::uint8_t* bins, const std::uint16_t* values, int nnz, const float* table, int kpad,
               float* acc) {
  int c = 0;
  for (; c + 4 * kLanes <= kpad; c += 4 * kLanes) {
    v16f a0 = {}, a1 = {}, a2 = {}, a3 = {};
    for (int t = 0; t < nnz; ++t) {
      const float x = values[t];
      const float* row = table + static_cast<std::ptrdiff_t>(bins[t]) * kpad + c;
      a0 += x * CENTRIST_LOADF(row);
      a1 += x * CENTRIST_LOADF(row + kLanes);
      a2 += x * CENTRIST_LOADF(row + 2 * kLanes);
      a3 += x * CENTRIST_LOADF(row + 3 * kLanes);
    }
    CENTRIST_STORE16(acc + c, a0);
    CENTRIST_STORE16(acc + c + kLanes, a1);
    CENTRIST_STORE16(acc + c + 2 * kLanes, a2);
    CENTRIST_STORE16(acc + c + 3 * kLanes, a3);
  }
  for (; c < kpad; c += kLanes) {
    v16f a0 = {};
    for (int t = 0; t < nnz; ++t)
      a0 += static_cast<float>(values[t]) * CENTRIST_LOADF(table + static_cast<std::ptrdiff_t>(bins[t]) * kpad + c);
    CENTRIST_STORE16(acc + c, a0);
  }
}

CENTRIST_MULTIVERSION
void dot_float16(const std::uint8_t* bins, const std::uint16_t* values, int nnz, const float* table, int kpad, int col,
                 float* acc16) {
  v16f a0 = {};
  for (int t = 0; t < nnz; ++t)
    a0 += static_cast<float>(values[t]) * CENTRIST_LOADF(table + static_cast<std::ptrdiff_t>(bins[t]) * kpad + col);
  CENTRIST_STORE16(acc16, a0);
}

CENTRIST_MULTIVERSION
void table_sum_u32_16(const std::uint8_t* bins, const std::uint16_t* values, int nnz, const std::uint32_t* table,
                      int stride_v, int kpad, int col, std::uint32_t* acc16) {
  v16u a0 = {};
  for (int t = 0; t < nnz; ++t)
    a0 += CENTRIST_LOADU(table + (static_cast<std::ptrdiff_t>(bins[t]) * stride_v + values[t]) * kpad + col);
  CENTRIST_STORE16(acc16, a0);
}

CENTRIST_MULTIVERSION
void table_sum_u32(const std::uint8_t* bins, const std::uint16_t* values, int nnz, const std::uint32_t* table,
                   int stride_v, int kpad, std::uint32_t* acc) {
  int c = 0;
  for (; c + 4 * kLanes <= kpad; c += 4 * kLanes) {
    v16u a0 = {}, a1 = {}, a2 = {}, a3 = {};
    for (int t = 0; t < nnz; ++t) {
      const std::uint32_t* row = table + (static_cast<std::ptrdiff_t>(bins[t]) * stride_v + values[t]) * kpad + c;
      a0 += CENTRIST_LOADU(row);
      a1 += CENTRIST_LOADU(row + kLanes);
      a2 += CENTRIST_LOADU(row + 2 * kLanes);
      a3 += CENTRIST_LOADU(row + 3 * kLanes);
    }
    CENTRIST_STORE16(acc + c, a0);
    CENTRIST_STORE16(acc + c + kLanes, a1);
    CENTRIST_STORE16(acc + c + 2 * kLanes, a2);
    CENTRIST_STORE16(acc + c + 3 * kLanes, a3);
  }
  for (; c < kpad; c += kLanes) {
    v16u a0 = {};
    for (int t = 0; t < nnz; ++t)
      a0 += CENTRIST_LOADU(table + (static_cast<std::ptrdiff_t>(bins[t]) * stride_v + values[t]) * kpad + c);
    CENTRIST_STORE16(acc + c, a0);
  }
}

CENTRIST_MULTIVERSION
void hik_tables_from_counts(const std::uint32_t* counts, int stride_v, int kpad, std::uint32_t* table, int d_begin,
                            int d_end) {
  for (int d = d_begin; d < d_end; ++d) {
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
void hik_self_sums(const std::uint32_t* counts, const std::uint32_t* table, int stride_v, int kpad, std::uint64_t* b,
                   int d_begin, int d_end) {
  for (int k = 0; k < kpad; ++k) b[k] = 0;
  const std::ptrdiff_t rows = static_cast<std::ptrdiff_t>(d_end) * stride_v;
  for (std::ptrdiff_t r = static_cast<std::ptrdiff_t>(d_begin) * stride_v; r < rows; ++r) {
    const std::uint32_t* __restrict c = counts + r * kpad;
    const std::uint32_t* __restrict t = table + r * kpad;
    std::uint64_t* __restrict o = b;
    for (int k = 0; k < kpad; ++k) o[k] += static_cast<std::uint64_t>(c[k]) * t[k];
  }
}

CENTRIST_MULTIVERSION
std::uint32_t dense_dot_u16(const std::uint16_t* x, const std::uint16_t* c) {
  std::uint32_t s = 0;
  for (int d = 0; d < 256; ++d) s += static_cast<std::uint32_t>(x[d]) * c[d];
  return s;
}

CENTRIST_MULTIVERSION
std::uint32_t dense_min_sum_u16(const std::uint16_t* x, const std::uint16_t* c) {
  std::uint32_t s = 0;
  for (int d = 0; d < 256; ++d) s += x[d] < c[d] ? x[d] : c[d];
  return s;
}

void hik_tables_and_sums(const std::uint32_t* counts, int stride_v, int kpad, std::uint32_t* table, std::uint64_t* b) {
  constexpr int kChunks = 16;  // fixed, so the partial sums are the same whatever the threads
  std::vector<std::uint64_t> partial(static_cast<std::size_t>(kChunks) * static_cast<std::size_t>(kpad));
  tbb::parallel_for(0, kChunks, [&](int c) {
    const int d0 = c * 256 / kChunks, d1 = (c + 1) * 256 / kChunks;
    hik_tables_from_counts(counts, stride_v, kpad, table, d0, d1);
    hik_self_sums(counts, table, stride_v, kpad, partial.data() + static_cast<std::size_t>(c) * static_cast<std::size_t>(kpad), d0, d1);
  });
  for (int k = 0; k < kpad; ++k) {
    std::uint64_t s = 0;
    for (int c = 0; c < kChunks; ++c) s += partial[static_cast<std::size_t>(c) * static_cast<std::size_t>(kpad) + static_cast<std::size_t>(k)];
    b[k] = s;
  }
}

CENTRIST_MULTIVERSION
double min_value(const double* v, int n) {
  // Eight lanes of independent minima (min is exact: the order is free).
  typedef double v8d __attribute__((vector_size(64)));
  typedef double v8d_u __attribute__((vector_size(64), aligned(8), may_alias));
  int j = 0;
  double m = v[0];
  if (n >= 8) {
    v8d acc = *reinterpret_cast<const v8d_u*>(v);
    for (j = 8; j + 8 <= n; j += 8) {
      const v8d x = *reinterpret_cast<const v8d_u*>(v + j);
      acc = x < acc ? x : acc;
    }
    for (int t = 0; t < 8; ++t) m = acc[t] < m ? acc[t] : m;
  }
  for (; j < n; ++j) m = v[j] < m ? v[j] : m;
  return m;
}

int first_equal(const double* v, int n, double m) {
  int j = 0;
  while (j < n && !(v[j] == m)) ++j;
  return j;
}

}  // namespace centrist::codebook::detail
