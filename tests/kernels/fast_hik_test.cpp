#include "kernels/fast_hik.hpp"

#include <cmath>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "core/random.hpp"
#include "kernel_test_data.hpp"
#include "kernels/hik_table.hpp"

namespace centrist::kernels {
namespace {

RowMatrixXd random_coefficients(int n, int m, std::uint64_t seed) {
  core::Rng rng(seed);
  RowMatrixXd A(n, m);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) A(i, j) = rng.uniform() * 2.0 - 1.0;
  return A;
}

// f_m(q) = sum_j A(j, m) sum_d min(x_jd, q_d), in double; also the scale
// sum_j |A(j, m)| |k(x_j, q)| against which rounding is judged.
void naive(const RowMatrixXf& X, const RowMatrixXd& A, const float* q, std::vector<double>& f,
           std::vector<double>& scale) {
  f.assign(static_cast<std::size_t>(A.cols()), 0.0);
  scale.assign(f.size(), 0.0);
  for (int j = 0; j < X.rows(); ++j) {
    double k = 0;
    for (int d = 0; d < X.cols(); ++d) k += std::min<double>(X(j, d), q[d]);
    for (int m = 0; m < A.cols(); ++m) {
      f[static_cast<std::size_t>(m)] += A(j, m) * k;
      scale[static_cast<std::size_t>(m)] += std::abs(A(j, m) * k);
    }
  }
}

// Queries: rows of X itself (values equal to the break points), fresh
// rows, a zero query, and values beyond the range on both sides.
RowMatrixXf queries_for(const RowMatrixXf& X, std::uint64_t seed, int max_count, double negative) {
  RowMatrixXf Q(12, X.cols());
  Q.topRows(4) = X.topRows(4);
  Q.middleRows(4, 6) = test::random_rows(6, static_cast<int>(X.cols()), 0.3, seed, max_count, negative);
  Q.row(10).setZero();
  Q.row(11) = X.row(0) * 3.0f;
  Q(11, 0) = -50.0f;
  return Q;
}

struct Case {
  const char* name;
  double density;
  int max_count;
  double negative;
};

TEST(HikSumEvaluator, EqualsTheNaiveSumToFloatPrecision) {
  for (const Case c : {Case{"counts", 0.1, 8, 0.0}, Case{"real", 0.3, 0, 0.0}, Case{"negative", 0.3, 0, 0.25},
                       Case{"dense", 1.0, 0, 0.0}}) {
    const RowMatrixXf X = test::random_rows(80, 150, c.density, 21, c.max_count, c.negative);
    const RowMatrixXd A = random_coefficients(80, 5, 22);
    const HikSumEvaluator eval(SparseRows::from_dense(X), A);
    ASSERT_EQ(eval.outputs(), 5u);
    ASSERT_EQ(eval.dimension(), 150u);
    const RowMatrixXf Q = queries_for(X, 23, c.max_count, c.negative);
    std::vector<double> f(5), ref, scale;
    for (int i = 0; i < Q.rows(); ++i) {
      eval.evaluate(Q.row(i).data(), f.data());
      naive(X, A, Q.row(i).data(), ref, scale);
      for (std::size_t m = 0; m < 5; ++m) {
        EXPECT_NEAR(f[m], ref[m], 1e-12 * scale[m] + 1e-12) << c.name << " query " << i << " output " << m;
      }
    }
  }
}

TEST(HikSumEvaluator, SparseQueryAndDimensionTermsAgree) {
  const RowMatrixXf X = test::random_rows(50, 90, 0.2, 31, 6);
  const RowMatrixXd A = random_coefficients(50, 3, 32);
  const HikSumEvaluator eval(SparseRows::from_dense(X), A);
  const RowMatrixXf Q = test::random_rows(5, 90, 0.3, 33, 9);
  const SparseRows S = SparseRows::from_dense(Q);
  std::vector<double> a(3), b(3);
  for (std::size_t i = 0; i < 5; ++i) {
    eval.evaluate(Q.row(static_cast<Eigen::Index>(i)).data(), a.data());
    eval.evaluate_sparse(S.row_indices(i), S.row_values(i), S.row_nnz(i), b.data());
    EXPECT_EQ(a, b);
    // f(q) = constant + sum of the per-dimension terms.
    for (std::size_t m = 0; m < 3; ++m) {
      double sum = eval.constant(m);
      for (std::size_t d = 0; d < 90; ++d) sum += eval.dimension_term(d, m, Q(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(d)));
      EXPECT_NEAR(sum, a[m], 1e-9 * (1 + std::abs(a[m])));
    }
  }
  EXPECT_GT(eval.memory_bytes(), 0u);
}

TEST(HikSumEvaluator, RejectsMismatchedInput) {
  const SparseRows S = SparseRows::from_dense(RowMatrixXf::Ones(3, 4));
  EXPECT_THROW(HikSumEvaluator(S, RowMatrixXd::Ones(2, 1)), std::invalid_argument);
  EXPECT_THROW(HikSumEvaluator(S, RowMatrixXd::Ones(3, 0)), std::invalid_argument);
  RowMatrixXd bad = RowMatrixXd::Ones(3, 1);
  bad(1, 0) = NAN;
  EXPECT_THROW(HikSumEvaluator(S, bad), std::invalid_argument);
}

TEST(HikSumTable, StaysWithinItsDocumentedBound) {
  for (const Case c : {Case{"real", 0.3, 0, 0.0}, Case{"negative", 0.3, 0, 0.25}, Case{"wide counts", 0.2, 200, 0.0}}) {
    const RowMatrixXf X = test::random_rows(80, 120, c.density, 41, c.max_count, c.negative);
    const RowMatrixXd A = random_coefficients(80, 4, 42);
    const HikSumEvaluator exact(SparseRows::from_dense(X), A);
    double previous_max = INFINITY;
    for (int knots : {4, 16, 64}) {
      const HikSumTable table(exact, knots);
      const RowMatrixXf Q = queries_for(X, 43, c.max_count, c.negative);
      std::vector<double> approx(4), ref(4), bound(4);
      double worst_ratio = 0;
      for (int i = 0; i < Q.rows(); ++i) {
        table.evaluate(Q.row(i).data(), approx.data());
        exact.evaluate(Q.row(i).data(), ref.data());
        table.error_bound(Q.row(i).data(), bound.data());
        for (std::size_t m = 0; m < 4; ++m) {
          const double err = std::abs(approx[m] - ref[m]);
          EXPECT_LE(err, bound[m] + 1e-9 * (1 + std::abs(ref[m]))) << c.name << " knots " << knots << " query " << i;
          EXPECT_LE(bound[m], table.max_error_bound()[m]);
          if (bound[m] > 0) worst_ratio = std::max(worst_ratio, err / bound[m]);
        }
      }
      EXPECT_GT(worst_ratio, 0.0) << "the bound is not vacuous: some error is made";
      EXPECT_LT(table.max_error_bound()[0], previous_max) << "more knots, smaller bound";
      previous_max = table.max_error_bound()[0];
    }
  }
}

TEST(HikSumTable, IsExactOnSmallIntegerCounts) {
  const RowMatrixXf X = test::random_rows(100, 200, 0.15, 51, 20);
  const RowMatrixXd A = random_coefficients(100, 6, 52);
  const HikSumEvaluator exact(SparseRows::from_dense(X), A);
  const HikSumTable table(exact, 32);  // counts span <= 20 < 31: integer knots
  const RowMatrixXf Q = queries_for(X, 53, 25, 0.0);
  RowMatrixXf Qreal = Q;
  Qreal.array() *= 0.77f;  // between the integers h is linear: still exact
  std::vector<double> approx(6), ref(6), bound(6);
  for (const RowMatrixXf* queries : std::initializer_list<const RowMatrixXf*>{&Q, &Qreal}) {
    for (int i = 0; i < queries->rows(); ++i) {
      table.evaluate(queries->row(i).data(), approx.data());
      exact.evaluate(queries->row(i).data(), ref.data());
      table.error_bound(queries->row(i).data(), bound.data());
      for (std::size_t m = 0; m < 6; ++m) {
        // Only float storage rounding remains.
        EXPECT_NEAR(approx[m], ref[m], 1e-6 * (1 + std::abs(ref[m])));
        EXPECT_LE(bound[m], table.max_error_bound()[m]);
      }
    }
  }
  // The bound holds only the storage term: far below that of a 4-knot table,
  // which has to interpolate across break points.
  const HikSumTable coarse(exact, 4);
  for (std::size_t m = 0; m < 6; ++m) EXPECT_LT(table.max_error_bound()[m], 1e-3 * coarse.max_error_bound()[m]);
  EXPECT_THROW(HikSumTable(exact, 1), std::invalid_argument);
}

TEST(HikSumEvaluator, BuildDoesNotDependOnTheNumberOfThreads) {
  const RowMatrixXf X = test::random_rows(300, 800, 0.1, 61, 7);
  const RowMatrixXd A = random_coefficients(300, 4, 62);
  const RowMatrixXf Q = test::random_rows(20, 800, 0.2, 63, 9);
  const auto run = [&](int threads) {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
    const HikSumEvaluator exact(SparseRows::from_dense(X), A);
    const HikSumTable table(exact, 8);
    std::vector<double> out;
    std::vector<double> f(4);
    for (int i = 0; i < Q.rows(); ++i) {
      exact.evaluate(Q.row(i).data(), f.data());
      out.insert(out.end(), f.begin(), f.end());
      table.evaluate(Q.row(i).data(), f.data());
      out.insert(out.end(), f.begin(), f.end());
    }
    return out;
  };
  EXPECT_EQ(run(1), run(2));
}

}  // namespace
}  // namespace centrist::kernels
