// The distance formulas of the two codebook kernels, written once for
// k-means (kmeans_spaces.cpp), assignment (assign_engine.cpp) and the tests,
// so that they compare the same numbers. Internal to the codebook library.
#pragma once

#include "kernels/hik_tables.hpp"

namespace centrist::codebook::detail {

using kernels::hik_distance2;

/// Euclidean squared distance in units of 4^-F, exact for exact integers
/// below 2^53: xx4 = 4^F ||x||^2, dot = x.q, qq = ||q||^2, two_f = 2^(F+1)
/// (q = 2^F c: the centre on its grid).
inline double euclid_distance2_scaled(double xx4, double dot, double qq, double two_f) {
  return xx4 - dot * two_f + qq;
}

}  // namespace centrist::codebook::detail
