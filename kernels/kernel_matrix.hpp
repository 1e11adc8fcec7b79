// Kernel matrices of dense float rows: the symmetric Gram matrix
// K(i, j) = k(x_i, x_j) and rectangular matrices K(i, j) = k(a_i, b_j), for
// every kernel of kernel_functions.hpp.
//
//   RowMatrixXf K = gram_matrix({KernelKind::hik}, X);          // n x n
//   RowMatrixXf T = kernel_matrix({KernelKind::rbf, g}, Xtest, Xtrain);
//
// Method: `automatic` uses the sparse code of sparse_kernels.hpp for an
// additive kernel when at most kSparseGramDensity of the entries are
// non-zero (and, for HIK, none is negative), the dense code otherwise.
// Dense: 64 x 64 tiles of row pairs (a tile's rows stay in L2) computed in
// parallel with TBB, each entry by the same pair function as kernel_value(),
// so the result does not depend on the number of threads; the Gram matrix
// computes the upper triangle and mirrors it (exactly symmetric).
//
// Cost (dense): n^2 d / 2 kernel terms for the Gram matrix, m n d for a
// rectangular one. Memory: the result, n * n * sizeof(float) bytes (9 MB for
// n = 1500, 80 MB for n = 4485); `automatic` adds a sparse copy of the input
// (8 bytes per non-zero) when it takes the sparse path.
#pragma once

#include "kernels/kernel_functions.hpp"
#include "kernels/matrix.hpp"

namespace centrist::kernels {

enum class GramMethod { automatic, dense, sparse };

/// Largest fraction of non-zero entries for which `automatic` takes the
/// sparse path (our measurement: the sparse scatter costs about one cycle
/// per co-non-zero pair, the dense AVX2/AVX-512 loop 1/8 to 1/16 cycle per
/// term, so sparse wins below density ~0.25-0.35).
inline constexpr double kSparseGramDensity = 0.2;

/// n x n, K(i, j) = k(x_i, x_j).
/// @throws std::invalid_argument for invalid params, or `sparse` on a kernel
///         or data it does not apply to (see sparse_kernel_applies()).
RowMatrixXf gram_matrix(const KernelParams& params, const RowsRef& X, GramMethod method = GramMethod::automatic);

/// rows(A) x rows(B), K(i, j) = k(a_i, b_j).
/// @throws std::invalid_argument when the column counts differ, and as gram_matrix.
RowMatrixXf kernel_matrix(const KernelParams& params, const RowsRef& A, const RowsRef& B,
                          GramMethod method = GramMethod::automatic);

/// Fraction of entries of X that are non-zero (0 for an empty matrix).
double density(const RowsRef& X) noexcept;

}  // namespace centrist::kernels
