#include "kernels/sparse_rows.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

namespace centrist::kernels {

std::size_t gather_nonzeros(const float* x, std::size_t begin, std::size_t end, std::uint32_t* indices,
                            float* values) noexcept {
  std::size_t n = 0;
  std::size_t d = begin;
  for (; d + 8 <= end; d += 8) {
    unsigned mask = 0;
    for (unsigned k = 0; k < 8; ++k) mask |= static_cast<unsigned>(x[d + k] != 0.0f) << k;
    while (mask != 0) {
      const auto k = static_cast<unsigned>(__builtin_ctz(mask));
      mask &= mask - 1;
      indices[n] = static_cast<std::uint32_t>(d + k);
      values[n] = x[d + k];
      ++n;
    }
  }
  for (; d < end; ++d) {
    if (x[d] != 0.0f) {
      indices[n] = static_cast<std::uint32_t>(d);
      values[n] = x[d];
      ++n;
    }
  }
  return n;
}

SparseRows SparseRows::from_dense(const RowsRef& X) {
  if (static_cast<std::uint64_t>(X.cols()) > std::numeric_limits<std::uint32_t>::max()) {
    throw std::invalid_argument("SparseRows::from_dense: more than 2^32 - 1 columns");
  }
  SparseRows s;
  s.cols_ = static_cast<std::size_t>(X.cols());
  const auto rows = static_cast<std::size_t>(X.rows());
  s.row_start_.assign(rows + 1, 0);
  std::size_t nnz = 0;
  for (std::size_t i = 0; i < rows; ++i) {
    const float* r = X.row(static_cast<Eigen::Index>(i)).data();
    for (std::size_t j = 0; j < s.cols_; ++j) nnz += r[j] != 0.0f;
    s.row_start_[i + 1] = nnz;
  }
  s.indices_.resize(nnz);
  s.values_.resize(nnz);
  std::size_t e = 0;
  for (std::size_t i = 0; i < rows; ++i) {
    const float* r = X.row(static_cast<Eigen::Index>(i)).data();
    for (std::size_t j = 0; j < s.cols_; ++j) {
      if (r[j] != 0.0f) {
        s.indices_[e] = static_cast<std::uint32_t>(j);
        s.values_[e] = r[j];
        ++e;
      }
    }
  }
  return s;
}

SparseRows SparseRows::from_csr(std::size_t cols, std::vector<std::size_t> row_start,
                                core::LargeVector<std::uint32_t> indices, core::LargeVector<float> values) {
  const auto fail = [](const std::string& what) { throw std::invalid_argument("SparseRows::from_csr: " + what); };
  if (row_start.empty() || row_start.front() != 0) fail("row_start must start with 0");
  if (row_start.back() != indices.size()) fail("row_start must end with the number of entries");
  if (indices.size() != values.size()) fail("indices and values differ in size");
  for (std::size_t i = 0; i + 1 < row_start.size(); ++i) {
    if (row_start[i + 1] < row_start[i]) fail("row_start decreases at row " + std::to_string(i));
    for (std::size_t e = row_start[i]; e < row_start[i + 1]; ++e) {
      if (indices[e] >= cols) fail("column index " + std::to_string(indices[e]) + " out of range");
      if (e > row_start[i] && indices[e] <= indices[e - 1]) fail("indices of row " + std::to_string(i) + " not ascending");
      if (values[e] == 0.0f) fail("stored zero in row " + std::to_string(i));
    }
  }
  SparseRows s;
  s.cols_ = cols;
  s.row_start_ = std::move(row_start);
  s.indices_ = std::move(indices);
  s.values_ = std::move(values);
  return s;
}

double SparseRows::density() const noexcept {
  const double cells = static_cast<double>(rows()) * static_cast<double>(cols_);
  return cells > 0 ? static_cast<double>(nnz()) / cells : 0.0;
}

bool SparseRows::has_negative() const noexcept {
  return std::any_of(values_.begin(), values_.end(), [](float v) { return v < 0.0f; });
}

SparseRows SparseRows::transposed() const {
  SparseRows t;
  t.cols_ = rows();
  t.row_start_.assign(cols_ + 1, 0);
  for (std::uint32_t j : indices_) ++t.row_start_[j + 1];
  for (std::size_t j = 0; j < cols_; ++j) t.row_start_[j + 1] += t.row_start_[j];
  t.indices_.resize(nnz());
  t.values_.resize(nnz());
  std::vector<std::size_t> cursor(t.row_start_.begin(), t.row_start_.end() - 1);
  for (std::size_t i = 0; i < rows(); ++i) {
    for (std::size_t e = row_start_[i]; e < row_start_[i + 1]; ++e) {
      const std::size_t p = cursor[indices_[e]]++;
      t.indices_[p] = static_cast<std::uint32_t>(i);
      t.values_[p] = values_[e];
    }
  }
  return t;
}

SparseRows SparseRows::select_rows(const std::vector<int>& rows_wanted) const {
  SparseRows s;
  s.cols_ = cols_;
  s.row_start_.assign(rows_wanted.size() + 1, 0);
  for (std::size_t k = 0; k < rows_wanted.size(); ++k) {
    const int r = rows_wanted[k];
    if (r < 0 || static_cast<std::size_t>(r) >= rows()) {
      throw std::invalid_argument("SparseRows::select_rows: row " + std::to_string(r) + " out of range");
    }
    s.row_start_[k + 1] = s.row_start_[k] + row_nnz(static_cast<std::size_t>(r));
  }
  s.indices_.reserve(s.row_start_.back());
  s.values_.reserve(s.row_start_.back());
  for (int r : rows_wanted) {
    const auto i = static_cast<std::size_t>(r);
    s.indices_.insert(s.indices_.end(), indices_.begin() + static_cast<std::ptrdiff_t>(row_start_[i]),
                      indices_.begin() + static_cast<std::ptrdiff_t>(row_start_[i + 1]));
    s.values_.insert(s.values_.end(), values_.begin() + static_cast<std::ptrdiff_t>(row_start_[i]),
                     values_.begin() + static_cast<std::ptrdiff_t>(row_start_[i + 1]));
  }
  return s;
}

RowMatrixXf SparseRows::to_dense() const {
  RowMatrixXf X = RowMatrixXf::Zero(static_cast<Eigen::Index>(rows()), static_cast<Eigen::Index>(cols_));
  for (std::size_t i = 0; i < rows(); ++i) row_to_dense(i, X.row(static_cast<Eigen::Index>(i)).data());
  return X;
}

void SparseRows::row_to_dense(std::size_t i, float* out) const noexcept {
  std::fill(out, out + cols_, 0.0f);
  for (std::size_t e = row_start_[i]; e < row_start_[i + 1]; ++e) out[indices_[e]] = values_[e];
}

}  // namespace centrist::kernels
