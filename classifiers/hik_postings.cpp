#include "classifiers/hik_postings.hpp"

#include <algorithm>
#include <stdexcept>

namespace centrist::classifiers {

HikPostings::HikPostings(const kernels::SparseRows& vectors) : vectors_(vectors.rows()), columns_(vectors.transposed()) {
  if (vectors.has_negative()) throw std::invalid_argument("HikPostings: the vectors have negative values");
}

void hik_kernel_row(const kernels::SparseRows& vectors, const float* q, float* k) noexcept {
  for (std::size_t j = 0; j < vectors.rows(); ++j) {
    const std::uint32_t* dims = vectors.row_indices(j);
    const float* values = vectors.row_values(j);
    const std::size_t n = vectors.row_nnz(j);
    // Adding +0 where q_d is not positive leaves the sum's bits as the
    // index's skip does, without a branch on the query's pattern.
    float a = 0.0f;
    for (std::size_t p = 0; p < n; ++p) {
      const float s = q[dims[p]];
      a += s > 0.0f ? std::min(s, values[p]) : 0.0f;
    }
    k[j] = a;
  }
}

void HikPostings::kernel_row(const float* q, float* k) const {
  std::fill(k, k + vectors_, 0.0f);
  for (std::size_t d = 0; d < columns_.rows(); ++d) {
    const float s = q[d];
    if (!(s > 0.0f)) continue;
    const std::uint32_t* rows = columns_.row_indices(d);
    const float* values = columns_.row_values(d);
    const std::size_t n = columns_.row_nnz(d);
    for (std::size_t p = 0; p < n; ++p) k[rows[p]] += std::min(s, values[p]);
  }
}

void HikPostings::kernel_block(const kernels::RowsRef& X, Eigen::Index begin, Eigen::Index end, float* k) const {
  const auto B = static_cast<int>(end - begin);
  if (B == 1) return kernel_row(X.row(begin).data(), k);
  // Vector-major accumulators, kBlock lanes each (the block's queries), so
  // that one posting updates every query with one vector operation.
  std::vector<float> acc(vectors_ * kBlock, 0.0f);
  float q[kBlock];
  for (std::size_t d = 0; d < columns_.rows(); ++d) {
    bool any = false;
    for (int b = 0; b < kBlock; ++b) {
      q[b] = b < B ? X(begin + b, static_cast<Eigen::Index>(d)) : 0.0f;
      q[b] = q[b] > 0.0f ? q[b] : 0.0f;
      any = any || q[b] > 0.0f;
    }
    if (!any) continue;
    const std::uint32_t* rows = columns_.row_indices(d);
    const float* values = columns_.row_values(d);
    const std::size_t n = columns_.row_nnz(d);
    for (std::size_t p = 0; p < n; ++p) {
      float* a = acc.data() + static_cast<std::size_t>(rows[p]) * kBlock;
      const float v = values[p];
      for (int b = 0; b < kBlock; ++b) a[b] += std::min(q[b], v);
    }
  }
  for (int b = 0; b < B; ++b) {
    float* row = k + static_cast<std::size_t>(b) * vectors_;
    for (std::size_t j = 0; j < vectors_; ++j) row[j] = acc[j * kBlock + static_cast<std::size_t>(b)];
  }
}

std::size_t HikPostings::memory_bytes() const noexcept {
  return columns_.row_start().size() * sizeof(std::size_t) + columns_.nnz() * (sizeof(std::uint32_t) + sizeof(float));
}

}  // namespace centrist::classifiers
