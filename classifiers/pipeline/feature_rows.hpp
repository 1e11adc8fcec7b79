// Row selection and stacking of feature matrices (one sample per row), as
// the pipeline assembles training sets: a split's rows, then the originals
// followed by their mirror images.
//
//   RowMatrixXf X = stack_rows(select_rows(all, train_rows), mirrored);
//   std::vector<int> y = twice(labels);        // the labels of X
#pragma once

#include <cstddef>
#include <vector>

#include "kernels/matrix.hpp"

namespace centrist::pipeline {

/// [top; bottom]: the rows of `top`, then those of `bottom`.
/// @throws std::invalid_argument when the widths differ.
kernels::RowMatrixXf stack_rows(const kernels::RowMatrixXf& top, const kernels::RowMatrixXf& bottom);

/// `labels` followed by `labels` again: the labels of stack_rows(X, X_mirrored).
std::vector<int> twice(const std::vector<int>& labels);

/// Rows `rows` of X, in that order.
kernels::RowMatrixXf select_rows(const kernels::RowMatrixXf& X, const std::vector<std::size_t>& rows);

}  // namespace centrist::pipeline
