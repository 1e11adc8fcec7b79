// Paired comparison of two methods measured on the same splits (SPEC 5's
// random splits): the per-split differences, their mean and sample standard
// deviation, Student's paired t test and the exact two-sided sign test.
// Splits share most of their training images, so two methods' accuracies
// move together from split to split; the paired differences cancel that
// shared part, which the two stds over splits cannot.
//
//   PairedComparison d = paired_comparison(default_accuracies, paper_accuracies);
//   if (!d.significant()) ... "within the noise"
//
// Cost O(n) plus a continued fraction for the t distribution (~100 terms at most).
#pragma once

#include <span>

namespace centrist::classifiers {

struct PairedComparison {
  int n = 0;                     ///< pairs
  double mean_difference = 0.0;  ///< mean of a[i] - b[i]
  double stddev = 0.0;           ///< sample std (n - 1) of the differences; 0 for n < 2
  double standard_error = 0.0;   ///< stddev / sqrt(n)
  /// mean_difference / standard_error; +-infinity when every difference is
  /// the same non-zero value, 0 when all are 0; 0 for n < 2.
  double t = 0.0;
  int degrees_of_freedom = 0;    ///< n - 1
  double t_p_value = 1.0;        ///< two-sided, Student's t with n - 1 degrees of freedom; 1 for n < 2
  int wins = 0, losses = 0, ties = 0;  ///< a[i] > b[i], a[i] < b[i], equal
  double sign_p_value = 1.0;     ///< exact two-sided binomial sign test on wins vs losses (ties left out)
  /// t_p_value < alpha (the paired t test at level alpha, 0.05 by default).
  bool significant(double alpha = 0.05) const { return n >= 2 && t_p_value < alpha; }
};

/// The comparison of a against b, pair by pair.
/// @throws std::invalid_argument when the sizes differ or a value is not finite.
PairedComparison paired_comparison(std::span<const double> a, std::span<const double> b);

/// Two-sided p-value of Student's t statistic with `df` degrees of freedom:
/// P(|T| >= |t|) = I_{df / (df + t^2)}(df / 2, 1 / 2).
/// @throws std::invalid_argument for df < 1 or a NaN t.
double student_t_two_sided_p(double t, int df);

/// Exact two-sided sign test: min(1, 2 P(X <= min(wins, losses))) for X ~ Binomial(wins + losses, 1/2); 1 when both are 0.
/// @throws std::invalid_argument for a negative count.
double sign_test_p(int wins, int losses);

}  // namespace centrist::classifiers
