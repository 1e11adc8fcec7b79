#include "kernels/kernel_matrix.hpp"

#include <stdexcept>
#include <string>

#include "kernels/sparse_kernels.hpp"
#include "kernels/sparse_rows.hpp"
#include "kernels/tile_rows.hpp"

namespace centrist::kernels {
namespace {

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
  const auto n = static_cast<std::size_t>(X.rows());
  RowMatrixXf K(X.rows(), X.rows());
  // The upper triangle, each row range mirrored into the lower one.
  detail::for_each_tile_row(n, n, true, [&](std::size_t i, std::size_t j0, std::size_t j1) {
    const auto r = static_cast<Eigen::Index>(i);
    float* Ki = K.row(r).data();
    kernel_row_range(params, X.row(r).data(), X, j0, j1, Ki);
    for (std::size_t j = j0; j < j1; ++j) K(static_cast<Eigen::Index>(j), r) = Ki[j];
  });
  return K;
}

RowMatrixXf dense_rectangular(const KernelParams& params, const RowsRef& A, const RowsRef& B) {
  RowMatrixXf K(A.rows(), B.rows());
  detail::for_each_tile_row(static_cast<std::size_t>(A.rows()), static_cast<std::size_t>(B.rows()), false,
                            [&](std::size_t i, std::size_t j0, std::size_t j1) {
                              const auto r = static_cast<Eigen::Index>(i);
                              kernel_row_range(params, A.row(r).data(), B, j0, j1, K.row(r).data());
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
