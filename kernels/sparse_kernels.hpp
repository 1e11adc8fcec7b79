// Additive kernels (HIK, linear, chi2; kernel_functions.hpp) on sparse rows,
// visiting only the dimensions where both vectors are non-zero: for
// non-negative data min(0, y) = 0 * y = chi2(0, y) = 0, so the others add
// nothing. This is what makes the HIK Gram matrix of bag-of-words pyramids
// (6200 dimensions, a few hundred non-zeros each) cheap.
//
//   SparseRows S = SparseRows::from_dense(X);
//   RowMatrixXf K = sparse_gram_matrix(KernelKind::hik, S);     // n x n
//   SparseKernelIndex index(KernelKind::hik, S);                // one-vs-batch
//   index.row(q_indices, q_values, q_nnz, out);                 // out[j] = k(q, x_j)
//
// Algorithm: an inverted index (for each dimension, the rows non-zero in it
// with their values); the kernel row of a query is accumulated list by list,
// out[j] += k_d(q_d, x_jd), over the query's non-zero dimensions in ascending
// order. Each entry K(i, j) is therefore the sum over the common non-zero
// dimensions in ascending order: the Gram matrix, the rectangular matrix and
// index rows agree bit for bit, and K is exactly symmetric.
//
// Cost: a row costs sum over the query's non-zero dimensions d of n_d (the
// number of rows non-zero in d); the Gram matrix about sum_d n_d^2 / 2
// multiply-adds instead of n^2 d / 2 (with n_d = n rho: rho^2 of the dense
// cost). Parallel over rows with TBB, results independent of threads.
// Memory: n x n x 4 bytes for the Gram matrix (9 MB for n = 1500) plus the
// inverted index, nnz x 8 bytes.
#pragma once

#include <cstddef>
#include <cstdint>

#include "kernels/kernel_functions.hpp"
#include "kernels/matrix.hpp"
#include "kernels/sparse_rows.hpp"

namespace centrist::kernels {

/// True when the sparse code computes `kind` exactly on data like `X`:
/// additive kernel, and for HIK no negative value.
bool sparse_kernel_applies(KernelKind kind, const SparseRows& X) noexcept;

/// K(i, j) = k(x_i, x_j), n x n, exactly symmetric.
/// @throws std::invalid_argument when !sparse_kernel_applies(kind, X).
RowMatrixXf sparse_gram_matrix(KernelKind kind, const SparseRows& X);

/// K(i, j) = k(a_i, b_j), rows(A) x rows(B).
/// @throws std::invalid_argument when the column counts differ or the kernel
///         does not apply to A or B.
RowMatrixXf sparse_kernel_matrix(KernelKind kind, const SparseRows& A, const SparseRows& B);

/// Inverted index of a fixed set of rows for one-vs-batch kernel rows.
class SparseKernelIndex {
 public:
  SparseKernelIndex() = default;
  /// @throws std::invalid_argument when !sparse_kernel_applies(kind, X).
  SparseKernelIndex(KernelKind kind, const SparseRows& X);

  std::size_t rows() const noexcept { return rows_; }
  std::size_t cols() const noexcept { return columns_.rows(); }
  KernelKind kind() const noexcept { return kind_; }

  /// out[j] = k(q, x_j) for every row j (out has rows() floats); q is given
  /// by its non-zeros, indices ascending and < cols(). For HIK, q must be
  /// non-negative.
  void row(const std::uint32_t* indices, const float* values, std::size_t nnz, float* out) const noexcept;
  /// Same for a dense query of cols() floats (its zeros are skipped).
  void row_dense(const float* q, float* out) const;

 private:
  KernelKind kind_ = KernelKind::hik;
  std::size_t rows_ = 0;
  SparseRows columns_;  // the transpose: one list per dimension
};

}  // namespace centrist::kernels
