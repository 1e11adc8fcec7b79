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
// Algorithm: the columns are split by how many rows use them. Columns
// non-zero in at least kDenseColumnShare of the rows (the frequent words of
// the coarse pyramid levels) are copied into a compact dense matrix and
// handled by the vectorised dense kernels; the others get an inverted index
// (for each column, the rows non-zero in it with their values), and a
// query's row of kernel values is accumulated list by list,
// out[j] += k_d(q_d, x_jd), over the query's sparse non-zero columns in
// ascending order, on top of the dense part. Each entry K(i, j) is thus
// computed the same way by the Gram matrix, the rectangular matrix and index
// rows: they agree bit for bit, and K is exactly symmetric.
//
// Cost: the sparse part of a row costs sum over the query's sparse columns d
// of n_d (the rows non-zero in d), the dense part O(n D) vectorised for the
// D dense columns; the Gram matrix about sum_{sparse d} n_d^2 / 2 scattered
// multiply-adds plus n^2 D / 2 vectorised ones, instead of n^2 d / 2 (for
// 1500 BoW vectors of 6200 dimensions with ~680 non-zeros: ~4e7 + 1e9/16).
// HIK on integer counts in 0..255 (every stored value of the indexed rows):
// the dense part is also kept as 8-bit counts and evaluated by the exact
// integer kernel for queries that are counts too, which gives the same
// values as the float loop (sums of integers below 2^24 are exact).
// Parallel over rows with TBB, results independent of threads.
// Memory: n x n x 4 bytes for the Gram matrix (9 MB for n = 1500) plus the
// index: 8 bytes per sparse non-zero and n x D x 4 bytes for the dense part.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "kernels/kernel_functions.hpp"
#include "kernels/matrix.hpp"
#include "kernels/sparse_rows.hpp"

namespace centrist::kernels {

/// Columns non-zero in at least this share of the rows are evaluated densely
/// (our measurement on BoW pyramids: a scattered update costs ~1.5 ns, a
/// vectorised dense term ~0.09 ns, and a column with n_d rows costs
/// 1.5 n_d^2 / 2 sparse against 0.09 n^2 / 2 dense: equal at n_d / n ~ 0.24).
inline constexpr double kDenseColumnShare = 0.2;

/// The same for integer histograms (HIK on counts in 0..255), whose dense
/// columns use the 8-bit kernel (hik_u8_x4), four times cheaper per term.
inline constexpr double kDenseColumnShareCounts = 0.2;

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
  std::size_t cols() const noexcept { return dense_slot_.size(); }
  KernelKind kind() const noexcept { return kind_; }
  /// Number of columns evaluated densely.
  std::size_t dense_columns() const noexcept { return dense_cols_; }
  /// True when the rows are HIK counts in 0..255 (the 8-bit dense path).
  bool integer_counts() const noexcept { return counts_; }
  /// The dense part as 8-bit counts, rows() x dense_columns() (empty unless
  /// integer_counts()).
  const std::vector<std::uint8_t>& dense_counts() const noexcept { return dense8_; }

  /// out[j] = k(q, x_j) for every row j (out has rows() floats); q is given
  /// by its non-zeros, indices ascending and < cols(). For HIK, q must be
  /// non-negative.
  void row(const std::uint32_t* indices, const float* values, std::size_t nnz, float* out) const noexcept;
  /// k(q, x_j) for one row j, the same bits as row(...)[j] (for a Gram
  /// matrix diagonal: O(z log n) for z non-zeros of q).
  float value(const std::uint32_t* indices, const float* values, std::size_t nnz, std::size_t j) const;
  /// Same for a dense query of cols() floats (its zeros are skipped).
  void row_dense(const float* q, float* out) const;

  /// The dense columns of every row, rows() x dense_columns() (empty when
  /// integer_counts(): then dense_counts() holds them).
  const RowMatrixXf& dense_part() const noexcept { return dense_; }
  /// The dense columns as floats whatever the mode.
  RowMatrixXf dense_part_float() const;
  /// Rows of A restricted to the dense columns, rows(A) x dense_columns().
  RowMatrixXf compact(const SparseRows& A) const;
  /// out[j] += the sparse columns' terms of k(q, x_j), for j in
  /// [first, rows()) only (out[j] must hold the dense part already).
  void add_sparse_part(const std::uint32_t* indices, const float* values, std::size_t nnz, std::size_t first,
                       float* out) const noexcept;
  /// For the indexed rows X themselves: where each entry of X sits in its
  /// column's list (entries of dense columns: 0). Row i's entries start
  /// their lists at row i, the upper triangle of a Gram matrix row.
  std::vector<std::uint32_t> list_positions(const SparseRows& X) const;
  /// add_sparse_part with the list starts given (from list_positions).
  void add_sparse_part_from(const std::uint32_t* indices, const float* values, std::size_t nnz,
                            const std::uint32_t* from, float* out) const noexcept;

 private:
  KernelKind kind_ = KernelKind::hik;
  std::size_t rows_ = 0;
  /// Row j's dense part as floats (out: dense_columns() floats).
  const float* dense_row(std::size_t j, std::vector<float>& buffer) const;

  std::vector<std::int32_t> dense_slot_;  // per column: its column in the dense part, or -1
  std::size_t dense_cols_ = 0;
  bool counts_ = false;                   // HIK on integer counts 0..255
  RowMatrixXf dense_;                     // rows_ x dense_cols_ floats (not counts_)
  std::vector<std::uint8_t> dense8_;      // rows_ x dense_cols_ 8-bit counts (counts_)
  // Inverted lists of the sparse columns (a CSR of the transpose; dense
  // columns have empty lists): rows ascending, with their values.
  std::vector<std::size_t> list_start_;   // cols + 1
  std::vector<std::uint32_t> list_rows_;
  std::vector<float> list_values_;
};

}  // namespace centrist::kernels
