// Exact fast evaluation of weighted histogram-intersection sums, the
// decision values of HIK support vector machines (Maji, Berg & Malik,
// "Classification using intersection kernel support vector machines is
// efficient", CVPR 2008; SPEC 4a):
//
//   f_m(q) = sum_j A(j, m) k_hik(x_j, q) = sum_d h_dm(q_d),
//   h_dm(s) = sum_j A(j, m) min(s, x_jd)
//           = (sum of A(j, m) x_jd over x_jd < s) + s * (sum of A(j, m) over x_jd >= s).
//
// Each dimension's values are sorted once; the two sums are tabulated at the
// distinct values (prefix and suffix sums), so h_dm(s) is one binary search
// plus one multiply-add per output, whatever the number n of vectors x_j.
// The M outputs (one per binary SVM) share the search.
//
//   HikSumEvaluator eval(support_vectors, coefficients);   // n sparse rows, n x M
//   std::vector<double> f(eval.outputs());
//   eval.evaluate(q, f.data());                            // dense q, d floats
//
// Cost: building O(nnz log n + d M) (parallel over dimensions); a query
// O(z (log u + M)) for z non-zeros of the query and u distinct values per
// dimension (O(d (log n + M)) at worst) instead of the naive O(n d + n M).
// Dimensions where q is 0 cost nothing: the constant sum_d h_dm(0) is
// precomputed (so negative values are handled exactly too).
// Memory: U * 4 + (U + d) * M * 16 bytes for U distinct (dimension, value)
// pairs (8 MB for 1500 bag-of-words vectors of 6200 dimensions with integer
// counts and M = 15; measured by benchmarks/kernels/bench_kernels). A query
// touches one 16 M-byte row per non-zero dimension: the rows are located
// and prefetched a chunk at a time, so that their cache misses overlap
// (speed: benchmarks/README.md, "HIK SVM").
// Precision: tables and sums in double; the result equals the naive sum up
// to double rounding (relative ~1e-15 of sum_j |A(j, m)| k(x_j, q)).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "kernels/matrix.hpp"
#include "kernels/sparse_rows.hpp"

namespace centrist::kernels {

class HikSumEvaluator {
 public:
  HikSumEvaluator() = default;
  /// `X`: the n vectors x_j (sparse rows), `A`: n x M coefficients.
  /// @throws std::invalid_argument when A.rows() != X.rows(), A has no column
  ///         or a value of X or A is not finite.
  HikSumEvaluator(const SparseRows& X, const RowMatrixXd& A);

  std::size_t dimension() const noexcept { return dimension_; }
  std::size_t outputs() const noexcept { return outputs_; }

  /// out[m] = f_m(q) for a dense query of dimension() floats.
  void evaluate(const float* q, double* out) const noexcept;
  /// The same for a query given by its non-zeros (indices ascending).
  void evaluate_sparse(const std::uint32_t* indices, const float* values, std::size_t nnz,
                       double* out) const noexcept;

  /// h_dm(s) - h_dm(0): one dimension's contribution (what the lookup table
  /// of hik_table.hpp samples).
  double dimension_term(std::size_t d, std::size_t m, double s) const noexcept;
  /// Distinct values of dimension d (ascending; empty when all x_jd are 0).
  const float* dimension_values(std::size_t d, std::size_t* count) const noexcept;
  /// sum_d h_dm(0): the value of f_m at q = 0.
  double constant(std::size_t m) const noexcept { return constant_[m]; }
  /// Slope of h_dm on (u_{k-1}, u_k] for the distinct values u of dimension
  /// d, k = 0..count (k = 0: below the smallest value, sum_j A(j, m); k =
  /// count: above the largest, 0).
  double slope(std::size_t d, std::size_t m, std::size_t k) const noexcept;

  std::size_t memory_bytes() const noexcept;

 private:
  /// Adds the terms of `count` non-zero dimensions (indices ascending).
  void accumulate(const std::uint32_t* indices, const float* values, std::size_t count, double* out) const noexcept;

  std::size_t dimension_ = 0;
  std::size_t outputs_ = 0;
  std::vector<std::size_t> value_start_;  // d + 1 offsets into values_
  std::vector<float> values_;             // distinct values per dimension, ascending
  std::vector<std::size_t> row_start_;    // d offsets (in rows) into table_; a dimension
                                          // with u values has u + 1 rows, 0 if u = 0
  // Row r = (value index k of dimension d): 2M doubles, first the M values
  // below_k - h(0) (sum of A x over values < u_k, shifted by h(0)), then the
  // M slopes (sum of A over values >= u_k).
  std::vector<double> table_;
  std::vector<double> constant_;          // M
};

}  // namespace centrist::kernels
