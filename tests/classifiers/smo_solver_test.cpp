#include "classifiers/smo_solver.hpp"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

#include "classifier_test_data.hpp"
#include "kernels/kernel_matrix.hpp"

namespace centrist::classifiers {
namespace {

struct Problem {
  kernels::RowMatrixXf K;
  std::vector<std::int8_t> y;
  std::vector<double> C;
};

// Binary problem from blobs: classes 0, 1 against 2, 3, under `kernel`.
Problem blob_problem(const kernels::KernelParams& kernel, double C, double separation = 1.0) {
  SyntheticData train, test;
  test::small_blobs(train, test, separation);
  Problem p;
  p.K = kernels::gram_matrix(kernel, train.X);
  for (int l : train.labels) {
    p.y.push_back(l < 2 ? 1 : -1);
    p.C.push_back(l == 0 ? 2.0 * C : C);  // a class weight on one class
  }
  return p;
}

// Checks the KKT conditions of the dual from scratch (double precision).
void expect_kkt(const Problem& p, const SmoResult& r, double tolerance) {
  const std::size_t n = p.y.size();
  double yta = 0;
  double m = -INFINITY, M = INFINITY;  // max over I_up, min over I_low of -y G
  for (std::size_t i = 0; i < n; ++i) {
    ASSERT_GE(r.alpha[i], 0.0);
    ASSERT_LE(r.alpha[i], p.C[i]);
    yta += p.y[i] * r.alpha[i];
    double G = -1.0;
    for (std::size_t j = 0; j < n; ++j) {
      G += p.y[i] * p.y[j] * static_cast<double>(p.K(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j))) * r.alpha[j];
    }
    const double v = -p.y[i] * G;
    const bool at_upper = r.alpha[i] >= p.C[i];
    const bool at_lower = r.alpha[i] <= 0.0;
    if (p.y[i] == 1 ? !at_upper : !at_lower) m = std::max(m, v);
    if (p.y[i] == 1 ? !at_lower : !at_upper) M = std::min(M, v);
  }
  EXPECT_NEAR(yta, 0.0, 1e-9);
  EXPECT_LT(m - M, tolerance + 1e-9) << "KKT violation";
  EXPECT_NEAR(r.stats.max_violation, m - M, 1e-6);
  // The bias (-rho) lies between the bounds: b in [M, m] up to the tolerance
  // (for a free multiplier, -y_i G_i = b exactly).
  EXPECT_GE(r.bias, M - tolerance);
  EXPECT_LE(r.bias, m + tolerance);
}

TEST(SmoSolver, ReachesTheKktConditionsWithinTolerance) {
  for (const kernels::KernelParams& kernel :
       {kernels::KernelParams{kernels::KernelKind::rbf, 0.05}, kernels::KernelParams{kernels::KernelKind::linear}}) {
    for (double C : {0.1, 10.0}) {
      const Problem p = blob_problem(kernel, C);
      for (bool shrinking : {true, false}) {
        for (double tol : {1e-3, 1e-6}) {
          SmoParams params;
          params.tolerance = tol;
          params.shrinking = shrinking;
          DenseKernelRows rows(p.K);
          const SmoResult r = solve_smo(rows, p.y, p.C, params);
          EXPECT_TRUE(r.stats.converged);
          expect_kkt(p, r, tol);
        }
      }
    }
  }
}

TEST(SmoSolver, SolvesTheTwoPointProblemExactly) {
  // x = +1 (y = +1) and x = -1 (y = -1), linear kernel: w = 1, b = 0,
  // alpha = 1/2 each (margin 1 at both points), when C >= 1/2.
  kernels::RowMatrixXf K(2, 2);
  K << 1, -1, -1, 1;
  DenseKernelRows rows(K);
  SmoParams params;
  params.tolerance = 1e-9;
  const SmoResult r = solve_smo(rows, {1, -1}, {10.0, 10.0}, params);
  EXPECT_NEAR(r.alpha[0], 0.5, 1e-9);
  EXPECT_NEAR(r.alpha[1], 0.5, 1e-9);
  EXPECT_NEAR(r.bias, 0.0, 1e-9);
  EXPECT_NEAR(r.stats.objective, -0.5, 1e-9);  // 1/2 a'Qa - e'a = 1/2 - 1
  // With C = 0.25 both multipliers sit at the bound.
  const SmoResult b = solve_smo(rows, {1, -1}, {0.25, 0.25}, params);
  EXPECT_EQ(b.alpha[0], 0.25);
  EXPECT_EQ(b.alpha[1], 0.25);
  EXPECT_EQ(b.stats.bounded_support_vectors, 2);
}

TEST(SmoSolver, SeparatesALinearlySeparableProblem) {
  // Points on both sides of the line x0 + 2 x1 = 1, with a gap.
  const int n = 60;
  kernels::RowMatrixXf X(n, 2);
  std::vector<std::int8_t> y(n);
  for (int i = 0; i < n; ++i) {
    const double t = i * 0.37;
    const double s = (i % 2 == 0) ? 1.0 : -1.0;
    X(i, 0) = static_cast<float>(std::cos(t) * 2.0);
    X(i, 1) = static_cast<float>((1.0 - X(i, 0)) / 2.0 + s * (0.3 + 0.1 * std::sin(3 * t)));
    y[static_cast<std::size_t>(i)] = static_cast<std::int8_t>(s);
  }
  const kernels::RowMatrixXf K = kernels::gram_matrix({kernels::KernelKind::linear}, X);
  DenseKernelRows rows(K);
  const SmoResult r = solve_smo(rows, y, std::vector<double>(n, 1e4), SmoParams{});
  ASSERT_TRUE(r.stats.converged);
  for (int i = 0; i < n; ++i) {
    double f = r.bias;
    for (int j = 0; j < n; ++j) f += r.alpha[static_cast<std::size_t>(j)] * y[static_cast<std::size_t>(j)] * K(j, i);
    EXPECT_GT(y[static_cast<std::size_t>(i)] * f, 1.0 - 2e-3) << "sample " << i << " inside the margin";
  }
  EXPECT_EQ(r.stats.bounded_support_vectors, 0) << "hard margin: no multiplier at C";
}

TEST(SmoSolver, CachedRowsGiveTheSameSolutionAsDenseRows) {
  const Problem p = blob_problem({kernels::KernelKind::rbf, 0.05}, 1.0);
  DenseKernelRows dense(p.K);
  const SmoResult a = solve_smo(dense, p.y, p.C, SmoParams{});
  std::vector<float> diag(p.y.size());
  for (std::size_t i = 0; i < diag.size(); ++i) diag[i] = p.K(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(i));
  CachedKernelRows cached(
      p.y.size(),
      [&](std::size_t i, float* out) {
        for (std::size_t j = 0; j < p.y.size(); ++j) out[j] = p.K(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j));
      },
      diag, 0 /* the minimum: two rows */);
  EXPECT_EQ(cached.capacity_rows(), 2u);
  const SmoResult b = solve_smo(cached, p.y, p.C, SmoParams{});
  EXPECT_EQ(a.alpha, b.alpha);
  EXPECT_EQ(a.bias, b.bias);
  EXPECT_GT(cached.rows_computed(), 2u);
}

