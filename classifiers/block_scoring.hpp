// Helpers of the classifiers that score a block of query rows against every
// stored sample (kernel SVM, 1-NN; Classifier::do_scores_block): the block's
// queries scaled as the training data were, and a rows x samples matrix
// filled in tiles of kSampleTile samples, so that each tile is read from
// memory once per block and used by all its rows while it is in cache.
// Cost: rows x n entries (4 bytes each) for the matrix.
#pragma once

#include <algorithm>

#include "classifiers/feature_scaler.hpp"
#include "kernels/matrix.hpp"

namespace centrist::classifiers::detail {

inline constexpr Eigen::Index kSampleTile = 64;

/// Rows [begin, end) of X, transformed by `scaler` under unit_range scaling.
inline kernels::RowMatrixXf scaled_rows(const kernels::RowsRef& X, Eigen::Index begin, Eigen::Index end,
                                        FeatureScaling scaling, const FeatureScaler& scaler) {
  if (scaling == FeatureScaling::unit_range) return scaler.transform(X.middleRows(begin, end - begin));
  return kernels::RowMatrixXf(X.middleRows(begin, end - begin));
}

/// The rows x n matrix whose row r, columns [j0, j1), fill(r, j0, j1, row r) writes, tile by tile.
template <class Fill>
kernels::RowMatrixXf tiled_matrix(Eigen::Index rows, Eigen::Index n, const Fill& fill) {
  kernels::RowMatrixXf M(rows, n);
  for (Eigen::Index j0 = 0; j0 < n; j0 += kSampleTile) {
    const Eigen::Index j1 = std::min(n, j0 + kSampleTile);
    for (Eigen::Index r = 0; r < rows; ++r) fill(r, j0, j1, M.row(r).data());
  }
  return M;
}

}  // namespace centrist::classifiers::detail
