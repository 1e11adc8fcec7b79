#include "classifiers/probability.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

#include "core/random.hpp"

namespace centrist::classifiers {
namespace {

// t fApB + log(1 + exp(-fApB)) for fApB >= 0, else (t - 1) fApB + log(1 + exp(fApB)):
// the cross-entropy term of one sample, exp() of a non-positive argument only
// (log(1 + x) rather than log1p, as LIBSVM).
double cross_entropy(double t, double fApB) noexcept {
  return fApB >= 0.0 ? t * fApB + std::log(1.0 + std::exp(-fApB)) : (t - 1.0) * fApB + std::log(1.0 + std::exp(fApB));
}

}  // namespace

Sigmoid sigmoid_train(const std::vector<double>& f, const std::vector<int>& labels) {
  if (f.size() != labels.size()) {
    throw std::invalid_argument("sigmoid_train: " + std::to_string(f.size()) + " decision values and " +
                                std::to_string(labels.size()) + " labels");
  }
  if (f.empty()) throw std::invalid_argument("sigmoid_train: no decision value");
  for (double v : f) {
    if (!std::isfinite(v)) throw std::invalid_argument("sigmoid_train: a decision value is not finite");
  }
  const std::size_t n = f.size();
  double prior1 = 0.0;
  for (int l : labels) prior1 += l > 0 ? 1.0 : 0.0;
  const double prior0 = static_cast<double>(n) - prior1;

  constexpr int max_iterations = 100;
  constexpr double min_step = 1e-10;
  constexpr double sigma = 1e-12;  // H + sigma I: strictly positive definite
  constexpr double eps = 1e-5;
  const double hi_target = (prior1 + 1.0) / (prior1 + 2.0);
  const double lo_target = 1.0 / (prior0 + 2.0);
  std::vector<double> t(n);
  for (std::size_t i = 0; i < n; ++i) t[i] = labels[i] > 0 ? hi_target : lo_target;

  double A = 0.0;
  double B = std::log((prior0 + 1.0) / (prior1 + 1.0));
  const auto objective = [&](double a, double b) {
    double v = 0.0;
    for (std::size_t i = 0; i < n; ++i) v += cross_entropy(t[i], f[i] * a + b);
    return v;
  };
  double fval = objective(A, B);
  for (int iter = 0; iter < max_iterations; ++iter) {
    double h11 = sigma, h22 = sigma, h21 = 0.0, g1 = 0.0, g2 = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const double fApB = f[i] * A + B;
      double p, q;  // p = 1 / (1 + exp(fApB)), q = 1 - p
      if (fApB >= 0.0) {
        const double e = std::exp(-fApB);
        p = e / (1.0 + e);
        q = 1.0 / (1.0 + e);
      } else {
        const double e = std::exp(fApB);
        p = 1.0 / (1.0 + e);
        q = e / (1.0 + e);
      }
      const double d2 = p * q;
      h11 += f[i] * f[i] * d2;
      h22 += d2;
      h21 += f[i] * d2;
      const double d1 = t[i] - p;
      g1 += f[i] * d1;
      g2 += d1;
    }
    if (std::fabs(g1) < eps && std::fabs(g2) < eps) break;

    // Newton direction -H^-1 g, then backtracking until sufficient decrease.
    const double det = h11 * h22 - h21 * h21;
    const double dA = -(h22 * g1 - h21 * g2) / det;
    const double dB = -(-h21 * g1 + h11 * g2) / det;
    const double gd = g1 * dA + g2 * dB;
    double step = 1.0;
    while (step >= min_step) {
      const double newA = A + step * dA;
      const double newB = B + step * dB;
      const double newf = objective(newA, newB);
      if (newf < fval + 0.0001 * step * gd) {
        A = newA;
        B = newB;
        fval = newf;
        break;
      }
      step /= 2.0;
    }
    if (step < min_step) break;  // line search failed: keep the last point (as LIBSVM)
  }
  return Sigmoid{A, B};
}

