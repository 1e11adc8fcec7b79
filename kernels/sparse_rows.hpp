// Compressed sparse rows (CSR) of float samples: for each row the ascending
// column indices of its non-zero entries and their values. Bag-of-words
// pyramid vectors (6200 dimensions for K = 200) have a few hundred non-zeros,
// so kernels and the HIK evaluators work on this form.
//
//   SparseRows S = SparseRows::from_dense(X);        // drops exact zeros
//   for (std::size_t e = 0; e < S.row_nnz(i); ++e)
//     use(S.row_indices(i)[e], S.row_values(i)[e]);
//   SparseRows columns = S.transposed();             // inverted index (CSC)
//
// Memory: (rows + 1) * 8 + nnz * 8 bytes. from_dense and transposed are
// O(rows * cols) and O(nnz + cols).
//
// Why not one type with the patch stores of codebook/ (PackedDescriptors,
// PatchSet): those hold 256-bin integer patches (uint8 bins, 16-bit
// counts) in 3 bytes per non-zero for millions of patches; these rows are
// float features of any width (32-bit columns), tens of thousands of rows.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/large_pages.hpp"
#include "kernels/matrix.hpp"

namespace centrist::kernels {

/// Writes the positions (from `begin`) and values of the non-zero entries
/// of x[begin, end) to indices / values (room for end - begin each), in
/// ascending order; returns their number. Branch-free on the values (8 at a
/// time through a bit mask), so it costs about one cycle per entry plus a
/// few per non-zero whatever the sparsity pattern.
std::size_t gather_nonzeros(const float* x, std::size_t begin, std::size_t end, std::uint32_t* indices,
                            float* values) noexcept;

class SparseRows {
 public:
  SparseRows() = default;

  /// Entries of X that are != 0 (so -0.0 is dropped too).
  static SparseRows from_dense(const RowsRef& X);

  /// Builds from CSR arrays. @throws std::invalid_argument when row_start is
  /// not non-decreasing from 0 to indices.size(), sizes differ, an index is
  /// >= cols, indices of a row are not strictly ascending, or a value is 0.
  static SparseRows from_csr(std::size_t cols, std::vector<std::size_t> row_start,
                             core::LargeVector<std::uint32_t> indices, core::LargeVector<float> values);

  std::size_t rows() const noexcept { return row_start_.size() - 1; }
  std::size_t cols() const noexcept { return cols_; }
  std::size_t nnz() const noexcept { return indices_.size(); }
  /// nnz / (rows * cols); 0 for an empty matrix.
  double density() const noexcept;
  /// True when some stored value is < 0.
  bool has_negative() const noexcept;

  std::size_t row_nnz(std::size_t i) const noexcept { return row_start_[i + 1] - row_start_[i]; }
  const std::uint32_t* row_indices(std::size_t i) const noexcept { return indices_.data() + row_start_[i]; }
  const float* row_values(std::size_t i) const noexcept { return values_.data() + row_start_[i]; }

  /// The transpose (column j of this becomes row j): the inverted index, with
  /// each list in ascending row order.
  SparseRows transposed() const;
  /// The rows listed (in that order).
  SparseRows select_rows(const std::vector<int>& rows) const;
  /// Dense copy, rows() x cols().
  RowMatrixXf to_dense() const;
  /// Row i written densely into out[0..cols()).
  void row_to_dense(std::size_t i, float* out) const noexcept;

  const std::vector<std::size_t>& row_start() const noexcept { return row_start_; }
  const core::LargeVector<std::uint32_t>& indices() const noexcept { return indices_; }
  const core::LargeVector<float>& values() const noexcept { return values_; }

  bool operator==(const SparseRows&) const = default;

 private:
  std::size_t cols_ = 0;
  std::vector<std::size_t> row_start_{0};
  // Huge pages from 2 MiB up: an SVM's support vectors are most of a model
  // file, and loading them is page faults first (core/large_pages.hpp).
  core::LargeVector<std::uint32_t> indices_;
  core::LargeVector<float> values_;
};

}  // namespace centrist::kernels
