#include "kernels/kernel_matrix.hpp"

#include <stdexcept>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "kernel_test_data.hpp"
#include "kernels/sparse_kernels.hpp"
#include "kernels/sparse_rows.hpp"

namespace centrist::kernels {
namespace {

double min_eigenvalue_ratio(const RowMatrixXf& K) {
  const Eigen::MatrixXd Kd = K.cast<double>();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(Kd, Eigen::EigenvaluesOnly);
  return eig.eigenvalues().minCoeff() / eig.eigenvalues().maxCoeff();
}

TEST(KernelMatrix, HikGramIsSymmetricPositiveSemidefiniteWithRowSumsOnTheDiagonal) {
  // Random histograms: dense real-valued ones and sparse integer counts.
  for (const RowMatrixXf& X : {test::random_rows(120, 64, 1.0, 1), test::random_rows(150, 400, 0.08, 2, 6)}) {
    for (GramMethod method : {GramMethod::dense, GramMethod::sparse}) {
      const RowMatrixXf K = gram_matrix({KernelKind::hik}, X, method);
      ASSERT_EQ(K.rows(), X.rows());
      EXPECT_EQ(K, K.transpose()) << "exactly symmetric";
      EXPECT_GT(min_eigenvalue_ratio(K), -1e-6);
      for (int i = 0; i < X.rows(); ++i) EXPECT_NEAR(K(i, i), X.row(i).sum(), 1e-5 * X.row(i).sum());
    }
  }
}

TEST(KernelMatrix, Chi2AndLinearGramsArePositiveSemidefinite) {
  const RowMatrixXf X = test::random_rows(100, 50, 0.7, 3);
  EXPECT_GT(min_eigenvalue_ratio(gram_matrix({KernelKind::chi2}, X)), -1e-6);
  EXPECT_GT(min_eigenvalue_ratio(gram_matrix({KernelKind::linear}, X)), -1e-6);
  EXPECT_GT(min_eigenvalue_ratio(gram_matrix({KernelKind::rbf, 0.05}, X)), -1e-6);
}

TEST(KernelMatrix, SparseEqualsDenseExactlyOnIntegerCountsAndClosely) {
  const RowMatrixXf counts = test::random_rows(90, 700, 0.1, 4, 12);
  for (KernelKind kind : {KernelKind::hik, KernelKind::linear}) {
    EXPECT_EQ(gram_matrix({kind}, counts, GramMethod::sparse), gram_matrix({kind}, counts, GramMethod::dense))
        << to_string(kind);
  }
  const RowMatrixXf real = test::random_rows(90, 700, 0.1, 5);
  for (KernelKind kind : {KernelKind::hik, KernelKind::linear, KernelKind::chi2}) {
    const RowMatrixXf a = gram_matrix({kind}, real, GramMethod::sparse);
    const RowMatrixXf b = gram_matrix({kind}, real, GramMethod::dense);
    EXPECT_LT((a - b).cwiseAbs().maxCoeff(), 1e-5f * b.cwiseAbs().maxCoeff()) << to_string(kind);
  }
}

TEST(KernelMatrix, EntriesAreThePairKernelAndRectangularAgreesWithGram) {
  const RowMatrixXf X = test::random_rows(70, 130, 0.6, 6);
  const RowMatrixXf Y = test::random_rows(40, 130, 0.6, 7);
  for (KernelKind kind : {KernelKind::linear, KernelKind::hik, KernelKind::rbf, KernelKind::chi2}) {
    const KernelParams p{kind, 0.02};
    const RowMatrixXf G = gram_matrix(p, X, GramMethod::dense);
    const RowMatrixXf R = kernel_matrix(p, Y, X, GramMethod::dense);
    ASSERT_EQ(R.rows(), 40);
    ASSERT_EQ(R.cols(), 70);
    for (int i = 0; i < 70; ++i)
      for (int j = 0; j < 70; ++j) ASSERT_EQ(G(i, j), kernel_value(p, X.row(std::min(i, j)).data(), X.row(std::max(i, j)).data(), 130));
    for (int i = 0; i < 40; ++i)
      for (int j = 0; j < 70; ++j) ASSERT_EQ(R(i, j), kernel_value(p, Y.row(i).data(), X.row(j).data(), 130));
  }
  const SparseRows S = SparseRows::from_dense(X);
  EXPECT_EQ(sparse_kernel_matrix(KernelKind::hik, S, S), sparse_gram_matrix(KernelKind::hik, S));
  // A block of rows binds without a copy and gives the same entries.
  const RowMatrixXf block = gram_matrix({KernelKind::hik}, X.middleRows(10, 20), GramMethod::dense);
  EXPECT_EQ(block, gram_matrix({KernelKind::hik}, X, GramMethod::dense).block(10, 10, 20, 20));
}

TEST(KernelMatrix, SparseIndexRowsAreGramRows) {
  const RowMatrixXf X = test::random_rows(60, 300, 0.1, 8, 5);
  const SparseRows S = SparseRows::from_dense(X);
  const RowMatrixXf G = sparse_gram_matrix(KernelKind::hik, S);
  const SparseKernelIndex index(KernelKind::hik, S);
  std::vector<float> row(60);
  for (std::size_t i = 0; i < 60; ++i) {
    index.row(S.row_indices(i), S.row_values(i), S.row_nnz(i), row.data());
    for (std::size_t j = 0; j < 60; ++j) ASSERT_EQ(row[j], G(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)));
    index.row_dense(X.row(static_cast<Eigen::Index>(i)).data(), row.data());
    EXPECT_EQ(row[i], G(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(i)));
  }
}

TEST(KernelMatrix, CountsUseTheEightBitPathWithTheSameValuesAsFloat) {
  // Counts up to 255 (dense enough that many columns are dense).
  const RowMatrixXf counts = test::random_rows(80, 300, 0.4, 12, 255);
  const SparseKernelIndex index(KernelKind::hik, SparseRows::from_dense(counts));
  EXPECT_TRUE(index.integer_counts());
  EXPECT_GT(index.dense_columns(), 0u);
  const RowMatrixXf sparse = gram_matrix({KernelKind::hik}, counts, GramMethod::sparse);
  EXPECT_EQ(sparse, gram_matrix({KernelKind::hik}, counts, GramMethod::dense));
  // A real-valued query against count rows takes the float path: the pair values.
  RowMatrixXf q = test::random_rows(3, 300, 0.5, 13);
  const RowMatrixXf rect = kernel_matrix({KernelKind::hik}, q, counts, GramMethod::sparse);
  std::vector<float> row(80);
  const SparseRows qs = SparseRows::from_dense(q);
  for (std::size_t i = 0; i < 3; ++i) {
    index.row(qs.row_indices(i), qs.row_values(i), qs.row_nnz(i), row.data());
    for (std::size_t j = 0; j < 80; ++j) {
      EXPECT_EQ(row[j], rect(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)));
      EXPECT_NEAR(row[j], hik(q.row(static_cast<Eigen::Index>(i)).data(), counts.row(static_cast<Eigen::Index>(j)).data(), 300),
                  1e-3f);
      EXPECT_EQ(row[j], index.value(qs.row_indices(i), qs.row_values(i), qs.row_nnz(i), j));
    }
  }
  // 256 is not an 8-bit count: the float path.
  RowMatrixXf big = counts;
  big(0, 0) = 256.0f;
  EXPECT_FALSE(SparseKernelIndex(KernelKind::hik, SparseRows::from_dense(big)).integer_counts());
  EXPECT_EQ(gram_matrix({KernelKind::hik}, big, GramMethod::sparse), gram_matrix({KernelKind::hik}, big, GramMethod::dense));
}