TEST(SmoSolver, StopsAtTheIterationLimitAndRejectsBadInput) {
  const Problem p = blob_problem({kernels::KernelKind::rbf, 0.05}, 10.0, 0.5);
  DenseKernelRows rows(p.K);
  SmoParams few;
  few.max_iterations = 3;
  const SmoResult r = solve_smo(rows, p.y, p.C, few);
  EXPECT_FALSE(r.stats.converged);
  EXPECT_EQ(r.stats.iterations, 3);
  std::vector<std::int8_t> one_class(p.y.size(), 1);
  EXPECT_THROW(solve_smo(rows, one_class, p.C, SmoParams{}), std::invalid_argument);
  std::vector<std::int8_t> bad = p.y;
  bad[0] = 0;
  EXPECT_THROW(solve_smo(rows, bad, p.C, SmoParams{}), std::invalid_argument);
  std::vector<double> badC = p.C;
  badC[3] = 0.0;
  EXPECT_THROW(solve_smo(rows, p.y, badC, SmoParams{}), std::invalid_argument);
  EXPECT_THROW(solve_smo(rows, {1, -1}, {1.0, 1.0}, SmoParams{}), std::invalid_argument);
  SmoParams neg;
  neg.tolerance = -1;
  EXPECT_THROW(neg.validate(), std::invalid_argument);
}

TEST(SmoSolver, PollIsCalledAndItsExceptionPropagates) {
  const Problem p = blob_problem({kernels::KernelKind::rbf, 0.05}, 10.0, 0.3);
  DenseKernelRows rows(p.K);
  SmoParams params;
  params.tolerance = 1e-8;
  int calls = 0;
  EXPECT_THROW(solve_smo(rows, p.y, p.C, params,
                         [&] {
                           if (++calls == 1) throw std::runtime_error("stop");
                         }),
               std::runtime_error);
  EXPECT_EQ(calls, 1);
}

}  // namespace
}  // namespace centrist::classifiers
