// Sparse-query kernels of one level (kernels/isa_kernels.hpp): dot products
// and HIK table sums of a sparse patch against all outputs of a column
// table, arg-min selection, and the running sums of codeword maps.
//
// Register blocking: a pass over the query's non-zeros accumulates R
// vectors of outputs, R as large as the level's registers allow (13 of the
// 16 ymm / xmm registers, 28 of the 32 zmm), and the passes are balanced:
// K = 200 outputs (208 padded) take one pass of 13 zmm with AVX-512, two of
// 13 ymm with AVX2 and four of 13 xmm with SSE. The accumulators then stay
// in registers; each non-zero costs one broadcast and R multiply-adds with
// a memory operand.
//
// Exactness: the dot products are sums of integer products below 2^24, exact
// in float with or without fused multiply-add and in any order, so the
// kernels use FMA where the level has it. Table sums are uint32.
//
// No standard-library templates here (core/simd.hpp says why).
#include <cstddef>
#include <cstdint>
#include <limits>
#include <utility>

#if defined(__x86_64__)
#include <immintrin.h>
#endif
#if defined(__x86_64__) && (defined(__FMA__) || defined(__AVX512F__))
#define CENTRIST_KERNEL_FMA 1
#endif

#include "core/simd.hpp"
#include "kernels/isa_kernels.hpp"

