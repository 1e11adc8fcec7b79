// Small data sets for the classifier tests (fast in Debug and under ASan).
#pragma once

#include "support/synthetic_data.hpp"

namespace centrist::classifiers {
// The classifier tests name the synthetic data sets unqualified.
using testing::SyntheticData;
using testing::SyntheticBowParams;
using testing::synthetic_bow;
using testing::synthetic_blobs;
using testing::split_per_class;
}  // namespace centrist::classifiers

namespace centrist::classifiers::test {

/// Bag-of-words pyramids: 5 classes, 40 images each (20 train + 20 test),
/// 24 words x 31 blocks = 744 dimensions, integer counts.
inline SyntheticBowParams small_bow_params(std::uint64_t seed = 3) {
  SyntheticBowParams p;
  p.num_classes = 5;
  p.per_class = 40;
  p.words = 24;
  p.grid = 8;
  p.topic_words = 4;
  p.seed = seed;
  return p;
}

inline void small_bow(SyntheticData& train, SyntheticData& test, std::uint64_t seed = 3) {
  const SyntheticBowParams p = small_bow_params(seed);
  split_per_class(synthetic_bow(p), p.num_classes, 20, train, test);
}

/// L1-normalised copy (real-valued histograms).
inline kernels::RowMatrixXf l1_normalised(const kernels::RowMatrixXf& X) {
  kernels::RowMatrixXf Y = X;
  for (Eigen::Index i = 0; i < Y.rows(); ++i) {
    const float s = Y.row(i).sum();
    if (s > 0) Y.row(i) /= s;
  }
  return Y;
}

/// Gaussian blobs: 4 classes, 30 per class (15 train + 15 test), 12 dimensions.
inline void small_blobs(SyntheticData& train, SyntheticData& test, double separation = 1.5, std::uint64_t seed = 5) {
  split_per_class(synthetic_blobs(4, 30, 12, separation, seed), 4, 15, train, test);
}

}  // namespace centrist::classifiers::test
