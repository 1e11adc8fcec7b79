// Arg-min selection over score arrays, the last step of nearest-codeword
// search (codebook/) with its tie rule: the first index among equal
// minima, on every instruction-set level (minimum and equality are exact,
// so the order of the comparisons does not matter).
//
//   int j = argmin(score, k);                          // first index of the smallest
//   int j = nearest_scaled(dots, norms, rounded, 2.0, k, &s);   // argmin norms - 2 dots
#pragma once

#include <cstdint>

namespace centrist::kernels {

/// Smallest of v[0..n), n >= 1.
double min_value(const double* v, int n) noexcept;

/// Index of the first of v[0..n) equal to m (n if none).
inline int first_equal(const double* v, int n, double m) noexcept {
  int j = 0;
  while (j < n && !(v[j] == m)) ++j;
  return j;
}

/// Index of the smallest of score[0..n) (the first on ties), n >= 1.
inline int argmin(const double* score, int n) noexcept { return first_equal(score, n, min_value(score, n)); }

/// The first m < n minimising norms[m] - scale * dots[m], computed in
/// double (exact when the dots are integers below 2^24, scale a power of
/// two and the norms integers below 2^52); its score in *best. Dots and
/// norms must be >= 0 and rounded[m] = float(norms[m]): the scores are
/// screened in float and only those that can be the minimum are scored in
/// double.
int nearest_scaled(const float* dots, const double* norms, const float* rounded, double scale, int n,
                   double* best) noexcept;

/// Running sums with their minimum (codeword maps): d[m] += sum_t plus[t][m]
/// - sum_t minus[t][m] for m < mpad (a multiple of 16), modulo 2^32; returns
/// the smallest d[m] read as int32.
std::int32_t add_rows_min(std::uint32_t* d, const std::uint32_t* const* plus, int n_plus,
                          const std::uint32_t* const* minus, int n_minus, int mpad) noexcept;

/// How many of d[0..mpad) are <= limit; *first = the first index holding `best`.
int count_at_most(const std::int32_t* d, int mpad, std::int32_t best, std::int32_t limit, int* first) noexcept;

}  // namespace centrist::kernels
