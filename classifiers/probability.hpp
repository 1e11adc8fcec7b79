// Probability output of a one-vs-one SVM, as LIBSVM's `-b 1` (Chang & Lin,
// "LIBSVM: a library for support vector machines", 2011, section 8):
//
// 1. Each pairwise decision value f becomes a probability
//    r = P(first class | f) = 1 / (1 + exp(A f + B)) by Platt's sigmoid
//    (Platt, "Probabilistic outputs for support vector machines", 1999),
//    fitted as Lin, Lin & Weng refine it ("A note on Platt's probabilistic
//    outputs for support vector machines", Machine Learning 68, 2007): the
//    regularised targets (N+ + 1) / (N+ + 2) and 1 / (N- + 2), Newton's
//    method with backtracking line search on the cross-entropy, every
//    exp() evaluated on a non-positive argument (no overflow, no
//    cancellation). LIBSVM fits it on decision values from an internal
//    5-fold cross-validation (kernel_svm.hpp, multiclass.hpp).
// 2. The k (k - 1) / 2 pairwise r_ij give the class probabilities p by
//    pairwise coupling, Wu, Lin & Weng ("Probability estimates for
//    multi-class classification by pairwise coupling", JMLR 5, 2004),
//    method 2: min_p 1/2 p^T Q p subject to sum p = 1, with
//    Q_tt = sum_{j != t} r_jt^2, Q_tj = -r_jt r_tj, solved by LIBSVM's
//    fixed-point iteration (at most max(100, k) sweeps, stop when
//    max_t |(Qp)_t - p^T Q p| < 0.005 / k).
//
// Why: Wu & Rehg's RBF setting, (C, gamma) = (8, 2^-7), is "recommended for
// RBF kernels with probability output", so the class of highest coupled
// probability is predicted instead of the one with most votes (what it
// changes on 15-scene: docs/pact-accuracy.md).
//
//   Sigmoid s = sigmoid_train(decision_values, labels);   // labels +1 / -1
//   double r = sigmoid_predict(f, s);                     // P(+1 | f)
//   RowMatrixXd R(k, k); ...                              // R(i, j) = r_ij, R(j, i) = 1 - r_ij
//   std::vector<double> p = couple_pairwise(R);           // sums to 1
//
// Cost: sigmoid_train O(n) per Newton iteration (at most 100, each with at
// most 34 line-search evaluations); couple_pairwise O(k^2) per sweep plus
// O(k^2) setup, k doubles of output. Memory: O(n) for the targets, O(k^2)
// for Q.
#pragma once

#include <cstdint>
#include <vector>

#include "kernels/matrix.hpp"

namespace centrist::classifiers {

/// Platt's sigmoid P(+1 | f) = 1 / (1 + exp(A f + B)).
struct Sigmoid {
  double A = 0.0;
  double B = 0.0;
  bool operator==(const Sigmoid&) const = default;
};

/// LIBSVM's clipping of pairwise probabilities into [min, 1 - min] before coupling.
inline constexpr double kMinPairwiseProbability = 1e-7;

/// Fits (A, B) to decision values with labels +1 / -1 (any value > 0 counts
/// as +1), as LIBSVM's sigmoid_train: start A = 0,
/// B = log((N- + 1) / (N+ + 1)); at most 100 Newton steps (Hessian + 1e-12 I),
/// stop when both gradient components are below 1e-5 or the line search
/// finds no step >= 1e-10.
/// @throws std::invalid_argument when the sizes differ, the input is empty
///         or a decision value is not finite.
Sigmoid sigmoid_train(const std::vector<double>& decision_values, const std::vector<int>& labels);

/// 1 / (1 + exp(A f + B)), computed without overflow or cancellation.
double sigmoid_predict(double decision_value, const Sigmoid& sigmoid) noexcept;

/// Class probabilities from the k x k pairwise matrix R (R(i, j) = r_ij ~
/// P(i | i or j), R(j, i) = 1 - r_ij; the diagonal is ignored), by Wu, Lin &
/// Weng's method 2 as LIBSVM's multiclass_probability. k = 1 gives {1}; for
/// consistent r_ij = p_i / (p_i + p_j) it recovers p (to the tolerance).
/// The result sums to 1 (renormalised after the last sweep).
/// @throws std::invalid_argument for a non-square or empty R or a value
///         outside (0, 1) off the diagonal.
std::vector<double> couple_pairwise(const kernels::RowMatrixXd& R);

/// The folds of LIBSVM's svm_binary_svc_probability: a permutation of 0..n-1
/// from core::Rng(seed) (Fisher-Yates), fold f holding the positions
/// [f n / folds, (f + 1) n / folds) of the permutation. Returns the fold of
/// each sample. @throws std::invalid_argument for folds < 2.
std::vector<int> probability_folds(std::size_t n, int folds, std::uint64_t seed);

}  // namespace centrist::classifiers
