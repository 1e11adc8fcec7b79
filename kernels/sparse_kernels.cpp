#include "kernels/sparse_kernels.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/blocked_range2d.h>
#include <tbb/parallel_for.h>

namespace centrist::kernels {
namespace {

// The per-dimension terms, identical to the dense ones in
// kernel_functions.cpp (so sparse and dense agree on integer data exactly).
struct MinTerm {
  float operator()(float x, float y) const noexcept { return y < x ? y : x; }
};
struct ProductTerm {
  float operator()(float x, float y) const noexcept { return x * y; }
};
struct Chi2Term {
  float operator()(float x, float y) const noexcept {
    const float s = x + y;
    return s > 0.0f ? (2.0f * x * y) / s : 0.0f;
  }
};

template <typename F>
decltype(auto) with_term(KernelKind kind, F&& f) {
  switch (kind) {
    case KernelKind::hik: return f(MinTerm{});
    case KernelKind::linear: return f(ProductTerm{});
    case KernelKind::chi2: return f(Chi2Term{});
    case KernelKind::rbf: break;
  }
  throw std::invalid_argument("sparse kernels: RBF is not additive");
}

void require_applies(KernelKind kind, const SparseRows& X, const char* where) {
  if (!sparse_kernel_applies(kind, X)) {
    throw std::invalid_argument(std::string(where) + ": the sparse " + to_string(kind) +
                                " kernel needs an additive kernel (and non-negative data for hik)");
  }
}

// out[j] += term(v, x_jd) over the list of dimension d from position `from`.
template <typename Term>
inline void accumulate_list(const SparseRows& columns, std::uint32_t d, std::size_t from, float v, Term term,
                            float* out) noexcept {
  const std::size_t end = columns.row_start()[d + 1];
  const std::uint32_t* rows = columns.indices().data();
  const float* vals = columns.values().data();
  for (std::size_t p = from; p < end; ++p) out[rows[p]] += term(v, vals[p]);
}

}  // namespace

bool sparse_kernel_applies(KernelKind kind, const SparseRows& X) noexcept {
  if (!is_additive(kind)) return false;
  return kind != KernelKind::hik || !X.has_negative();
}

RowMatrixXf sparse_gram_matrix(KernelKind kind, const SparseRows& X) {
  require_applies(kind, X, "sparse_gram_matrix");
  const std::size_t n = X.rows();
  const SparseRows columns = X.transposed();
  // position[e]: where entry e (row i, dimension d) sits in the list of d;
  // the entries after it are the rows j > i (lists are in ascending row order).
  std::vector<std::size_t> position(X.nnz());
  {
    std::vector<std::size_t> cursor(columns.row_start().begin(), columns.row_start().end() - 1);
    for (std::size_t e = 0; e < X.nnz(); ++e) position[e] = cursor[X.indices()[e]]++;
  }
  RowMatrixXf K(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
  with_term(kind, [&](auto term) {
    // Upper triangle, row by row: row i costs sum over its dimensions of the
    // rest of each list, so rows get cheaper with i (grain 1 balances that).
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 1), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t i = r.begin(); i < r.end(); ++i) {
        float* Ki = K.row(static_cast<Eigen::Index>(i)).data();
        std::fill(Ki + i, Ki + n, 0.0f);
        const std::size_t first = X.row_start()[i];
        for (std::size_t e = first; e < X.row_start()[i + 1]; ++e) {
          accumulate_list(columns, X.indices()[e], position[e], X.values()[e], term, Ki);
        }
      }
    });
    return 0;
  });
  // Mirror the upper triangle, in cache-sized tiles.
  constexpr std::size_t kTile = 64;
  tbb::parallel_for(tbb::blocked_range2d<std::size_t>(0, n, kTile, 0, n, kTile),
                    [&](const tbb::blocked_range2d<std::size_t>& r) {
                      for (std::size_t i = r.rows().begin(); i < r.rows().end(); ++i) {
                        for (std::size_t j = r.cols().begin(); j < std::min(r.cols().end(), i); ++j) {
                          K(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) =
                              K(static_cast<Eigen::Index>(j), static_cast<Eigen::Index>(i));
                        }
                      }
                    });
  return K;
}

SparseKernelIndex::SparseKernelIndex(KernelKind kind, const SparseRows& X)
    : kind_(kind), rows_(X.rows()) {
  require_applies(kind, X, "SparseKernelIndex");
  columns_ = X.transposed();
}

void SparseKernelIndex::row(const std::uint32_t* indices, const float* values, std::size_t nnz,
                            float* out) const noexcept {
  std::fill(out, out + rows_, 0.0f);
  // with_term throws only for RBF, which the constructor rejected.
  switch (kind_) {
    case KernelKind::hik:
      for (std::size_t e = 0; e < nnz; ++e)
        accumulate_list(columns_, indices[e], columns_.row_start()[indices[e]], values[e], MinTerm{}, out);
      break;
    case KernelKind::linear:
      for (std::size_t e = 0; e < nnz; ++e)
        accumulate_list(columns_, indices[e], columns_.row_start()[indices[e]], values[e], ProductTerm{}, out);
      break;
    case KernelKind::chi2:
      for (std::size_t e = 0; e < nnz; ++e)
        accumulate_list(columns_, indices[e], columns_.row_start()[indices[e]], values[e], Chi2Term{}, out);
      break;
    case KernelKind::rbf: break;
  }
}

void SparseKernelIndex::row_dense(const float* q, float* out) const {
  std::vector<std::uint32_t> idx;
  std::vector<float> val;
  const std::size_t d = cols();
  for (std::size_t k = 0; k < d; ++k) {
    if (q[k] != 0.0f) {
      idx.push_back(static_cast<std::uint32_t>(k));
      val.push_back(q[k]);
    }
  }
  row(idx.data(), val.data(), idx.size(), out);
}

RowMatrixXf sparse_kernel_matrix(KernelKind kind, const SparseRows& A, const SparseRows& B) {
  if (A.cols() != B.cols()) {
    throw std::invalid_argument("sparse_kernel_matrix: " + std::to_string(A.cols()) + " vs " +
                                std::to_string(B.cols()) + " columns");
  }
  require_applies(kind, A, "sparse_kernel_matrix");
  const SparseKernelIndex index(kind, B);
  RowMatrixXf K(static_cast<Eigen::Index>(A.rows()), static_cast<Eigen::Index>(B.rows()));
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, A.rows(), 1), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t i = r.begin(); i < r.end(); ++i) {
      index.row(A.row_indices(i), A.row_values(i), A.row_nnz(i), K.row(static_cast<Eigen::Index>(i)).data());
    }
  });
  return K;
}

}  // namespace centrist::kernels
