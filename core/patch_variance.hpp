// The pixel variance of a patch, the quantity of every low-variance test
// (dense grids in core/dense_grid.cpp, codeword maps in codebook/): one
// formula, so that they leave out the same patches bit for bit.
#pragma once

namespace centrist::core {

/// Variance of `count` pixels from their exact integer sum and sum of
/// squares (in double), clamped at 0 against rounding.
inline float patch_variance(double sum, double sum_sq, double count) noexcept {
  const double mean = sum / count;
  const double v = sum_sq / count - mean * mean;
  return static_cast<float>(v > 0.0 ? v : 0.0);
}

}  // namespace centrist::core
