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

void require_applies(KernelKind kind, const SparseRows& X, const char* where) {
  if (!sparse_kernel_applies(kind, X)) {
    throw std::invalid_argument(std::string(where) + ": the sparse " + to_string(kind) +
                                " kernel needs an additive kernel (and non-negative data for hik)");
  }
}

// out[j] += term(v, x_jd) over the entries of one inverted list from `from`.
template <typename Term>
inline void accumulate_list(const std::uint32_t* rows, const float* vals, std::size_t from, std::size_t end, float v,
                            Term term, float* out) noexcept {
  for (std::size_t p = from; p < end; ++p) out[rows[p]] += term(v, vals[p]);
}

}  // namespace

bool sparse_kernel_applies(KernelKind kind, const SparseRows& X) noexcept {
  if (!is_additive(kind)) return false;
  return kind != KernelKind::hik || !X.has_negative();
}

SparseKernelIndex::SparseKernelIndex(KernelKind kind, const SparseRows& X) : kind_(kind), rows_(X.rows()) {
  require_applies(kind, X, "SparseKernelIndex");
  const std::size_t d = X.cols();
  std::vector<std::size_t> count(d, 0);
  for (std::uint32_t c : X.indices()) ++count[c];
  dense_slot_.assign(d, -1);
  std::int32_t dense = 0;
  for (std::size_t c = 0; c < d; ++c) {
    if (rows_ > 0 && static_cast<double>(count[c]) >= kDenseColumnShare * static_cast<double>(rows_)) {
      dense_slot_[c] = dense++;
    }
  }
  dense_ = RowMatrixXf::Zero(static_cast<Eigen::Index>(rows_), dense);
  // Inverted lists of the sparse columns only (a CSR of the transpose).
  std::vector<std::size_t> start(d + 1, 0);
  for (std::uint32_t c : X.indices()) {
    if (dense_slot_[c] < 0) ++start[c + 1];
  }
  for (std::size_t c = 0; c < d; ++c) start[c + 1] += start[c];
  std::vector<std::uint32_t> list_rows(start[d]);
  std::vector<float> list_values(start[d]);
  std::vector<std::size_t> cursor(start.begin(), start.end() - 1);
  for (std::size_t i = 0; i < rows_; ++i) {
    for (std::size_t e = 0; e < X.row_nnz(i); ++e) {
      const std::uint32_t c = X.row_indices(i)[e];
      const float v = X.row_values(i)[e];
      if (const std::int32_t slot = dense_slot_[c]; slot >= 0) {
        dense_(static_cast<Eigen::Index>(i), slot) = v;
      } else {
        const std::size_t p = cursor[c]++;
        list_rows[p] = static_cast<std::uint32_t>(i);
        list_values[p] = v;
      }
    }
  }
  lists_ = SparseRows::from_csr(rows_, std::move(start), std::move(list_rows), std::move(list_values));
}

void SparseKernelIndex::add_sparse_part(const std::uint32_t* indices, const float* values, std::size_t nnz,
                                        std::size_t first, float* out) const noexcept {
  const std::uint32_t* rows = lists_.indices().data();
  const float* vals = lists_.values().data();
  const auto sparse_part = [&](auto term) {
    for (std::size_t e = 0; e < nnz; ++e) {
      const std::uint32_t c = indices[e];
      if (dense_slot_[c] >= 0) continue;
      const std::size_t s = lists_.row_start()[c];
      const std::size_t end = lists_.row_start()[c + 1];
      const std::size_t from =
          first == 0 ? s : static_cast<std::size_t>(std::lower_bound(rows + s, rows + end, first) - rows);
      accumulate_list(rows, vals, from, end, values[e], term, out);
    }
  };
  switch (kind_) {
    case KernelKind::hik: sparse_part(MinTerm{}); break;
    case KernelKind::linear: sparse_part(ProductTerm{}); break;
    case KernelKind::chi2: sparse_part(Chi2Term{}); break;
    case KernelKind::rbf: break;  // rejected by the constructor
  }
}

RowMatrixXf SparseKernelIndex::compact(const SparseRows& A) const {
  RowMatrixXf C = RowMatrixXf::Zero(static_cast<Eigen::Index>(A.rows()), dense_.cols());
  if (C.cols() == 0) return C;
  for (std::size_t i = 0; i < A.rows(); ++i) {
    for (std::size_t e = 0; e < A.row_nnz(i); ++e) {
      if (const std::int32_t slot = dense_slot_[A.row_indices(i)[e]]; slot >= 0) {
        C(static_cast<Eigen::Index>(i), slot) = A.row_values(i)[e];
      }
    }
  }
  return C;
}

void SparseKernelIndex::row(const std::uint32_t* indices, const float* values, std::size_t nnz,
                            float* out) const noexcept {
  const auto D = static_cast<std::size_t>(dense_.cols());
  if (D > 0) {
    // The query's values in the dense columns, compacted. A query has at
    // most one value per column, so a small stack buffer is not enough in
    // general: use the heap only when the dense part is wide.
    std::vector<float> qd(D, 0.0f);
    for (std::size_t e = 0; e < nnz; ++e) {
      if (const std::int32_t slot = dense_slot_[indices[e]]; slot >= 0) qd[static_cast<std::size_t>(slot)] = values[e];
    }
    kernel_row_range({kind_, 1.0}, qd.data(), dense_, 0, rows_, out);
  } else {
    std::fill(out, out + rows_, 0.0f);
  }
  add_sparse_part(indices, values, nnz, 0, out);
}

