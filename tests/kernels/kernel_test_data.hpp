// Random test data for the kernel tests: dense histograms, sparse
// non-negative integer counts, real-valued rows with negatives.
#pragma once

#include <cstdint>

#include "core/random.hpp"
#include "kernels/matrix.hpp"

namespace centrist::kernels::test {

/// n x d, each entry 0 with probability 1 - density, else uniform in [0, 1) (or
/// an integer in 1..max_count when max_count > 0), negative with probability
/// `negative` (the value times -1).
inline RowMatrixXf random_rows(int n, int d, double density, std::uint64_t seed, int max_count = 0,
                               double negative = 0.0) {
  core::Rng rng(seed);
  RowMatrixXf X = RowMatrixXf::Zero(n, d);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < d; ++j) {
      if (rng.uniform() >= density) continue;
      float v = max_count > 0 ? static_cast<float>(1 + rng.below(static_cast<std::uint64_t>(max_count)))
                              : static_cast<float>(rng.uniform());
      if (v == 0.0f) v = 0.5f;
      if (rng.uniform() < negative) v = -v;
      X(i, j) = v;
    }
  }
  return X;
}

}  // namespace centrist::kernels::test
