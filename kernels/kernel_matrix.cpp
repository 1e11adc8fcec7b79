#include "kernels/kernel_matrix.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "kernels/sparse_kernels.hpp"
#include "kernels/sparse_rows.hpp"

namespace centrist::kernels {
namespace {

constexpr Eigen::Index kTile = 64;

bool negative_entry(const RowsRef& X) noexcept {
  for (Eigen::Index i = 0; i < X.rows(); ++i) {
    if ((X.row(i).array() < 0.0f).any()) return true;
  }
  return false;
}

bool take_sparse(const KernelParams& params, const RowsRef& X, GramMethod method) {
  switch (method) {
    case GramMethod::dense: return false;
    case GramMethod::sparse: return true;
    case GramMethod::automatic: break;
  }
  if (!is_additive(params.kind) || density(X) > kSparseGramDensity) return false;
  return params.kind != KernelKind::hik || !negative_entry(X);
}

RowMatrixXf dense_gram(const KernelParams& params, const RowsRef& X) {
  const Eigen::Index n = X.rows();
  RowMatrixXf K(n, n);
  // Tiles (bi, bj) with bi <= bj of the upper triangle, flattened.
  const Eigen::Index tiles = (n + kTile - 1) / kTile;
  std::vector<std::pair<Eigen::Index, Eigen::Index>> work;
  work.reserve(static_cast<std::size_t>(tiles * (tiles + 1) / 2));
  for (Eigen::Index bi = 0; bi < tiles; ++bi)
    for (Eigen::Index bj = bi; bj < tiles; ++bj) work.emplace_back(bi, bj);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, work.size(), 1), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t w = r.begin(); w < r.end(); ++w) {
      const auto [bi, bj] = work[w];
      const Eigen::Index i_end = std::min(n, (bi + 1) * kTile);
      const Eigen::Index j_end = std::min(n, (bj + 1) * kTile);
      for (Eigen::Index i = bi * kTile; i < i_end; ++i) {
        const Eigen::Index j0 = std::max(i, bj * kTile);
        float* Ki = K.row(i).data();
        kernel_row_range(params, X.row(i).data(), X, static_cast<std::size_t>(j0), static_cast<std::size_t>(j_end), Ki);
        for (Eigen::Index j = j0; j < j_end; ++j) K(j, i) = Ki[j];
      }
    }
  });
  return K;
}

RowMatrixXf dense_rectangular(const KernelParams& params, const RowsRef& A, const RowsRef& B) {
  const Eigen::Index m = A.rows();
  const Eigen::Index n = B.rows();
  RowMatrixXf K(m, n);
  const Eigen::Index ti = (m + kTile - 1) / kTile;
  const Eigen::Index tj = (n + kTile - 1) / kTile;
  tbb::parallel_for(tbb::blocked_range<Eigen::Index>(0, ti * tj, 1), [&](const tbb::blocked_range<Eigen::Index>& r) {
    for (Eigen::Index w = r.begin(); w < r.end(); ++w) {
      const Eigen::Index bi = w / tj;
      const Eigen::Index bj = w % tj;
      for (Eigen::Index i = bi * kTile; i < std::min(m, (bi + 1) * kTile); ++i) {
        kernel_row_range(params, A.row(i).data(), B, static_cast<std::size_t>(bj * kTile),
                         static_cast<std::size_t>(std::min(n, (bj + 1) * kTile)), K.row(i).data());
      }
    }
  });
  return K;
}

}  // namespace

double density(const RowsRef& X) noexcept {
  const double cells = static_cast<double>(X.rows()) * static_cast<double>(X.cols());
  if (cells == 0) return 0.0;
  double nnz = 0;
  for (Eigen::Index i = 0; i < X.rows(); ++i) nnz += static_cast<double>((X.row(i).array() != 0.0f).count());
  return nnz / cells;
}

RowMatrixXf gram_matrix(const KernelParams& params, const RowsRef& X, GramMethod method) {
  params.validate();
  if (take_sparse(params, X, method)) return sparse_gram_matrix(params.kind, SparseRows::from_dense(X));
  return dense_gram(params, X);
}

RowMatrixXf kernel_matrix(const KernelParams& params, const RowsRef& A, const RowsRef& B, GramMethod method) {
  params.validate();
  if (A.cols() != B.cols()) {
    throw std::invalid_argument("kernel_matrix: A has " + std::to_string(A.cols()) + " columns, B " +
                                std::to_string(B.cols()));
  }
  if (take_sparse(params, B, method) && (method == GramMethod::sparse || take_sparse(params, A, method))) {
    return sparse_kernel_matrix(params.kind, SparseRows::from_dense(A), SparseRows::from_dense(B));
  }
  return dense_rectangular(params, A, B);
}

}  // namespace centrist::kernels
