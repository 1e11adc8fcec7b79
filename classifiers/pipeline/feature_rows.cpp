#include "classifiers/pipeline/feature_rows.hpp"

#include <stdexcept>

namespace centrist::pipeline {

kernels::RowMatrixXf stack_rows(const kernels::RowMatrixXf& top, const kernels::RowMatrixXf& bottom) {
  if (top.cols() != bottom.cols()) throw std::invalid_argument("stack_rows: widths differ");
  kernels::RowMatrixXf out(top.rows() + bottom.rows(), top.cols());
  out.topRows(top.rows()) = top;
  out.bottomRows(bottom.rows()) = bottom;
  return out;
}

kernels::RowMatrixXf select_rows(const kernels::RowMatrixXf& X, const std::vector<std::size_t>& rows) {
  kernels::RowMatrixXf out(static_cast<Eigen::Index>(rows.size()), X.cols());
  for (std::size_t r = 0; r < rows.size(); ++r) {
    out.row(static_cast<Eigen::Index>(r)) = X.row(static_cast<Eigen::Index>(rows[r]));
  }
  return out;
}

std::vector<int> twice(const std::vector<int>& labels) {
  std::vector<int> out(labels);
  out.insert(out.end(), labels.begin(), labels.end());
  return out;
}

}  // namespace centrist::pipeline
