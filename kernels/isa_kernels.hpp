// The hot loops of kernels/ (and of the codebook library, which calls them
// through kernels/), one table of functions per instruction-set level
// (core/isa.hpp). The level sources are in kernels/isa/ and are compiled
// once per level; isa_kernels() returns the table of the level chosen at
// start-up, isa_kernels(level) any level this machine can run (tests
// compare the levels bit for bit; benchmarks measure each).
//
// Internal to the libraries: callers use the documented functions of
// kernel_functions.hpp, sparse_dot.hpp, hik_tables.hpp, fast_hik.hpp.
//
// Conventions shared by the entries:
//  - "sparse query": nnz entries (bins[t], values[t]), bins ascending,
//    values > 0 (a preprocessed CENTRIST patch, codebook/patch_set.hpp);
//  - "column table": for each bin d, the entries of all outputs contiguous,
//    row d at table + d * mpad, mpad a multiple of kBlock;
//  - "block": kBlock consecutive outputs (one 64-byte line of 32-bit
//    values), the unit of k-means' bounds.
// Exactness: integer sums are exact (the callers check the bounds); float
// sums of integers below 2^24 are exact in any order; float reductions of
// other values run in one fixed order on every level.
#pragma once

#include <cstddef>
#include <cstdint>

#include "core/isa.hpp"
#include "kernels/sparse_query.hpp"

namespace centrist::kernels::detail {

/// Outputs per block.
inline constexpr int kBlock = 16;

/// Weights per dimension of the lane-interleaved linear models (the binary
/// problems classifiers/hik_linear_solver solves side by side).
inline constexpr std::size_t kLinearLanes = 8;

/// The tables of HikCountTables (hik_tables.hpp): row (bin * values_per_bin
/// + value) holds mpad uint32 entries, one per output, at table + row * mpad.
struct HikTableView {
  const std::uint32_t* table = nullptr;
  int values_per_bin = 0;
  int mpad = 0;
};

struct IsaKernels {
  core::IsaLevel level;

  // ---- dense pairs (kernel_functions.hpp): 16 lane partial sums, fixed reduction
  float (*hik)(const float* a, const float* b, std::size_t n) noexcept;
  float (*dot)(const float* a, const float* b, std::size_t n) noexcept;
  float (*squared_distance)(const float* a, const float* b, std::size_t n) noexcept;
  float (*chi2)(const float* a, const float* b, std::size_t n) noexcept;
  float (*l1_distance)(const float* a, const float* b, std::size_t n) noexcept;
  void (*hik_x4)(const float* a, const float* const* b, std::size_t n, float* out) noexcept;
  void (*dot_x4)(const float* a, const float* const* b, std::size_t n, float* out) noexcept;
  void (*squared_distance_x4)(const float* a, const float* const* b, std::size_t n, float* out) noexcept;
  void (*chi2_x4)(const float* a, const float* const* b, std::size_t n, float* out) noexcept;
  /// out[r] = sum_i min(a_i, b[r]_i) over 8-bit counts, exact.
  void (*hik_u8_x4)(const std::uint8_t* a, const std::uint8_t* const* b, std::size_t n, std::uint32_t* out) noexcept;
  /// sum_i a_i b_i and sum_i min(a_i, b_i) of 16-bit values; exact while the sums stay below 2^32.
  std::uint32_t (*dot_u16)(const std::uint16_t* a, const std::uint16_t* b, std::size_t n) noexcept;
  std::uint32_t (*hik_u16)(const std::uint16_t* a, const std::uint16_t* b, std::size_t n) noexcept;

  // ---- weighted HIK sums (fast_hik.hpp): out[m] += row[m] + s * row[M + m], element-wise
  void (*add_rows)(const double* const* rows, const double* s, std::size_t count, std::size_t M,
                   double* out) noexcept;

