#include "kernels/fast_hik.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "kernels/isa_kernels.hpp"

namespace centrist::kernels {
namespace {

struct Entry {
  float value;
  std::uint32_t row;
};

void check_inputs(const SparseRows& X, const RowMatrixXd& A) {
  if (static_cast<std::size_t>(A.rows()) != X.rows()) {
    throw std::invalid_argument("HikSumEvaluator: " + std::to_string(X.rows()) + " vectors but " +
                                std::to_string(A.rows()) + " coefficient rows");
  }
  if (X.rows() == 0) throw std::invalid_argument("HikSumEvaluator: no vectors");
  if (A.cols() < 1) throw std::invalid_argument("HikSumEvaluator: no output (A has no column)");
  if (!A.allFinite()) throw std::invalid_argument("HikSumEvaluator: non-finite coefficient");
  for (float v : X.values()) {
    if (!std::isfinite(v)) throw std::invalid_argument("HikSumEvaluator: non-finite vector entry");
  }
}

// Pass 1: each dimension's entries sorted by (value, row), and the count of
// distinct values including the implicit zero (always present when a row
// lacks the dimension, and for an empty dimension).
std::vector<std::size_t> sort_columns(const SparseRows& columns, std::size_t n, std::vector<Entry>& sorted) {
  const std::size_t D = columns.rows();
  sorted.resize(columns.nnz());
  std::vector<std::size_t> distinct(D, 0);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, D, 64), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t d = r.begin(); d < r.end(); ++d) {
      const std::size_t s = columns.row_start()[d];
      const std::size_t e = columns.row_start()[d + 1];
      for (std::size_t p = s; p < e; ++p) sorted[p] = {columns.values()[p], columns.indices()[p]};
      std::sort(sorted.begin() + static_cast<std::ptrdiff_t>(s), sorted.begin() + static_cast<std::ptrdiff_t>(e),
                [](const Entry& a, const Entry& b) { return a.value < b.value || (a.value == b.value && a.row < b.row); });
      std::size_t u = (e - s < n) ? 1 : 0;  // the zero group
      for (std::size_t p = s; p < e; ++p) u += (p == s || sorted[p].value != sorted[p - 1].value);
      distinct[d] = u;
    }
  });
  return distinct;
}

// One dimension's G value groups in ascending order, with per output the
// sum of A (sa) and of A x (sax) over each group. The `count` entries of the
// dimension come sorted (by value) and in row order (rows, ascending); the
// zero group (values are never stored as 0 in sparse rows) goes between the
// negatives and the positives, its A summed as the total minus the rows
// that have the dimension, in row order. Writes the values to u.
void group_sums(const Entry* sorted, const std::uint32_t* rows, std::size_t count, std::size_t n,
                const RowMatrixXd& A, const std::vector<double>& total, std::size_t G, float* u,
                std::vector<double>& sa, std::vector<double>& sax) {
  const std::size_t M = total.size();
  sa.assign(G * M, 0.0);
  sax.assign(G * M, 0.0);
  std::vector<double> zero_sa(total);
  for (std::size_t p = 0; p < count; ++p)
    for (std::size_t m = 0; m < M; ++m) zero_sa[m] -= A(static_cast<Eigen::Index>(rows[p]), static_cast<Eigen::Index>(m));
  std::size_t g = 0;
  bool zero_pending = count < n;
  const auto emit_zero = [&] {
    u[g] = 0.0f;
    for (std::size_t m = 0; m < M; ++m) sa[g * M + m] = zero_sa[m];
    ++g;
    zero_pending = false;
  };
  for (std::size_t p = 0; p < count; ++p) {
    const float v = sorted[p].value;
    if (zero_pending && v > 0.0f) emit_zero();
    if (g == 0 || u[g - 1] != v) u[g++] = v;
    const std::size_t gi = g - 1;
    const auto row = static_cast<Eigen::Index>(sorted[p].row);
    for (std::size_t m = 0; m < M; ++m) {
      const double a = A(row, static_cast<Eigen::Index>(m));
      sa[gi * M + m] += a;
      sax[gi * M + m] += a * static_cast<double>(v);
    }
  }
  if (zero_pending) emit_zero();
}

