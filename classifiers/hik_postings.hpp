// Histogram-intersection kernel values of queries against a fixed set of
// non-negative sparse vectors (an SVM's support vectors), from an inverted
// index: for every dimension d, the vectors that are non-zero there and
// their values. The kernel row of a query q is
//
//   k_j = sum_d min(q_d, x_jd)   over the d where both are non-zero,
//
// the terms of each k_j added in ascending d, so a query gives the same
// bits alone or in a block of queries (a block adds min(0, x) = +0 for its
// other queries, which leaves a float sum unchanged).
//
//   HikPostings index(support_vectors);             // n sparse rows, values >= 0
//   std::vector<float> k(index.vectors());
//   index.kernel_row(q, k.data());                  // dense q, dimension() floats
//   index.kernel_block(X, begin, end, K.data());    // up to kBlock rows at once
//
// Why: the decision values of a HIK SVM need either these kernel values or
// Maji-Berg tables (kernels/fast_hik.hpp) whose size grows with the
// distinct (dimension, value) pairs times the outputs: hundreds of MB for a
// 15-scene model, built at every load. The index is the support vectors
// once more (8 bytes per non-zero) and builds in O(nnz).
// Cost of a query: one min-add per posting of its non-zero dimensions
// (about the support vectors' non-zeros times the query's density); a block
// of kBlock queries reads each posting once for all of them.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "kernels/matrix.hpp"
#include "kernels/sparse_rows.hpp"

namespace centrist::classifiers {

/// k[j] for every row j of `vectors` (values >= 0) for one dense query q,
/// straight from the rows: the bits HikPostings(vectors).kernel_row(q)
/// gives (each k_j adds the same terms in the same ascending d), without
/// the index. Cost: every non-zero of the vectors once (10 ms for a
/// 15-scene model, against 1.4 ms by the index, which takes 15 ms to
/// build), so it is the cheaper way for a single query (one photo).
void hik_kernel_row(const kernels::SparseRows& vectors, const float* q, float* k) noexcept;

class HikPostings {
 public:
  /// Queries per kernel_block call.
  static constexpr int kBlock = 16;

  HikPostings() = default;
  /// @throws std::invalid_argument when a value of `vectors` is negative.
  explicit HikPostings(const kernels::SparseRows& vectors);

  std::size_t vectors() const noexcept { return vectors_; }
  std::size_t dimension() const noexcept { return columns_.rows(); }

  /// k[j] for every vector j, for one dense query (dimension() floats, >= 0).
  void kernel_row(const float* q, float* k) const;
  /// The kernel rows of queries [begin, end) of X (at most kBlock): row r
  /// of the result at k + (r - begin) * vectors(). Each row has the bits
  /// kernel_row gives it.
  void kernel_block(const kernels::RowsRef& X, Eigen::Index begin, Eigen::Index end, float* k) const;

  std::size_t memory_bytes() const noexcept;

 private:
  std::size_t vectors_ = 0;
  kernels::SparseRows columns_;  // dimension-major: row d lists the vectors non-zero at d
};

}  // namespace centrist::classifiers