float SparseKernelIndex::value(const std::uint32_t* indices, const float* values, std::size_t nnz,
                               std::size_t j) const {
  const auto D = static_cast<std::size_t>(dense_.cols());
  float out = 0.0f;
  if (D > 0) {
    std::vector<float> qd(D, 0.0f);
    for (std::size_t e = 0; e < nnz; ++e) {
      if (const std::int32_t slot = dense_slot_[indices[e]]; slot >= 0) qd[static_cast<std::size_t>(slot)] = values[e];
    }
    out = kernel_value({kind_, 1.0}, qd.data(), dense_.row(static_cast<Eigen::Index>(j)).data(), D);
  }
  const std::uint32_t* rows = lists_.indices().data();
  const float* vals = lists_.values().data();
  const auto sparse_part = [&](auto term) {
    for (std::size_t e = 0; e < nnz; ++e) {
      const std::uint32_t c = indices[e];
      if (dense_slot_[c] >= 0) continue;
      const std::uint32_t* begin = rows + lists_.row_start()[c];
      const std::uint32_t* end = rows + lists_.row_start()[c + 1];
      const std::uint32_t* p = std::lower_bound(begin, end, static_cast<std::uint32_t>(j));
      if (p != end && *p == j) out += term(values[e], vals[p - rows]);
    }
  };
  switch (kind_) {
    case KernelKind::hik: sparse_part(MinTerm{}); break;
    case KernelKind::linear: sparse_part(ProductTerm{}); break;
    case KernelKind::chi2: sparse_part(Chi2Term{}); break;
    case KernelKind::rbf: break;
  }
  return out;
}

void SparseKernelIndex::row_dense(const float* q, float* out) const {
  std::vector<std::uint32_t> idx;
  std::vector<float> val;
  for (std::size_t k = 0; k < cols(); ++k) {
    if (q[k] != 0.0f) {
      idx.push_back(static_cast<std::uint32_t>(k));
      val.push_back(q[k]);
    }
  }
  row(idx.data(), val.data(), idx.size(), out);
}

namespace {

constexpr std::size_t kTile = 64;

// K(i, j) = k(a_i, b_j) on the compact dense columns, in tiles that stay in
// cache; only j >= i when `upper` (a Gram matrix, a == b).
void dense_tiles(KernelKind kind, const RowMatrixXf& A, const RowMatrixXf& B, bool upper, RowMatrixXf& K) {
  const auto m = static_cast<std::size_t>(A.rows());
  const auto n = static_cast<std::size_t>(B.rows());
  const auto D = static_cast<std::size_t>(A.cols());
  const KernelParams params{kind, 1.0};
  const std::size_t ti = (m + kTile - 1) / kTile;
  const std::size_t tj = (n + kTile - 1) / kTile;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, ti * tj, 1), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t w = r.begin(); w < r.end(); ++w) {
      const std::size_t bi = w / tj;
      const std::size_t bj = w % tj;
      if (upper && bj < bi) continue;
      for (std::size_t i = bi * kTile; i < std::min(m, (bi + 1) * kTile); ++i) {
        float* Ki = K.row(static_cast<Eigen::Index>(i)).data();
        const std::size_t j0 = upper ? std::max(i, bj * kTile) : bj * kTile;
        const std::size_t j1 = std::min(n, (bj + 1) * kTile);
        if (D > 0) {
          kernel_row_range(params, A.row(static_cast<Eigen::Index>(i)).data(), B, j0, j1, Ki);
        } else {
          std::fill(Ki + j0, Ki + j1, 0.0f);
        }
      }
    }
  });
}

}  // namespace

RowMatrixXf sparse_gram_matrix(KernelKind kind, const SparseRows& X) {
  require_applies(kind, X, "sparse_gram_matrix");
  const std::size_t n = X.rows();
  const SparseKernelIndex index(kind, X);
  RowMatrixXf K(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
  // Upper triangle: dense columns in tiles, then the sparse columns row by
  // row on top (row i costs about n - i: grain 1 balances).
  dense_tiles(kind, index.dense_part(), index.dense_part(), true, K);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 1), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t i = r.begin(); i < r.end(); ++i) {
      index.add_sparse_part(X.row_indices(i), X.row_values(i), X.row_nnz(i), i, K.row(static_cast<Eigen::Index>(i)).data());
    }
  });
  // Mirror the upper triangle, in cache-sized tiles.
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

RowMatrixXf sparse_kernel_matrix(KernelKind kind, const SparseRows& A, const SparseRows& B) {
  if (A.cols() != B.cols()) {
    throw std::invalid_argument("sparse_kernel_matrix: " + std::to_string(A.cols()) + " vs " +
                                std::to_string(B.cols()) + " columns");
  }
  require_applies(kind, A, "sparse_kernel_matrix");
  const SparseKernelIndex index(kind, B);
  RowMatrixXf K(static_cast<Eigen::Index>(A.rows()), static_cast<Eigen::Index>(B.rows()));
  dense_tiles(kind, index.compact(A), index.dense_part(), false, K);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, A.rows(), 1), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t i = r.begin(); i < r.end(); ++i) {
      index.add_sparse_part(A.row_indices(i), A.row_values(i), A.row_nnz(i), 0, K.row(static_cast<Eigen::Index>(i)).data());
    }
  });
  return K;
}

}  // namespace centrist::kernels
