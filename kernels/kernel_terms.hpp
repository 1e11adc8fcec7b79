// The per-dimension terms of the additive kernels (kernel_functions.hpp),
// written once for the dense loops (kernels/isa/pair_kernels.cpp) and the
// sparse ones (sparse_kernels.cpp), so that both give the same bits.
// Internal to kernels/.
#pragma once

namespace centrist::kernels::terms {
// In a per-level source the terms take that level's namespace (core/simd.hpp).
#ifdef CENTRIST_ISA_NAME
inline namespace CENTRIST_ISA_NAME {
#endif

/// HIK: min(x, y).
struct MinTerm {
  float operator()(float x, float y) const noexcept { return y < x ? y : x; }
};
/// Linear: x y.
struct ProductTerm {
  float operator()(float x, float y) const noexcept { return x * y; }
};
/// (x - y)^2, for the RBF kernel.
struct SquaredDifferenceTerm {
  float operator()(float x, float y) const noexcept {
    const float t = x - y;
    return t * t;
  }
};
/// |x - y| (the L1 distance of 1-NN's manhattan metric); fabs clears the
/// sign bit, so the loop stays branch-free.
struct AbsoluteDifferenceTerm {
  float operator()(float x, float y) const noexcept { return __builtin_fabsf(x - y); }
};
/// Additive chi-square: 2 x y / (x + y), 0 when x + y <= 0. The division
/// runs on a safe denominator and the result is selected, so that loops
/// stay branch-free (vectorisable under the default -ftrapping-math).
struct Chi2Term {
  float operator()(float x, float y) const noexcept {
    const float s = x + y;
    const float q = (2.0f * x * y) / (s > 0.0f ? s : 1.0f);
    return s > 0.0f ? q : 0.0f;
  }
};

#ifdef CENTRIST_ISA_NAME
}  // namespace CENTRIST_ISA_NAME
#endif
}  // namespace centrist::kernels::terms
