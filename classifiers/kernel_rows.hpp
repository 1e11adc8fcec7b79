// Row access to the kernel matrix of one binary SVM problem, for the SMO
// solver (smo_solver.hpp): either rows of a precomputed matrix, or rows
// computed on demand and kept in a least-recently-used cache (LIBSVM's
// Cache, Chang & Lin 2011, section 4.1.1), so that problems whose n x n
// matrix does not fit in memory still train.
//
//   DenseKernelRows rows(K);                                   // K: n x n, no copy
//   CachedKernelRows cached(n, [&](std::size_t i, float* out) { ... }, diagonal, 256 << 20);
//   const float* Ki = rows.row(i);                             // K(i, 0..n)
//
// Memory: DenseKernelRows none (it views the matrix); CachedKernelRows at
// most max(2, budget / (4 n)) rows of n floats. Cost of a cached miss: one
// call of the row function (O(n d) for a dense kernel).
// Not thread-safe: one instance per problem.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "kernels/matrix.hpp"

namespace centrist::classifiers {

class KernelRows {
 public:
  virtual ~KernelRows() = default;
  /// The problem size n.
  virtual std::size_t size() const noexcept = 0;
  /// K(i, i).
  virtual float diagonal(std::size_t i) const noexcept = 0;
  /// Row i, n floats. The pointer stays valid through the next call of
  /// row() (the solver holds two rows at a time), not longer.
  virtual const float* row(std::size_t i) = 0;
};

/// Rows of a dense row-major n x n matrix that outlives this object.
class DenseKernelRows final : public KernelRows {
 public:
  DenseKernelRows(const float* data, std::size_t n, std::size_t row_stride) noexcept
      : data_(data), n_(n), stride_(row_stride) {}
  /// @throws std::invalid_argument for a non-square matrix.
  explicit DenseKernelRows(const kernels::RowMatrixXf& K);
  std::size_t size() const noexcept override { return n_; }
  float diagonal(std::size_t i) const noexcept override { return data_[i * stride_ + i]; }
  const float* row(std::size_t i) noexcept override { return data_ + i * stride_; }

 private:
  const float* data_;
  std::size_t n_;
  std::size_t stride_;
};

/// Rows computed by a function and cached (least recently used is evicted).
class CachedKernelRows final : public KernelRows {
 public:
  /// Writes K(i, 0..n) to out.
  using RowFunction = std::function<void(std::size_t i, float* out)>;
  /// @throws std::invalid_argument when diagonal.size() != n or compute is empty.
  CachedKernelRows(std::size_t n, RowFunction compute, std::vector<float> diagonal, std::size_t budget_bytes);
  std::size_t size() const noexcept override { return n_; }
  float diagonal(std::size_t i) const noexcept override { return diagonal_[i]; }
  const float* row(std::size_t i) override;

  std::size_t capacity_rows() const noexcept { return slot_row_.size(); }
  std::size_t rows_computed() const noexcept { return computed_; }

 private:
  std::size_t n_;
  RowFunction compute_;
  std::vector<float> diagonal_;
  std::vector<float> storage_;                 // capacity x n
  std::vector<std::int64_t> slot_of_row_;      // n, -1 when not cached
  std::vector<std::int64_t> slot_row_;         // capacity, -1 when free
  std::vector<std::uint64_t> slot_last_use_;   // capacity
  std::uint64_t clock_ = 0;
  std::size_t computed_ = 0;
};

}  // namespace centrist::classifiers
