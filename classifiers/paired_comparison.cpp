#include "classifiers/paired_comparison.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "classifiers/metrics.hpp"

namespace centrist::classifiers {
namespace {

// Continued fraction of the regularised incomplete beta function (modified
// Lentz), converging fast for x < (a + 1) / (a + b + 2).
double beta_continued_fraction(double a, double b, double x) {
  constexpr double tiny = 1e-300;
  constexpr double eps = 1e-15;
  double c = 1.0;
  double d = 1.0 - (a + b) * x / (a + 1.0);
  if (std::abs(d) < tiny) d = tiny;
  d = 1.0 / d;
  double h = d;
  for (int m = 1; m <= 300; ++m) {
    const double m2 = 2.0 * m;
    double aa = m * (b - m) * x / ((a + m2 - 1.0) * (a + m2));
    d = 1.0 + aa * d;
    c = 1.0 + aa / c;
    d = 1.0 / (std::abs(d) < tiny ? tiny : d);
    c = std::abs(c) < tiny ? tiny : c;
    h *= d * c;
    aa = -(a + m) * (a + b + m) * x / ((a + m2) * (a + m2 + 1.0));
    d = 1.0 + aa * d;
    c = 1.0 + aa / c;
    d = 1.0 / (std::abs(d) < tiny ? tiny : d);
    c = std::abs(c) < tiny ? tiny : c;
    const double step = d * c;
    h *= step;
    if (std::abs(step - 1.0) < eps) break;
  }
  return h;
}

// I_x(a, b), the regularised incomplete beta function, for x in [0, 1].
double incomplete_beta(double a, double b, double x) {
  if (x <= 0.0) return 0.0;
  if (x >= 1.0) return 1.0;
  const double log_front = std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x);
  if (x < (a + 1.0) / (a + b + 2.0)) return std::exp(log_front) * beta_continued_fraction(a, b, x) / a;
  return 1.0 - std::exp(log_front) * beta_continued_fraction(b, a, 1.0 - x) / b;
}

}  // namespace

double student_t_two_sided_p(double t, int df) {
  if (df < 1) throw std::invalid_argument("student_t_two_sided_p: degrees of freedom must be >= 1, got " + std::to_string(df));
  if (std::isnan(t)) throw std::invalid_argument("student_t_two_sided_p: t is NaN");
  if (std::isinf(t)) return 0.0;
  const double v = static_cast<double>(df);
  return incomplete_beta(v / 2.0, 0.5, v / (v + t * t));
}

double sign_test_p(int wins, int losses) {
  if (wins < 0 || losses < 0) throw std::invalid_argument("sign_test_p: negative count");
  const int n = wins + losses;
  if (n == 0) return 1.0;
  const int k = wins < losses ? wins : losses;
  // P(X <= k) summed in log space so that large n does not overflow.
  double tail = 0.0;
  for (int i = 0; i <= k; ++i) {
    tail += std::exp(std::lgamma(n + 1.0) - std::lgamma(i + 1.0) - std::lgamma(n - i + 1.0) - n * std::log(2.0));
  }
  return std::min(1.0, 2.0 * tail);
}

PairedComparison paired_comparison(std::span<const double> a, std::span<const double> b) {
  if (a.size() != b.size()) {
    throw std::invalid_argument("paired_comparison: " + std::to_string(a.size()) + " values against " +
                                std::to_string(b.size()));
  }
  PairedComparison r;
  r.n = static_cast<int>(a.size());
  std::vector<double> differences;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!std::isfinite(a[i]) || !std::isfinite(b[i])) throw std::invalid_argument("paired_comparison: a value is not finite");
    const double d = a[i] - b[i];
    differences.push_back(d);
    r.wins += d > 0;
    r.losses += d < 0;
    r.ties += d == 0;
  }
  r.sign_p_value = sign_test_p(r.wins, r.losses);
  if (r.n == 0) return r;
  const MeanStd spread = mean_std(differences);
  r.mean_difference = spread.mean;
  if (r.n < 2) return r;
  r.stddev = spread.stddev;
  r.standard_error = r.stddev / std::sqrt(static_cast<double>(r.n));
  r.degrees_of_freedom = r.n - 1;
  // Identical differences leave a rounding residue; treat a spread far below
  // the mean as none.
  if (r.stddev <= 1e-12 * std::abs(r.mean_difference) || r.stddev == 0.0) {
    r.stddev = r.standard_error = 0.0;
    r.t = r.mean_difference == 0.0 ? 0.0 : std::copysign(std::numeric_limits<double>::infinity(), r.mean_difference);
  } else {
    r.t = r.mean_difference / r.standard_error;
  }
  r.t_p_value = r.mean_difference == 0.0 && r.stddev == 0.0 ? 1.0 : student_t_two_sided_p(r.t, r.degrees_of_freedom);
  return r;
}

}  // namespace centrist::classifiers