double sigmoid_predict(double decision_value, const Sigmoid& s) noexcept {
  const double fApB = decision_value * s.A + s.B;
  if (fApB >= 0.0) {
    const double e = std::exp(-fApB);
    return e / (1.0 + e);
  }
  return 1.0 / (1.0 + std::exp(fApB));
}

std::vector<double> couple_pairwise(const kernels::RowMatrixXd& R) {
  if (R.rows() != R.cols() || R.rows() == 0) throw std::invalid_argument("couple_pairwise: R must be square and non-empty");
  const auto k = static_cast<std::size_t>(R.rows());
  const auto r = [&R](std::size_t i, std::size_t j) { return R(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)); };
  for (std::size_t i = 0; i < k; ++i)
    for (std::size_t j = 0; j < k; ++j)
      if (i != j && !(r(i, j) > 0.0 && r(i, j) < 1.0)) {
        throw std::invalid_argument("couple_pairwise: r(" + std::to_string(i) + ", " + std::to_string(j) + ") = " +
                                    std::to_string(r(i, j)) + " is not in (0, 1)");
      }
  std::vector<double> p(k, 1.0 / static_cast<double>(k));
  if (k == 1) return p;

  // Q as LIBSVM builds it (row t: Q_tt = sum_j r_jt^2, Q_tj = -r_jt r_tj).
  std::vector<double> Q(k * k, 0.0);
  for (std::size_t t = 0; t < k; ++t) {
    for (std::size_t j = 0; j < t; ++j) {
      Q[t * k + t] += r(j, t) * r(j, t);
      Q[t * k + j] = Q[j * k + t];
    }
    for (std::size_t j = t + 1; j < k; ++j) {
      Q[t * k + t] += r(j, t) * r(j, t);
      Q[t * k + j] = -r(j, t) * r(t, j);
    }
  }
  const int max_iterations = std::max(100, static_cast<int>(k));
  const double eps = 0.005 / static_cast<double>(k);
  std::vector<double> Qp(k);
  for (int iter = 0; iter < max_iterations; ++iter) {
    // Recomputed every sweep for accuracy, as LIBSVM.
    double pQp = 0.0;
    for (std::size_t t = 0; t < k; ++t) {
      Qp[t] = 0.0;
      for (std::size_t j = 0; j < k; ++j) Qp[t] += Q[t * k + j] * p[j];
      pQp += p[t] * Qp[t];
    }
    double max_error = 0.0;
    for (std::size_t t = 0; t < k; ++t) max_error = std::max(max_error, std::fabs(Qp[t] - pQp));
    if (max_error < eps) break;
    for (std::size_t t = 0; t < k; ++t) {
      const double diff = (-Qp[t] + pQp) / Q[t * k + t];
      p[t] += diff;
      pQp = (pQp + diff * (diff * Q[t * k + t] + 2.0 * Qp[t])) / (1.0 + diff) / (1.0 + diff);
      for (std::size_t j = 0; j < k; ++j) {
        Qp[j] = (Qp[j] + diff * Q[t * k + j]) / (1.0 + diff);
        p[j] /= (1.0 + diff);
      }
    }
  }
  // The sweeps keep sum p = 1 up to rounding; make it exact to rounding once more.
  const double sum = std::accumulate(p.begin(), p.end(), 0.0);
  for (double& v : p) v /= sum;
  return p;
}

std::vector<int> probability_folds(std::size_t n, int folds, std::uint64_t seed) {
  if (folds < 2) throw std::invalid_argument("probability_folds: folds must be >= 2, got " + std::to_string(folds));
  std::vector<std::size_t> perm(n);
  std::iota(perm.begin(), perm.end(), std::size_t{0});
  core::Rng rng(seed);
  rng.shuffle(perm);
  std::vector<int> fold(n, 0);
  const auto k = static_cast<std::size_t>(folds);
  for (std::size_t f = 0; f < k; ++f) {
    const std::size_t begin = f * n / k;
    const std::size_t end = (f + 1) * n / k;
    for (std::size_t i = begin; i < end; ++i) fold[perm[i]] = static_cast<int>(f);
  }
  return fold;
}

}  // namespace centrist::classifiers
