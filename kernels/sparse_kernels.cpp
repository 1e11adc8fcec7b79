#include "kernels/sparse_kernels.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/blocked_range2d.h>
#include <tbb/parallel_for.h>

#include "kernels/kernel_terms.hpp"
#include "kernels/tile_rows.hpp"

namespace centrist::kernels {
namespace {

using terms::Chi2Term;
using terms::MinTerm;
using terms::ProductTerm;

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

// True when every value is an integer in [0, 255].
bool counts_8bit(const float* v, std::size_t n) noexcept {
  for (std::size_t i = 0; i < n; ++i) {
    if (!(v[i] >= 0.0f && v[i] <= 255.0f && v[i] == static_cast<float>(static_cast<int>(v[i])))) return false;
  }
  return true;
}

void to_u8(const float* v, std::size_t n, std::uint8_t* out) noexcept {
  for (std::size_t i = 0; i < n; ++i) out[i] = static_cast<std::uint8_t>(v[i]);
}

// Calls f(term) with the per-entry term of `kind` (HIK min, product, chi2);
// RBF has no sparse part (the index's constructor rejects it).
template <class F>
void with_term(KernelKind kind, F&& f) {
  switch (kind) {
    case KernelKind::hik: f(MinTerm{}); break;
    case KernelKind::linear: f(ProductTerm{}); break;
    case KernelKind::chi2: f(Chi2Term{}); break;
    case KernelKind::rbf: break;
  }
}

// Calls f(term, c, e) for every entry e of a query whose column c is one of
// the sparse (inverted-list) columns, with the kernel's per-entry term.
template <class F>
void each_sparse_entry(KernelKind kind, const std::vector<std::int32_t>& dense_slot, const std::uint32_t* indices,
                       std::size_t nnz, F&& f) {
  with_term(kind, [&](auto term) {
    for (std::size_t e = 0; e < nnz; ++e) {
      const std::uint32_t c = indices[e];
      if (dense_slot[c] < 0) f(term, c, e);
    }
  });
}

// A sparse query's values in the index's D dense columns, compacted, and
// the same as 8-bit counts when the index holds counts and so does the query
// (`counts` stays empty otherwise).
struct DenseQuery {
  std::vector<float> values;
  std::vector<std::uint8_t> counts;
};

DenseQuery dense_query(const std::vector<std::int32_t>& dense_slot, std::size_t D, bool index_counts,
                       const std::uint32_t* indices, const float* values, std::size_t nnz) {
  DenseQuery q;
  q.values.assign(D, 0.0f);
  for (std::size_t e = 0; e < nnz; ++e) {
    if (const std::int32_t slot = dense_slot[indices[e]]; slot >= 0) q.values[static_cast<std::size_t>(slot)] = values[e];
  }
  if (index_counts && counts_8bit(q.values.data(), D)) {
    q.counts.resize(D);
    to_u8(q.values.data(), D, q.counts.data());
  }
  return q;
}

// out[j] = HIK of the 8-bit rows q and M[j] (D entries), begin <= j < end.
void u8_row_range(const std::uint8_t* q, const std::uint8_t* M, std::size_t D, std::size_t begin, std::size_t end,
                  float* out) noexcept {
  std::size_t j = begin;
  for (; j + 4 <= end; j += 4) {
    const std::uint8_t* b[4] = {M + j * D, M + (j + 1) * D, M + (j + 2) * D, M + (j + 3) * D};
    std::uint32_t r[4];
    hik_u8_x4(q, b, D, r);
    for (std::size_t k = 0; k < 4; ++k) out[j + k] = static_cast<float>(r[k]);
  }
  for (; j < end; ++j) out[j] = static_cast<float>(hik_u8(q, M + j * D, D));
}

}  // namespace

bool sparse_kernel_applies(KernelKind kind, const SparseRows& X) noexcept {
  if (!is_additive(kind)) return false;
  return kind != KernelKind::hik || !X.has_negative();
}

SparseKernelIndex::SparseKernelIndex(KernelKind kind, const SparseRows& X) : kind_(kind), rows_(X.rows()) {
  require_applies(kind, X, "SparseKernelIndex");
  if (X.nnz() > std::numeric_limits<std::uint32_t>::max()) {
    throw std::invalid_argument("SparseKernelIndex: more than 2^32 - 1 non-zeros");
  }
  const std::size_t d = X.cols();
  std::vector<std::size_t> count(d, 0);
  for (std::uint32_t c : X.indices()) ++count[c];
  // 8-bit sums stay exact in float below 2^24: at most 65793 columns.
  counts_ = kind == KernelKind::hik && d < 65793 && counts_8bit(X.values().data(), X.nnz());
  const double share = counts_ ? kDenseColumnShareCounts : kDenseColumnShare;
  dense_slot_.assign(d, -1);
  std::int32_t dense = 0;
  for (std::size_t c = 0; c < d; ++c) {
    if (rows_ > 0 && static_cast<double>(count[c]) >= share * static_cast<double>(rows_)) {
      dense_slot_[c] = dense++;
    }
  }
  dense_cols_ = static_cast<std::size_t>(dense);
  if (counts_) {
    dense8_.assign(rows_ * dense_cols_, 0);
  } else {
    dense_ = RowMatrixXf::Zero(static_cast<Eigen::Index>(rows_), dense);
  }
  list_start_.assign(d + 1, 0);
  for (std::uint32_t c : X.indices()) {
    if (dense_slot_[c] < 0) ++list_start_[c + 1];
  }
  for (std::size_t c = 0; c < d; ++c) list_start_[c + 1] += list_start_[c];
  list_rows_.resize(list_start_[d]);
  list_values_.resize(list_start_[d]);
  std::vector<std::size_t> cursor(list_start_.begin(), list_start_.end() - 1);
  for (std::size_t i = 0; i < rows_; ++i) {
    for (std::size_t e = 0; e < X.row_nnz(i); ++e) {
      const std::uint32_t c = X.row_indices(i)[e];
      const float v = X.row_values(i)[e];
      if (const std::int32_t slot = dense_slot_[c]; slot >= 0) {
        if (counts_) {
          dense8_[i * dense_cols_ + static_cast<std::size_t>(slot)] = static_cast<std::uint8_t>(v);
        } else {
          dense_(static_cast<Eigen::Index>(i), slot) = v;
        }
      } else {
        const std::size_t p = cursor[c]++;
        list_rows_[p] = static_cast<std::uint32_t>(i);
        list_values_[p] = v;
      }
    }
  }
}

const float* SparseKernelIndex::dense_row(std::size_t j, std::vector<float>& buffer) const {
  if (!counts_) return dense_.row(static_cast<Eigen::Index>(j)).data();
  buffer.resize(dense_cols_);
  for (std::size_t k = 0; k < dense_cols_; ++k) buffer[k] = dense8_[j * dense_cols_ + k];
  return buffer.data();
}

RowMatrixXf SparseKernelIndex::dense_part_float() const {
  if (!counts_) return dense_;
  RowMatrixXf F(static_cast<Eigen::Index>(rows_), static_cast<Eigen::Index>(dense_cols_));
  for (std::size_t k = 0; k < dense8_.size(); ++k) F.data()[k] = dense8_[k];
  return F;
}

void SparseKernelIndex::add_sparse_part(const std::uint32_t* indices, const float* values, std::size_t nnz,
                                        std::size_t first, float* out) const noexcept {
  const std::uint32_t* rows = list_rows_.data();
  const float* vals = list_values_.data();
  each_sparse_entry(kind_, dense_slot_, indices, nnz, [&](auto term, std::uint32_t c, std::size_t e) {
    const std::size_t s = list_start_[c];
    const std::size_t end = list_start_[c + 1];
    const std::size_t from =
        first == 0 ? s : static_cast<std::size_t>(std::lower_bound(rows + s, rows + end, first) - rows);
    accumulate_list(rows, vals, from, end, values[e], term, out);
  });
}

std::vector<std::uint32_t> SparseKernelIndex::list_positions(const SparseRows& X) const {
  std::vector<std::uint32_t> position(X.nnz(), 0);
  std::vector<std::size_t> cursor(list_start_.begin(), list_start_.end() - 1);
  for (std::size_t e = 0; e < X.nnz(); ++e) {
    const std::uint32_t c = X.indices()[e];
    if (dense_slot_[c] < 0) position[e] = static_cast<std::uint32_t>(cursor[c]++);
  }
  return position;
}

void SparseKernelIndex::add_sparse_part_from(const std::uint32_t* indices, const float* values, std::size_t nnz,
                                             const std::uint32_t* from, float* out) const noexcept {
  const std::uint32_t* rows = list_rows_.data();
  const float* vals = list_values_.data();
  each_sparse_entry(kind_, dense_slot_, indices, nnz, [&](auto term, std::uint32_t c, std::size_t e) {
    accumulate_list(rows, vals, from[e], list_start_[c + 1], values[e], term, out);
  });
}

RowMatrixXf SparseKernelIndex::compact(const SparseRows& A) const {
  RowMatrixXf C = RowMatrixXf::Zero(static_cast<Eigen::Index>(A.rows()), static_cast<Eigen::Index>(dense_cols_));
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
  const std::size_t D = dense_cols_;
  if (D > 0) {
    const DenseQuery q = dense_query(dense_slot_, D, counts_, indices, values, nnz);
    if (!q.counts.empty()) {
      u8_row_range(q.counts.data(), dense8_.data(), D, 0, rows_, out);
    } else if (!counts_) {
      kernel_row_range({kind_, 1.0}, q.values.data(), dense_, 0, rows_, out);
    } else {
      // A real-valued query against count rows (rare): the float loop.
      std::vector<float> buffer;
      for (std::size_t j = 0; j < rows_; ++j)
        out[j] = kernel_value({kind_, 1.0}, q.values.data(), dense_row(j, buffer), D);
    }
  } else {
    std::fill(out, out + rows_, 0.0f);
  }
  add_sparse_part(indices, values, nnz, 0, out);
}

float SparseKernelIndex::value(const std::uint32_t* indices, const float* values, std::size_t nnz,
                               std::size_t j) const {
  const std::size_t D = dense_cols_;
  float out = 0.0f;
  if (D > 0) {
    const DenseQuery q = dense_query(dense_slot_, D, counts_, indices, values, nnz);
    if (!q.counts.empty()) {
      out = static_cast<float>(hik_u8(q.counts.data(), dense8_.data() + j * D, D));
    } else {
      std::vector<float> buffer;
      out = kernel_value({kind_, 1.0}, q.values.data(), dense_row(j, buffer), D);
    }
  }
  const std::uint32_t* rows = list_rows_.data();
  const float* vals = list_values_.data();
  each_sparse_entry(kind_, dense_slot_, indices, nnz, [&](auto term, std::uint32_t c, std::size_t e) {
    const std::uint32_t* begin = rows + list_start_[c];
    const std::uint32_t* end = rows + list_start_[c + 1];
    const std::uint32_t* p = std::lower_bound(begin, end, static_cast<std::uint32_t>(j));
    if (p != end && *p == j) out += term(values[e], vals[p - rows]);
  });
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

using detail::for_each_tile_row;
using detail::kTile;

// K(i, j) = k(a_i, b_j) on the compact dense columns.
void dense_tiles(KernelKind kind, const RowMatrixXf& A, const RowMatrixXf& B, bool upper, RowMatrixXf& K) {
  const KernelParams params{kind, 1.0};
  const bool empty = A.cols() == 0;
  for_each_tile_row(static_cast<std::size_t>(A.rows()), static_cast<std::size_t>(B.rows()), upper,
                    [&](std::size_t i, std::size_t j0, std::size_t j1) {
                      float* Ki = K.row(static_cast<Eigen::Index>(i)).data();
                      if (empty) {
                        std::fill(Ki + j0, Ki + j1, 0.0f);
                      } else {
                        kernel_row_range(params, A.row(static_cast<Eigen::Index>(i)).data(), B, j0, j1, Ki);
                      }
                    });
}

// The same on 8-bit count rows (A8: m x D, B8: n x D).
void dense_tiles_u8(const std::uint8_t* A8, std::size_t m, const std::uint8_t* B8, std::size_t n, std::size_t D,
                    bool upper, RowMatrixXf& K) {
  for_each_tile_row(m, n, upper, [&](std::size_t i, std::size_t j0, std::size_t j1) {
    u8_row_range(A8 + i * D, B8, D, j0, j1, K.row(static_cast<Eigen::Index>(i)).data());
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
  if (index.dense_columns() == 0) {
    K.setZero();
  } else if (index.integer_counts()) {
    dense_tiles_u8(index.dense_counts().data(), n, index.dense_counts().data(), n, index.dense_columns(), true, K);
  } else {
    dense_tiles(kind, index.dense_part(), index.dense_part(), true, K);
  }
  // Sparse columns on top, a block of rows at a time: the block's entries
  // are taken column by column, so that an inverted list is read once per
  // block (while it is in cache) for all the block's rows that have the
  // column. Each row still receives its terms in ascending column order.
  const std::vector<std::uint32_t> position = index.list_positions(X);
  constexpr std::size_t kRowBlock = 32;
  const std::size_t d = X.cols();
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, (n + kRowBlock - 1) / kRowBlock, 1),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      std::vector<std::uint32_t> start(d + 1);
                      std::vector<std::size_t> order;
                      std::vector<std::uint32_t> row_of;
                      for (std::size_t b = r.begin(); b < r.end(); ++b) {
                        const std::size_t i0 = b * kRowBlock;
                        const std::size_t i1 = std::min(n, i0 + kRowBlock);
                        const std::size_t e0 = X.row_start()[i0];
                        const std::size_t e1 = X.row_start()[i1];
                        // Counting sort of the block's entries by column (stable: rows ascending).
                        std::fill(start.begin(), start.end(), 0u);
                        for (std::size_t e = e0; e < e1; ++e) ++start[X.indices()[e] + 1];
                        for (std::size_t c = 0; c < d; ++c) start[c + 1] += start[c];
                        order.resize(e1 - e0);
                        for (std::size_t e = e0; e < e1; ++e) order[start[X.indices()[e]]++] = e;
                        row_of.resize(e1 - e0);
                        for (std::size_t i = i0; i < i1; ++i) {
                          for (std::size_t e = X.row_start()[i]; e < X.row_start()[i + 1]; ++e) {
                            row_of[e - e0] = static_cast<std::uint32_t>(i);
                          }
                        }
                        for (const std::size_t e : order) {
                          const std::size_t i = row_of[e - e0];
                          index.add_sparse_part_from(X.indices().data() + e, X.values().data() + e, 1, position.data() + e,
                                                     K.row(static_cast<Eigen::Index>(i)).data());
                        }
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
  const RowMatrixXf Ad = index.compact(A);
  if (index.integer_counts() && index.dense_columns() > 0 && counts_8bit(Ad.data(), static_cast<std::size_t>(Ad.size()))) {
    std::vector<std::uint8_t> A8(static_cast<std::size_t>(Ad.size()));
    to_u8(Ad.data(), A8.size(), A8.data());
    dense_tiles_u8(A8.data(), A.rows(), index.dense_counts().data(), B.rows(), index.dense_columns(), false, K);
  } else {
    dense_tiles(kind, Ad, index.dense_part_float(), false, K);
  }
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, A.rows(), 1), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t i = r.begin(); i < r.end(); ++i) {
      index.add_sparse_part(A.row_indices(i), A.row_values(i), A.row_nnz(i), 0, K.row(static_cast<Eigen::Index>(i)).data());
    }
  });
  return K;
}

}  // namespace centrist::kernels
