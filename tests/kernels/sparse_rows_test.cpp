#include "kernels/sparse_rows.hpp"

#include <stdexcept>

#include <gtest/gtest.h>

#include "kernel_test_data.hpp"

namespace centrist::kernels {
namespace {

TEST(SparseRows, FromDenseKeepsNonZerosInOrderAndRoundTrips) {
  RowMatrixXf X(3, 5);
  X << 0, 2, 0, 0, -1,  //
      0, 0, 0, 0, 0,    //
      4, 0, -0.0f, 1, 0;
  const SparseRows S = SparseRows::from_dense(X);
  EXPECT_EQ(S.rows(), 3u);
  EXPECT_EQ(S.cols(), 5u);
  EXPECT_EQ(S.nnz(), 4u);
  EXPECT_EQ(S.row_nnz(1), 0u);
  EXPECT_EQ(S.row_indices(0)[0], 1u);
  EXPECT_EQ(S.row_values(0)[1], -1.0f);
  EXPECT_EQ(S.row_indices(2)[1], 3u);
  EXPECT_TRUE(S.has_negative());
  EXPECT_DOUBLE_EQ(S.density(), 4.0 / 15.0);
  EXPECT_EQ(S.to_dense(), X);
}

TEST(SparseRows, TransposeIsTheInvertedIndex) {
  const RowMatrixXf X = test::random_rows(40, 70, 0.2, 3);
  const SparseRows S = SparseRows::from_dense(X);
  const SparseRows T = S.transposed();
  EXPECT_EQ(T.rows(), 70u);
  EXPECT_EQ(T.cols(), 40u);
  EXPECT_EQ(T.to_dense(), RowMatrixXf(X.transpose()));
  EXPECT_EQ(T.transposed(), S);
}

TEST(SparseRows, SelectRowsAndCsrValidation) {
  const RowMatrixXf X = test::random_rows(10, 20, 0.3, 4);
  const SparseRows S = SparseRows::from_dense(X);
  const SparseRows sel = S.select_rows({7, 2, 2});
  EXPECT_EQ(sel.to_dense().row(0), X.row(7));
  EXPECT_EQ(sel.to_dense().row(2), X.row(2));
  EXPECT_THROW(S.select_rows({10}), std::invalid_argument);
  EXPECT_NO_THROW(SparseRows::from_csr(4, {0, 1, 3}, {2, 0, 3}, {1.f, 2.f, 3.f}));
  EXPECT_THROW(SparseRows::from_csr(4, {0, 1, 3}, {2, 3, 0}, {1.f, 2.f, 3.f}), std::invalid_argument);  // not ascending
  EXPECT_THROW(SparseRows::from_csr(3, {0, 1}, {3}, {1.f}), std::invalid_argument);                   // out of range
  EXPECT_THROW(SparseRows::from_csr(4, {0, 2}, {1}, {1.f}), std::invalid_argument);                   // sizes
  EXPECT_THROW(SparseRows::from_csr(4, {0, 1}, {1}, {0.f}), std::invalid_argument);                   // stored zero
}

}  // namespace
}  // namespace centrist::kernels