// Rows k = 0..G of one dimension (2M doubles each, see the header): prefix
// sums of sax below, suffix sums of sa as slopes, shifted by h(0) (the below
// sum at the first value >= 0: h(0) = below + 0 * slope), which goes to h0.
void tabulate_rows(const float* u, std::size_t G, std::size_t M, const std::vector<double>& sa,
                   const std::vector<double>& sax, double* rows, double* h0) {
  for (std::size_t m = 0; m < M; ++m) {
    double below = 0.0;
    for (std::size_t k = 0; k <= G; ++k) {
      rows[k * 2 * M + m] = below;
      if (k < G) below += sax[k * M + m];
    }
    double slope = 0.0;
    for (std::size_t k = G + 1; k-- > 0;) {
      if (k < G) slope += sa[k * M + m];
      rows[k * 2 * M + M + m] = slope;
    }
  }
  const std::size_t k0 = static_cast<std::size_t>(std::lower_bound(u, u + G, 0.0f) - u);
  for (std::size_t m = 0; m < M; ++m) {
    const double z = rows[k0 * 2 * M + m];
    h0[m] = z;
    for (std::size_t k = 0; k <= G; ++k) rows[k * 2 * M + m] -= z;
  }
}

}  // namespace

HikSumEvaluator::HikSumEvaluator(const SparseRows& X, const RowMatrixXd& A) {
  check_inputs(X, A);
  dimension_ = X.cols();
  outputs_ = static_cast<std::size_t>(A.cols());
  const std::size_t M = outputs_;
  const std::size_t D = dimension_;
  const std::size_t n = X.rows();
  const SparseRows columns = X.transposed();
  std::vector<double> total(M, 0.0);  // sum_j A(j, m), in row order
  for (std::size_t j = 0; j < n; ++j)
    for (std::size_t m = 0; m < M; ++m) total[m] += A(static_cast<Eigen::Index>(j), static_cast<Eigen::Index>(m));
  std::vector<Entry> sorted;
  const std::vector<std::size_t> distinct = sort_columns(columns, n, sorted);
  value_start_.assign(D + 1, 0);
  row_start_.assign(D, 0);
  std::size_t rows_total = 0;
  for (std::size_t d = 0; d < D; ++d) {
    value_start_[d + 1] = value_start_[d] + distinct[d];
    row_start_[d] = rows_total;
    rows_total += distinct[d] + 1;
  }
  values_.assign(value_start_[D], 0.0f);
  table_.assign(rows_total * 2 * M, 0.0);
  std::vector<double> h0(D * M, 0.0);
  // Pass 2: group sums, prefix sums below, suffix sums of the slopes.
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, D, 64), [&](const tbb::blocked_range<std::size_t>& r) {
    std::vector<double> sa, sax;  // per group, per output: sum of A, sum of A x
    for (std::size_t d = r.begin(); d < r.end(); ++d) {
      const std::size_t s = columns.row_start()[d];
      float* u = values_.data() + value_start_[d];
      group_sums(sorted.data() + s, columns.indices().data() + s, columns.row_start()[d + 1] - s, n, A, total,
                 distinct[d], u, sa, sax);
      tabulate_rows(u, distinct[d], M, sa, sax, table_.data() + row_start_[d] * 2 * M, h0.data() + d * M);
    }
  });
  constant_.assign(M, 0.0);
  for (std::size_t d = 0; d < D; ++d)
    for (std::size_t m = 0; m < M; ++m) constant_[m] += h0[d * M + m];
}

