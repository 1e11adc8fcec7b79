// Matrix types shared by kernels/ and classifiers/: one sample per row,
// row-major float storage (a row is a contiguous feature vector, so a
// `const float*` to it is what the kernel functions take).
//
//   RowMatrixXf X(n, d);                      // n samples of dimension d
//   float k = hik(X.row(0).data(), X.row(1).data(), X.cols());
//   RowsRef view = X.middleRows(10, 5);       // no copy: any row block binds
#pragma once

#include <Eigen/Core>

namespace centrist::kernels {

/// n x d floats, one sample per row, rows contiguous.
using RowMatrixXf = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
/// Double-precision counterpart (solver coefficients, decision tables).
using RowMatrixXd = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
/// Read-only view of row-major float rows (contiguous rows, any row stride);
/// binds to a RowMatrixXf, a block of its rows, or an Eigen::Map, without a copy.
using RowsRef = Eigen::Ref<const RowMatrixXf>;

}  // namespace centrist::kernels