TEST(KernelMatrix, SparsePathRefusesWhatItCannotComputeAndAutomaticFallsBack) {
  const RowMatrixXf neg = test::random_rows(30, 200, 0.05, 9, 0, /*negative=*/0.3);
  EXPECT_THROW(gram_matrix({KernelKind::hik}, neg, GramMethod::sparse), std::invalid_argument);
  EXPECT_THROW(gram_matrix({KernelKind::rbf, 0.1}, neg, GramMethod::sparse), std::invalid_argument);
  // automatic on sparse data with negatives computes HIK densely: correct values.
  EXPECT_EQ(gram_matrix({KernelKind::hik}, neg), gram_matrix({KernelKind::hik}, neg, GramMethod::dense));
  // linear on negatives is fine sparsely.
  const RowMatrixXf a = gram_matrix({KernelKind::linear}, neg, GramMethod::sparse);
  const RowMatrixXf b = gram_matrix({KernelKind::linear}, neg, GramMethod::dense);
  EXPECT_LT((a - b).cwiseAbs().maxCoeff(), 1e-5f);
  EXPECT_THROW(kernel_matrix({KernelKind::hik}, RowMatrixXf::Ones(2, 3), RowMatrixXf::Ones(2, 4)), std::invalid_argument);
  EXPECT_NEAR(density(RowMatrixXf::Identity(4, 4)), 0.25, 1e-12);
}

TEST(KernelMatrix, ResultsDoNotDependOnTheNumberOfThreads) {
  const RowMatrixXf X = test::random_rows(260, 500, 0.1, 10);
  const RowMatrixXf Y = test::random_rows(90, 500, 0.1, 11);
  RowMatrixXf dense1, sparse1, rect1, dense2, sparse2, rect2;
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    dense1 = gram_matrix({KernelKind::hik}, X, GramMethod::dense);
    sparse1 = gram_matrix({KernelKind::hik}, X, GramMethod::sparse);
    rect1 = kernel_matrix({KernelKind::chi2}, Y, X);
  }
  {
    tbb::global_control two(tbb::global_control::max_allowed_parallelism, 2);
    dense2 = gram_matrix({KernelKind::hik}, X, GramMethod::dense);
    sparse2 = gram_matrix({KernelKind::hik}, X, GramMethod::sparse);
    rect2 = kernel_matrix({KernelKind::chi2}, Y, X);
  }
  EXPECT_EQ(dense1, dense2);
  EXPECT_EQ(sparse1, sparse2);
  EXPECT_EQ(rect1, rect2);
}

}  // namespace
}  // namespace centrist::kernels