namespace {

// Index of the first of the n ascending values a[] that is >= v (n may be
// 0), without data-dependent branches: the lists are short and a query's
// values are unpredictable, so mispredictions would dominate.
inline std::size_t lower_bound_branchless(const float* a, std::size_t n, float v) noexcept {
  if (n == 0) return 0;
  const float* base = a;
  while (n > 1) {
    const std::size_t half = n / 2;
    base = (base[half] < v) ? base + half : base;
    n -= half;
  }
  return static_cast<std::size_t>(base - a) + (*base < v ? 1 : 0);
}

}  // namespace

// The table rows a query touches are scattered over megabytes: the loop
// finds the rows of a chunk of non-zero dimensions first (branch-free
// binary searches in the small value lists, which stay in cache) and
// prefetches them, then adds them in dimension order, so that the memory
// accesses overlap.
void HikSumEvaluator::accumulate(const std::uint32_t* indices, const float* values, std::size_t count,
                                 double* out) const noexcept {
  constexpr std::size_t kChunk = 64;
  const std::size_t M = outputs_;
  const double* rows[kChunk];
  double s[kChunk];
  for (std::size_t first = 0; first < count; first += kChunk) {
    const std::size_t n = std::min(kChunk, count - first);
    for (std::size_t c = 0; c < n; ++c) {
      const std::size_t d = indices[first + c];
      const float v = values[first + c];
      const std::size_t k = lower_bound_branchless(values_.data() + value_start_[d], value_start_[d + 1] - value_start_[d], v);
      const double* row = table_.data() + (row_start_[d] + k) * 2 * M;
      for (std::size_t o = 0; o < 2 * M; o += 8) __builtin_prefetch(row + o);  // every line of the row
      __builtin_prefetch(row + 2 * M - 1);
      rows[c] = row;
      s[c] = v;
    }
    detail::isa_kernels().add_rows(rows, s, n, M, out);  // element-wise: the same bits on every level
  }
}

void HikSumEvaluator::evaluate(const float* q, double* out) const noexcept {
  for (std::size_t m = 0; m < outputs_; ++m) out[m] = constant_[m];
  // The query's non-zeros, a block at a time.
  constexpr std::size_t kBlock = 512;
  std::uint32_t idx[kBlock];
  float val[kBlock];
  for (std::size_t begin = 0; begin < dimension_; begin += kBlock) {
    const std::size_t end = std::min(dimension_, begin + kBlock);
    accumulate(idx, val, gather_nonzeros(q, begin, end, idx, val), out);
  }
}

void HikSumEvaluator::evaluate_sparse(const std::uint32_t* indices, const float* values, std::size_t nnz,
                                      double* out) const noexcept {
  for (std::size_t m = 0; m < outputs_; ++m) out[m] = constant_[m];
  accumulate(indices, values, nnz, out);
}

double HikSumEvaluator::dimension_term(std::size_t d, std::size_t m, double s) const noexcept {
  const float* u = values_.data() + value_start_[d];
  const float* u_end = values_.data() + value_start_[d + 1];
  const auto k = static_cast<std::size_t>(
      std::lower_bound(u, u_end, s, [](float a, double b) { return static_cast<double>(a) < b; }) - u);
  const double* row = table_.data() + (row_start_[d] + k) * 2 * outputs_;
  return row[m] + s * row[outputs_ + m];
}

const float* HikSumEvaluator::dimension_values(std::size_t d, std::size_t* count) const noexcept {
  *count = value_start_[d + 1] - value_start_[d];
  return values_.data() + value_start_[d];
}

double HikSumEvaluator::slope(std::size_t d, std::size_t m, std::size_t k) const noexcept {
  return table_[(row_start_[d] + k) * 2 * outputs_ + outputs_ + m];
}

std::size_t HikSumEvaluator::memory_bytes() const noexcept {
  return values_.size() * sizeof(float) + table_.size() * sizeof(double) +
         (value_start_.size() + row_start_.size()) * sizeof(std::size_t) + constant_.size() * sizeof(double);
}

}  // namespace centrist::kernels