namespace centrist::kernels::detail::CENTRIST_ISA_NAME {
namespace {

using namespace centrist::simd;

constexpr int kMaxPass = kRegisters >= 32 ? 28 : 13;  // accumulators per pass
constexpr int kBlockVectors = kBlock / kFloatLanes;   // vectors of 32-bit lanes per block

// a * b + c; exact here (integers below 2^24), so fused or not is the same number.
[[gnu::always_inline]] inline VF mul_add(VF a, VF b, VF c) noexcept {
#if defined(CENTRIST_KERNEL_FMA) && defined(__AVX512F__)
  return reinterpret_cast<VF>(
      _mm512_fmadd_ps(reinterpret_cast<__m512>(a), reinterpret_cast<__m512>(b), reinterpret_cast<__m512>(c)));
#elif defined(CENTRIST_KERNEL_FMA)
  return reinterpret_cast<VF>(
      _mm256_fmadd_ps(reinterpret_cast<__m256>(a), reinterpret_cast<__m256>(b), reinterpret_cast<__m256>(c)));
#else
  return a * b + c;
#endif
}

// Applies f(integral_constant<r>) for r = 0..R-1, unrolled at compile time.
template <int R, class F>
[[gnu::always_inline]] inline void unrolled(F&& f) noexcept {
  [&]<int... r>(std::integer_sequence<int, r...>) { (f(std::integral_constant<int, r>{}), ...); }(
      std::make_integer_sequence<int, R>{});
}

// ---- dot products -----------------------------------------------------------

// out[col, col + R lanes) = sum_t values[t] * table[bins[t] * mpad + col ...].
template <int R>
void dot_pass(const std::uint8_t* bins, const std::uint16_t* values, int nnz, const float* table, int mpad, int col,
              float* out) noexcept {
  VF acc[R];
  unrolled<R>([&](auto r) { acc[r] = VF{}; });
  const float* base = table + col;
  for (int t = 0; t < nnz; ++t) {
    const VF x = splat<VF>(static_cast<float>(values[t]));
    const float* row = base + static_cast<std::ptrdiff_t>(bins[t]) * mpad;
    unrolled<R>([&](auto r) { acc[r] = mul_add(x, load<VF>(row + r * kFloatLanes), acc[r]); });
  }
  unrolled<R>([&](auto r) { store(out + col + r * kFloatLanes, acc[r]); });
}

using DotPass = void (*)(const std::uint8_t*, const std::uint16_t*, int, const float*, int, int, float*) noexcept;

template <class Seq>
struct DotPasses;
template <int... I>
struct DotPasses<std::integer_sequence<int, I...>> {
  static constexpr DotPass pass[] = {&dot_pass<I + 1>...};
};

void sparse_dot(const std::uint8_t* bins, const std::uint16_t* values, int nnz, const float* table, int mpad,
                float* out) noexcept {
  const int vectors = mpad / kFloatLanes;
  const int passes = (vectors + kMaxPass - 1) / kMaxPass;
  int col = 0;
  for (int p = 0; p < passes; ++p) {
    const int r = vectors / passes + (p < vectors % passes ? 1 : 0);
    DotPasses<std::make_integer_sequence<int, kMaxPass>>::pass[r - 1](bins, values, nnz, table, mpad, col, out);
    col += r * kFloatLanes;
  }
}

// Outputs [col, col + V lanes) of one query, its non-zeros dealt round-robin
// to C independent partial sums (enough chains of multiply-adds to hide
// their latency); their sum is exact (integers below 2^24).
template <int V, int C, class Value>
[[gnu::always_inline]] inline void block_dots(const std::uint8_t* bins, const Value* values, int nnz,
                                              const float* table, int mpad, int col, float* out) noexcept {
  VF acc[C][V];
  unrolled<C>([&](auto c) { unrolled<V>([&](auto v) { acc[c][v] = VF{}; }); });
  const float* base = table + col;
  const auto add = [&](int t, auto c) {
    const VF x = splat<VF>(static_cast<float>(values[t]));
    const float* row = base + static_cast<std::ptrdiff_t>(bins[t]) * mpad;
    unrolled<V>([&](auto v) { acc[c][v] = mul_add(x, load<VF>(row + v * kFloatLanes), acc[c][v]); });
  };
  int t = 0;
  for (; t + C <= nnz; t += C) unrolled<C>([&](auto c) { add(t + c, c); });
  for (; t < nnz; ++t) add(t, std::integral_constant<int, 0>{});
  unrolled<V>([&](auto v) {
    VF s = acc[0][v];
    unrolled<C - 1>([&](auto c) { s += acc[c + 1][v]; });
    store(out + v * kFloatLanes, s);
  });
}

void sparse_dot_block(const std::uint8_t* bins, const std::uint16_t* values, int nnz, const float* table, int mpad,
                      int block, float* out) noexcept {
  constexpr int kChains = kBlockVectors >= 4 ? 1 : 4 / kBlockVectors;
  block_dots<kBlockVectors, kChains>(bins, values, nnz, table, mpad, block * kBlock, out);
}

// Many queries against the block-major table: passes of up to kManyBlocks
// blocks (256 rows x kManyBlocks x kBlock floats: 32 KB with AVX-512, 48 KB
// with AVX2, 16 KB with SSE, about L1), every query of the group against
// one pass's blocks before the next, so that they are read from L1 by all
// the queries instead of the whole table from L2 by each. The passes are
// balanced (13 blocks: 3, 3, 3, 2, 2 with AVX2). A query's non-zeros go
// round-robin to kManyChains<B> partial sums, enough independent
// multiply-adds to hide their latency: 12 accumulators (of 16 registers
// without AVX-512) whatever the pass's width. With AVX2, 3 blocks per pass
// (6 multiply-adds per broadcast value) ran 3% faster than 2 and as fast as
// 4 (bench_assign, K = 200, AMD EPYC family 26).
constexpr int kManyBlocks = kRegisters >= 32 ? 2 : kFloatLanes >= 8 ? 3 : 1;
constexpr int kManyAccumulators = 12;
constexpr int at_least_one(int n) { return n > 0 ? n : 1; }
template <int B>
constexpr int kManyChains = at_least_one(kManyAccumulators / (B * kBlockVectors));

// The pass's B blocks are consecutive in the table: block b of the pass is
// at base + b * kBlockFloats, a constant offset in every load's address.
constexpr std::ptrdiff_t kBlockFloats = 256 * kBlock;

template <int B>
[[gnu::always_inline]] inline void many_query(const std::uint8_t* bins, const float* values, int nnz,
                                              const float* base, float* out) noexcept {
  constexpr int C = kManyChains<B>;
  VF acc[C][B][kBlockVectors];
  unrolled<C>([&](auto c) {
    unrolled<B>([&](auto b) { unrolled<kBlockVectors>([&](auto v) { acc[c][b][v] = VF{}; }); });
  });
  const auto add = [&](int t, auto c) {
    const VF x = splat<VF>(values[t]);
    const float* row = base + static_cast<std::ptrdiff_t>(bins[t]) * kBlock;
    unrolled<B>([&](auto b) {
      unrolled<kBlockVectors>([&](auto v) {
        acc[c][b][v] = mul_add(x, load<VF>(row + b * kBlockFloats + v * kFloatLanes), acc[c][b][v]);
      });
    });
  };
  int t = 0;
  for (; t + C <= nnz; t += C) unrolled<C>([&](auto c) { add(t + c, c); });
  for (; t < nnz; ++t) add(t, std::integral_constant<int, 0>{});
  unrolled<B>([&](auto b) {
    unrolled<kBlockVectors>([&](auto v) {
      VF s = acc[0][b][v];
      unrolled<C - 1>([&](auto c) { s += acc[c + 1][b][v]; });
      store(out + b * kBlock + v * kFloatLanes, s);
    });
  });
}

template <int B>
void many_pass(const DotQueries& q, const float* table, int block, int blocks, float* out) noexcept {
  const float* base = table + block * kBlockFloats;
  const auto stride = static_cast<std::size_t>(blocks) * kBlock;
  for (std::size_t i = 0; i < q.n; ++i) {
    const std::uint32_t o = q.offsets[i];
    many_query<B>(q.bins + o, q.values + o, static_cast<int>(q.offsets[i + 1] - o), base,
                  out + i * stride + block * kBlock);
  }
}

using ManyPass = void (*)(const DotQueries&, const float*, int, int, float*) noexcept;

template <class Seq>
struct ManyPasses;
template <int... I>
struct ManyPasses<std::integer_sequence<int, I...>> {
  static constexpr ManyPass pass[] = {&many_pass<I + 1>...};
};

void sparse_dot_many(const DotQueries& queries, const float* table, int blocks, float* out) noexcept {
  const int passes = (blocks + kManyBlocks - 1) / kManyBlocks;
  int block = 0;
  for (int p = 0; p < passes; ++p) {
    const int r = blocks / passes + (p < blocks % passes ? 1 : 0);
    ManyPasses<std::make_integer_sequence<int, kManyBlocks>>::pass[r - 1](queries, table, block, blocks, out);
    block += r;
  }
}

// ---- selection ------------------------------------------------------------

// The first index of the smallest of score(j), j < n, given vectors of
// kDoubleLanes scores (score_vec(j0)) and single ones for the tail: lanes
// keep their own minimum and its first index (strict <), then the lanes
// are merged by (value, index).
template <class VecScore, class Score>
[[gnu::always_inline]] inline int first_minimum(int n, VecScore score_vec, Score score, double* best) noexcept {
  typedef std::int64_t VIdx __attribute__((vector_size(kVectorBytes)));
  VD low = VD{} + std::numeric_limits<double>::infinity();
  VIdx at = VIdx{} - 1;
  VIdx lane;
  for (int i = 0; i < kDoubleLanes; ++i) lane[i] = i;
  int j = 0;
  for (; j + kDoubleLanes <= n; j += kDoubleLanes) {
    const VD s = score_vec(j);
    const VIdx take = s < low;
    low = take ? s : low;
    at = take ? lane + j : at;
  }
  double m = std::numeric_limits<double>::infinity();
  int arg = -1;
  for (int i = 0; i < kDoubleLanes; ++i) {
    if (at[i] >= 0 && (low[i] < m || (low[i] == m && at[i] < arg))) {
      m = low[i];
      arg = static_cast<int>(at[i]);
    }
  }
  for (; j < n; ++j) {
    const double s = score(j);
    if (s < m) {
      m = s;
      arg = j;
    }
  }
  *best = m;
  return arg;
}

// Bit i set where a[i] <= b[i] (false for NaN).
[[gnu::always_inline]] inline unsigned lanes_at_most(VF a, VF b) noexcept {
#if defined(__AVX512F__)
  return _mm512_cmp_ps_mask(reinterpret_cast<__m512>(a), reinterpret_cast<__m512>(b), _CMP_LE_OQ);
#elif defined(__AVX__)
  return static_cast<unsigned>(
      _mm256_movemask_ps(_mm256_cmp_ps(reinterpret_cast<__m256>(a), reinterpret_cast<__m256>(b), _CMP_LE_OQ)));
#elif defined(__SSE__)
  return static_cast<unsigned>(_mm_movemask_ps(_mm_cmple_ps(reinterpret_cast<__m128>(a), reinterpret_cast<__m128>(b))));
#else
  unsigned bits = 0;
  for (int i = 0; i < kFloatLanes; ++i) bits |= (a[i] <= b[i] ? 1u : 0u) << i;
  return bits;
#endif
}

// Screened in float, decided in double. With norms and dots >= 0, s'(m) =
// rounded[m] - scale dots[m] (scale dots[m] exact) is within 2^-23 h of the
// double score s(m), h = max(max rounded, |min s'|) bounding |rounded[m]|
// and |s'(m)| (one rounding of the norm, one of the difference). The first
// minimum of s is therefore among the m with s'(m) <= min s' + 2^-20 h (a
// margin 4x the two errors), and only those are scored in double, in
// index order: the index and score of scoring every m in double. A chunk
// is screened against the minimum so far (never below the final one, so
// it keeps every candidate), its scores kept for the second look.
constexpr int kScreenVectors = 32;

int nearest_scaled(const float* dots, const double* norms, const float* rounded, double scale, int n,
                   double* best) noexcept {
  const VF vscale = splat<VF>(static_cast<float>(scale));
  const auto vmax = [](VF a, VF b) { return a < b ? b : a; };
  VF low = splat<VF>(std::numeric_limits<float>::infinity()), high = VF{};
  VF scores[kScreenVectors];
  double m_best = std::numeric_limits<double>::infinity();
  int arg = -1;
  for (int first = 0; first < n; first += kScreenVectors * kFloatLanes) {
    const int vectors = (n - first + kFloatLanes - 1) / kFloatLanes < kScreenVectors
                            ? (n - first + kFloatLanes - 1) / kFloatLanes
                            : kScreenVectors;
    for (int v = 0; v < vectors; ++v) {
      const int at = first + v * kFloatLanes;
      VF r, d;
      if (at + kFloatLanes <= n) {
        r = load<VF>(rounded + at);
        d = load<VF>(dots + at);
      } else {  // the last n % kFloatLanes; NaN lanes are neither a minimum, a bound nor a candidate
        for (int i = 0; i < kFloatLanes; ++i) {
          r[i] = at + i < n ? rounded[at + i] : std::numeric_limits<float>::quiet_NaN();
          d[i] = at + i < n ? dots[at + i] : 0.0f;
        }
      }
      scores[v] = r - vscale * d;
      low = vmin(low, scores[v]);
      high = vmax(high, r);
    }
    float lo = low[0], hi = high[0];
    for (int i = 1; i < kFloatLanes; ++i) {
      lo = low[i] < lo ? low[i] : lo;
      hi = high[i] > hi ? high[i] : hi;
    }
    hi = -lo > hi ? -lo : hi;
    const VF limit = splat<VF>(lo + hi * 0x1p-20f);
    for (int v = 0; v < vectors; ++v) {
      for (unsigned hit = lanes_at_most(scores[v], limit); hit != 0; hit &= hit - 1) {
        const int m = first + v * kFloatLanes + __builtin_ctz(hit);
        const double s = norms[m] - static_cast<double>(dots[m]) * scale;
        if (s < m_best) {
          m_best = s;
          arg = m;
        }
      }
    }
  }
  *best = m_best;
  return arg;
}

double min_value(const double* v, int n) noexcept {
  VD low = VD{} + std::numeric_limits<double>::infinity();
  int j = 0;
  for (; j + kDoubleLanes <= n; j += kDoubleLanes) low = vmin(low, load<VD>(v + j));
  double m = v[0];
  for (int i = 0; i < kDoubleLanes; ++i) m = low[i] < m ? low[i] : m;
  for (; j < n; ++j) m = v[j] < m ? v[j] : m;
  return m;
}

// ---- HIK table sums -------------------------------------------------------

// The rows a query reads, located once for all the passes.
struct QueryRows {
  const std::uint32_t* row[256];
  int n = 0;
};

[[gnu::always_inline]] inline void find_rows(const SparseQuery& q, const HikTableView& t, QueryRows& rows) noexcept {
  rows.n = q.nnz;
  for (int i = 0; i < q.nnz; ++i)
    rows.row[i] = t.table + (static_cast<std::ptrdiff_t>(q.bins[i]) * t.values_per_bin + q.values[i]) * t.mpad;
}

// out[0, R lanes) = the sums of columns [col, col + R lanes) of the rows:
// each row is read once per pass, R vectors of it at a time.
template <int R>
void table_pass(const QueryRows& rows, int col, std::uint32_t* out) noexcept {
  VU acc[R];
  unrolled<R>([&](auto r) { acc[r] = VU{}; });
  for (int i = 0; i < rows.n; ++i) {
    const std::uint32_t* row = rows.row[i] + col;
    unrolled<R>([&](auto r) { acc[r] += load<VU>(row + r * kFloatLanes); });
  }
  unrolled<R>([&](auto r) { store(out + r * kFloatLanes, acc[r]); });
}

using TablePass = void (*)(const QueryRows&, int, std::uint32_t*) noexcept;

template <class Seq>
struct TablePasses;
template <int... I>
struct TablePasses<std::integer_sequence<int, I...>> {
  static constexpr TablePass pass[] = {&table_pass<I + 1>...};
};

void sums_of_rows(const QueryRows& rows, int mpad, std::uint32_t* out) noexcept {
  const int vectors = mpad / kFloatLanes;
  const int passes = (vectors + kMaxPass - 1) / kMaxPass;
  int col = 0;
  for (int p = 0; p < passes; ++p) {
    const int r = vectors / passes + (p < vectors % passes ? 1 : 0);
    TablePasses<std::make_integer_sequence<int, kMaxPass>>::pass[r - 1](rows, col, out + col);
    col += r * kFloatLanes;
  }
}

void table_sums(const SparseQuery& q, const HikTableView& t, std::uint32_t* out) noexcept {
  QueryRows rows;
  find_rows(q, t, rows);
  sums_of_rows(rows, t.mpad, out);
}

void table_sums_block(const SparseQuery* queries, std::size_t n, const HikTableView& t, int block,
                      std::uint32_t* out) noexcept {
  constexpr int kBlockVectors = kBlock / kFloatLanes;
  QueryRows rows;
  for (std::size_t i = 0; i < n; ++i) {
    find_rows(queries[i], t, rows);
    table_pass<kBlockVectors>(rows, block * kBlock, out + i * kBlock);
  }
}

void nearest_table(const SparseQuery* queries, std::size_t n, const HikTableView& t, const double* c,
                   const double* inv, int k, std::uint32_t* scratch, double* best, int* best_index) noexcept {
  QueryRows rows;
  for (std::size_t i = 0; i < n; ++i) {
    find_rows(queries[i], t, rows);
    sums_of_rows(rows, t.mpad, scratch);
    best_index[i] = first_minimum(
        k,
        [&](int j) {
          const VD a = __builtin_convertvector(load<HU>(scratch + j), VD);
          return (load<VD>(c + j) - 2.0 * a) * load<VD>(inv + j);
        },
        [&](int j) { return (c[j] - 2.0 * static_cast<double>(scratch[j])) * inv[j]; }, best + i);
  }
}

// ---- running sums of codeword maps ----------------------------------------

std::int32_t apply_updates(std::uint32_t* d, const std::uint32_t* const* plus, int n_plus,
                           const std::uint32_t* const* minus, int n_minus, int mpad) noexcept {
  VI low = VI{} + std::numeric_limits<std::int32_t>::max();
  for (int k0 = 0; k0 < mpad; k0 += kBlock) {
    VU acc[kBlockVectors];
    unrolled<kBlockVectors>([&](auto v) { acc[v] = load<VU>(d + k0 + v * kFloatLanes); });
    for (int t = 0; t < n_plus; ++t)
      unrolled<kBlockVectors>([&](auto v) { acc[v] += load<VU>(plus[t] + k0 + v * kFloatLanes); });
    for (int t = 0; t < n_minus; ++t)
      unrolled<kBlockVectors>([&](auto v) { acc[v] -= load<VU>(minus[t] + k0 + v * kFloatLanes); });
    unrolled<kBlockVectors>([&](auto v) {
      store(d + k0 + v * kFloatLanes, acc[v]);
      low = vmin(low, reinterpret_cast<VI>(acc[v]));
    });
  }
  std::int32_t best = low[0];
  for (int i = 1; i < kFloatLanes; ++i) best = low[i] < best ? low[i] : best;
  return best;
}

int count_at_most(const std::int32_t* d, int mpad, std::int32_t best, std::int32_t limit, int* first) noexcept {
  VI count = VI{}, lane, first_v = VI{} + std::numeric_limits<std::int32_t>::max();
  for (int i = 0; i < kFloatLanes; ++i) lane[i] = i;
  const VI none = first_v;
  for (int k0 = 0; k0 < mpad; k0 += kFloatLanes) {
    const VI v = load<VI>(d + k0);
    count -= v <= limit;  // true lanes are -1
    const VI hit = v == best ? lane + k0 : none;
    first_v = vmin(first_v, hit);
  }
  int n = 0;
  int f = std::numeric_limits<int>::max();
  for (int i = 0; i < kFloatLanes; ++i) {
    n += count[i];
    f = first_v[i] < f ? first_v[i] : f;
  }
  *first = f;
  return n;
}

}  // namespace

void add_query_kernels(IsaKernels& t) noexcept {
  t.sparse_dot = sparse_dot;
  t.sparse_dot_block = sparse_dot_block;
  t.sparse_dot_many = sparse_dot_many;
  t.nearest_scaled = nearest_scaled;
  t.table_sums = table_sums;
  t.table_sums_block = table_sums_block;
  t.nearest_table = nearest_table;
  t.min_value = min_value;
  t.apply_updates = apply_updates;
  t.count_at_most = count_at_most;
}

}  // namespace centrist::kernels::detail::CENTRIST_ISA_NAME
