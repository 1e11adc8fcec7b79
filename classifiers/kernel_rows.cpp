#include "classifiers/kernel_rows.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace centrist::classifiers {

DenseKernelRows::DenseKernelRows(const kernels::RowMatrixXf& K)
    : data_(K.data()), n_(static_cast<std::size_t>(K.rows())), stride_(static_cast<std::size_t>(K.cols())) {
  if (K.rows() != K.cols()) {
    throw std::invalid_argument("DenseKernelRows: kernel matrix is " + std::to_string(K.rows()) + " x " +
                                std::to_string(K.cols()) + ", not square");
  }
}

CachedKernelRows::CachedKernelRows(std::size_t n, RowFunction compute, std::vector<float> diagonal,
                                   std::size_t budget_bytes)
    : n_(n), compute_(std::move(compute)), diagonal_(std::move(diagonal)) {
  if (!compute_) throw std::invalid_argument("CachedKernelRows: no row function");
  if (diagonal_.size() != n_) {
    throw std::invalid_argument("CachedKernelRows: " + std::to_string(diagonal_.size()) + " diagonal entries for n = " +
                                std::to_string(n_));
  }
  const std::size_t row_bytes = std::max<std::size_t>(1, n_ * sizeof(float));
  const std::size_t capacity = std::clamp<std::size_t>(budget_bytes / row_bytes, 2, std::max<std::size_t>(n_, 2));
  storage_.assign(capacity * n_, 0.0f);
  slot_of_row_.assign(n_, -1);
  slot_row_.assign(capacity, -1);
  slot_last_use_.assign(capacity, 0);
}

const float* CachedKernelRows::row(std::size_t i) {
  ++clock_;
  if (const std::int64_t s = slot_of_row_[i]; s >= 0) {
    slot_last_use_[static_cast<std::size_t>(s)] = clock_;
    return storage_.data() + static_cast<std::size_t>(s) * n_;
  }
  // A free slot, else the least recently used one (never the row handed out
  // by the previous call: its last use is clock_ - 1, the largest but one).
  std::size_t victim = 0;
  for (std::size_t s = 0; s < slot_row_.size(); ++s) {
    if (slot_row_[s] < 0) {
      victim = s;
      break;
    }
    if (slot_last_use_[s] < slot_last_use_[victim]) victim = s;
  }
  if (slot_row_[victim] >= 0) slot_of_row_[static_cast<std::size_t>(slot_row_[victim])] = -1;
  float* out = storage_.data() + victim * n_;
  compute_(i, out);
  ++computed_;
  slot_row_[victim] = static_cast<std::int64_t>(i);
  slot_of_row_[i] = static_cast<std::int64_t>(victim);
  slot_last_use_[victim] = clock_;
  return out;
}

}  // namespace centrist::classifiers
