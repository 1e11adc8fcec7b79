// Inner loops shared by k-means training and codeword assignment
// (internal to the codebook library). Each takes one sparse patch (its z
// non-zero bins and values) and a codebook table stored transposed (for
// each bin, the entries of all codewords contiguous, padded to a multiple of
// kLanes), so the loop over codewords is element-wise and vectorises; the
// functions are compiled for SSE4.2, AVX2 and AVX-512 and chosen at run time
// (core/simd.hpp). Cost: z * kpad additions (and multiplications) each.
//
// Results are exact (integers), hence identical on every machine:
//  - dot_float: every product and partial sum is an integer below 2^24
//    when the caller checks sum(values) * max(table) < 2^24, so float
//    arithmetic (with or without FMA) is exact;
//  - table_sum_u32: uint32 additions (the caller checks for overflow).
#pragma once

#include <cmath>
#include <cstdint>

namespace centrist::codebook::detail {

inline constexpr int kLanes = 16;
constexpr int padded(int k) noexcept { return (k + kLanes - 1) / kLanes * kLanes; }

/// acc[k] = sum_t values[t] * table[bins[t] * kpad + k] for k in [0, kpad).
void dot_float(const std::uint8_t* bins, const std::uint16_t* values, int nnz, const float* table, int kpad,
               float* acc);

/// The same for the 16 columns [col, col + 16) only (one SIMD block of codewords).
void dot_float16(const std::uint8_t* bins, const std::uint16_t* values, int nnz, const float* table, int kpad, int col,
                 float* acc16);

/// acc[k] = sum_t table[(bins[t] * stride_v + values[t]) * kpad + k], k in [0, kpad).
void table_sum_u32(const std::uint8_t* bins, const std::uint16_t* values, int nnz, const std::uint32_t* table,
                   int stride_v, int kpad, std::uint32_t* acc);

/// The same for the 16 columns [col, col + 16) only.
void table_sum_u32_16(const std::uint8_t* bins, const std::uint16_t* values, int nnz, const std::uint32_t* table,
                      int stride_v, int kpad, int col, std::uint32_t* acc16);

/// HIK tables from value counts, for every bin d and value v in
/// [0, stride_v), all entries over k contiguous (kpad of them):
///   counts[(d * stride_v + v) * kpad + k] = #{i in cluster k : x_id == v}
///   table [(d * stride_v + v) * kpad + k] = sum_{i in k} min(v, x_id)
/// (the v = 0 counts are ignored), for the bins d in [d_begin, d_end).
/// Cost: 2 * (d_end - d_begin) * stride_v * kpad additions.
void hik_tables_from_counts(const std::uint32_t* counts, int stride_v, int kpad, std::uint32_t* table, int d_begin = 0,
                            int d_end = 256);

/// b[k] = sum_{d, v} counts[d][v][k] * table[d][v][k] over d in [d_begin, d_end);
/// over all bins, sum_{i, i' in k} k(x_i, x_i').
void hik_self_sums(const std::uint32_t* counts, const std::uint32_t* table, int stride_v, int kpad, std::uint64_t* b,
                   int d_begin = 0, int d_end = 256);

/// Both, over all bins, in parallel over the bins (integer sums: the
/// result does not depend on the threads).
void hik_tables_and_sums(const std::uint32_t* counts, int stride_v, int kpad, std::uint32_t* table, std::uint64_t* b);

/// HIK feature-space squared distance of a point with self-similarity kxx
/// to a cluster of n members, given a = sum_{i in j} k(x, x_i),
/// c = b / n with b = sum_{i,i' in j} k(x_i, x_i'), and inv_n = 1 / n:
///   d^2 = kxx - 2 a / n + b / n^2 = kxx + (c - 2 a) * inv_n.
/// The one formula every HIK code path uses, so that training, assignment
/// and tests compare the same numbers.
inline double hik_distance2(double kxx, double a, double c, double inv_n) { return kxx + (c - 2.0 * a) * inv_n; }

/// Euclidean squared distance in units of 4^-F, exact for exact integers
/// below 2^53: xx4 = 4^F ||x||^2, dot = x.q, qq = ||q||^2, two_f = 2^(F+1).
inline double euclid_distance2_scaled(double xx4, double dot, double qq, double two_f) {
  return xx4 - dot * two_f + qq;
}

/// sum_d x[d] * c[d] over 256 dense values (the caller keeps values <= 2048
/// so that the uint32 sum cannot overflow).
std::uint32_t dense_dot_u16(const std::uint16_t* x, const std::uint16_t* c);
/// sum_d min(x[d], c[d]) over 256 dense values.
std::uint32_t dense_min_sum_u16(const std::uint16_t* x, const std::uint16_t* c);

/// Smallest of v[0..n), n >= 1 (min is exact, so any order gives the same value).
double min_value(const double* v, int n);

/// Index of the first of v[0..n) equal to m (n if none).
int first_equal(const double* v, int n, double m);

/// Index of the smallest of score[0..k) (the first on ties).
inline int argmin(const double* score, int k) { return first_equal(score, k, min_value(score, k)); }

}  // namespace centrist::codebook::detail
