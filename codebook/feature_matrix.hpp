// The matrix type of encoded features: one sample (image) per row, float,
// row-major, rows contiguous. The same type as kernels::RowMatrixXf, so
// encoders' output goes to the classifiers without a copy.
#pragma once

#include <Eigen/Core>

namespace centrist::codebook {

using RowMatrixXf = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

}  // namespace centrist::codebook
