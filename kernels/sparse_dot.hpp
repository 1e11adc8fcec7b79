// Dot products of a sparse integer query (a preprocessed CENTRIST patch:
// bins < 256 ascending, uint16 values) with M outputs stored as a column
// table: table[d * mpad + m] is output m's value in bin d, mpad a multiple
// of 16 (the linear kernel between a patch and M codewords; Euclidean
// codeword assignment and k-means, codebook/).
//
//   std::vector<float> table(256 * mpad), out(mpad);     // 256 x mpad, row d = bin d
//   sparse_dot(bins, values, nnz, table.data(), mpad, out.data());
//   int j = nearest_scaled(out.data(), norms.data(), rounded.data(), 2.0, K, &score);  // argmin ||c||^2 - 2 x.c
//
// Exactness: the caller keeps every value an integer and sum(values) x
// max|table| below 2^24; then every partial sum is an exact float and the
// result is the same on every instruction-set level, with or without fused
// multiply-add. Cost: nnz x mpad multiply-adds, register-blocked so that
// the accumulators stay in registers on every level (isa/query_kernels.cpp);
// the table is read once per non-zero (256 mpad x 4 bytes: 213 KB for
// K = 200, which stays in L2).
#pragma once

#include <cstddef>
#include <cstdint>

#include "kernels/sparse_query.hpp"

namespace centrist::kernels {

/// out[m] = sum_t values[t] * table[bins[t] * mpad + m] for m < mpad.
void sparse_dot(const std::uint8_t* bins, const std::uint16_t* values, int nnz, const float* table, int mpad,
                float* out) noexcept;

/// The same for the 16 outputs [16 block, 16 block + 16) only (out: 16 floats).
void sparse_dot_block(const std::uint8_t* bins, const std::uint16_t* values, int nnz, const float* table, int mpad,
                      int block, float* out) noexcept;

/// Floats per block of the block-major table of sparse_dot_many.
inline constexpr int kDotBlock = 16;

/// The dots of many queries at once against a block-major table (block
/// b: 256 rows x kDotBlock floats at table + b * 256 * kDotBlock, the same
/// numbers as the column table), out[q * blocks * kDotBlock + m], exact
/// under the same bound as sparse_dot. Faster than sparse_dot per query for
/// K of a few hundred: the table is swept a few blocks at a time (32 KB
/// with AVX2), which stay in L1 while every query of the group reads
/// them. Keep n x blocks x kDotBlock floats within L2.
void sparse_dot_many(const DotQueries& queries, const float* table, int blocks, float* out) noexcept;

}  // namespace centrist::kernels
