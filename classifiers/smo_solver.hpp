// Binary C-SVM dual solver: sequential minimal optimisation with the
// second-order working-set selection of Fan, Chen & Lin ("Working set
// selection using second order information for training support vector
// machines", JMLR 2005) and LIBSVM's shrinking heuristic (Chang & Lin,
// "LIBSVM: a library for support vector machines", 2011, section 4.1).
//
//   min_a  1/2 a^T Q a - e^T a   s.t.  0 <= a_i <= C_i,  y^T a = 0,
//   Q_ij = y_i y_j K(x_i, x_j);  decision f(x) = sum_i a_i y_i K(x_i, x) + bias.
//
//   DenseKernelRows rows(K);                      // kernel_rows.hpp
//   SmoResult r = solve_smo(rows, y, C, SmoParams{});
//   // r.alpha, r.bias, r.converged, r.max_violation <= tolerance
//
// Stopping: the maximal violating pair's gap m(a) - M(a) < tolerance (the
// KKT conditions within tolerance), as LIBSVM's -e. Per-sample C_i carry the
// class weights. The result is a deterministic function of the inputs.
// Cost: O(n) per iteration (two kernel rows, gradient update over the active
// set; shrinking makes it O(active)); iterations typically O(n) to O(n^2).
// Memory: O(n) doubles besides the kernel rows.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "classifiers/kernel_rows.hpp"

namespace centrist::classifiers {

struct SmoParams {
  double tolerance = 1e-3;                   ///< LIBSVM's default stopping tolerance (-e 0.001)
  std::int64_t max_iterations = 10'000'000;  ///< LIBSVM's iteration limit (max(10^7, 100 n))
  bool shrinking = true;                     ///< LIBSVM's default (-h 1)

  /// @throws std::invalid_argument for tolerance <= 0 or max_iterations < 1.
  void validate() const;
  bool operator==(const SmoParams&) const = default;
};

/// What a solve did, kept in trained models for reporting.
struct SmoStats {
  std::int64_t iterations = 0;
  bool converged = false;       ///< false: stopped at max_iterations
  double objective = 0;         ///< dual objective 1/2 a^T Q a - e^T a
  double max_violation = 0;     ///< m(a) - M(a) at the end (< tolerance when converged)
  std::int64_t support_vectors = 0;          ///< a_i > 0
  std::int64_t bounded_support_vectors = 0;  ///< a_i = C_i
};

struct SmoResult {
  std::vector<double> alpha;  ///< 0 <= alpha_i <= C_i
  double bias = 0;            ///< -rho in LIBSVM's notation
  SmoStats stats;
};

/// Solves the problem above. `y` holds +1 / -1, `C` the per-sample bounds.
/// `poll` (may be empty) is called every 1000 iterations; an exception it
/// throws (e.g. centrist::Cancelled) propagates.
/// @throws std::invalid_argument when sizes differ, a label is not +-1, both
///         labels are not present, or a C_i is not finite and > 0.
SmoResult solve_smo(KernelRows& K, const std::vector<std::int8_t>& y, const std::vector<double>& C,
                    const SmoParams& params, const std::function<void()>& poll = {});

}  // namespace centrist::classifiers