  // ---- sparse queries against column tables (sparse_dot.hpp)
  /// out[m] = sum_t values[t] * table[bins[t] * mpad + m], m < mpad (exact integer sums below 2^24).
  void (*sparse_dot)(const std::uint8_t* bins, const std::uint16_t* values, int nnz, const float* table, int mpad,
                     float* out) noexcept;
  /// The same for the kBlock outputs of block `block` only.
  void (*sparse_dot_block)(const std::uint8_t* bins, const std::uint16_t* values, int nnz, const float* table,
                           int mpad, int block, float* out) noexcept;
  /// Queries against a block-major table (block b: 256 rows x kBlock floats at table + b * 256 * kBlock):
  /// out[q * blocks * kBlock + m] for the blocks * kBlock outputs (integer sums below 2^24).
  void (*sparse_dot_many)(const DotQueries& queries, const float* table, int blocks, float* out) noexcept;
  /// First m < n minimising norms[m] - scale * dots[m] (in double; dots exact integers, dots and norms >= 0),
  /// its score in *best; rounded[m] = float(norms[m]) screens the candidates.
  int (*nearest_scaled)(const float* dots, const double* norms, const float* rounded, double scale, int n,
                        double* best) noexcept;

  // ---- HIK count tables (hik_tables.hpp)
  /// out[m] = sum_t row(bins[t], values[t])[m] for m < mpad, register-blocked like sparse_dot.
  void (*table_sums)(const SparseQuery& query, const HikTableView& table, std::uint32_t* out) noexcept;
  /// The same for the kBlock outputs of block `block`, for n queries: out[q * kBlock + lane].
  void (*table_sums_block)(const SparseQuery* queries, std::size_t n, const HikTableView& table, int block,
                           std::uint32_t* out) noexcept;
  /// For each of the n queries, the first m < k minimising (c[m] - 2 a[m]) * inv[m]
  /// (a: its table sums, computed into scratch, mpad entries), in best_index[q], its score in best[q].
  void (*nearest_table)(const SparseQuery* queries, std::size_t n, const HikTableView& table, const double* c,
                        const double* inv, int k, std::uint32_t* scratch, double* best, int* best_index) noexcept;
  /// Tables (the layout of HikTableView) from counts of the same layout, for the bins [bin_begin, bin_end):
  /// T[v] = sum_{x >= 1} min(v, x) C[x] per bin and output; rows of v = 0 are 0.
  void (*tables_from_counts)(const std::uint32_t* counts, int values_per_bin, int mpad, int bin_begin, int bin_end,
                             std::uint32_t* table) noexcept;
  /// out[m] += sum over the rows of bins [bin_begin, bin_end) of counts * table (64-bit), m < mpad.
  void (*self_sums)(const std::uint32_t* counts, const std::uint32_t* table, int values_per_bin, int mpad,
                    int bin_begin, int bin_end, std::uint64_t* out) noexcept;

  // ---- selection
  /// Smallest of v[0..n), n >= 1.
  double (*min_value)(const double* v, int n) noexcept;

  // ---- running sums (codebook/codeword_map.cpp): d[m] += sum plus[t][m] - sum minus[t][m],
  // modulo 2^32, m < mpad; returns min_m d[m] as int32.
  std::int32_t (*apply_updates)(std::uint32_t* d, const std::uint32_t* const* plus, int n_plus,
                                const std::uint32_t* const* minus, int n_minus, int mpad) noexcept;
  /// How many of d[0..mpad) are <= limit; *first = the first index holding `best`.
  int (*count_at_most)(const std::int32_t* d, int mpad, std::int32_t best, std::int32_t limit, int* first) noexcept;

  // ---- lane-interleaved linear models (classifiers/hik_linear_solver.cpp): a sparse row
  // (index[k], values[k]) against W, kLinearLanes float weights per dimension
  /// g[t] = sum_k values[k] * W[index[k] * kLinearLanes + t] in double, four interleaved
  /// partial sums added up in a fixed order (the same bits on every level).
  void (*lanes_dot)(const std::uint32_t* index, const float* values, std::size_t n, const float* W,
                    double* g) noexcept;
  /// W[index[k] * kLinearLanes + t] += delta[t] * values[k] (computed in double).
  void (*lanes_add)(const std::uint32_t* index, const float* values, std::size_t n, const double* delta,
                    float* W) noexcept;
};

/// The table of the level chosen at start-up (core::isa_level()).
const IsaKernels& isa_kernels();

/// The table of `level`.
/// @throws std::invalid_argument when this machine cannot run it (core::isa_level_runs).
const IsaKernels& isa_kernels(core::IsaLevel level);

}  // namespace centrist::kernels::detail
