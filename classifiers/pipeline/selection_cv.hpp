// Cross-validated accuracy of one classifier setting on a split's training
// images, the criterion `centrist experiment --select` chooses candidate
// settings by (never the test images).
//
//   double a = cross_validated_accuracy(params, X_train, &X_mirrored, labels, 15, 5, seed);
//
// Folds are classifiers::stratified_folds of the training labels. With
// mirror rows (row r is the mirror image of training row r), each fold's
// classifier also trains on the mirror images of its own training rows, never
// on those of the held-out rows, and only originals are predicted: a
// candidate with mirror images is judged the way it is trained. The
// criterion is the mean per-class accuracy of the pooled out-of-fold
// predictions (as classifiers::cross_validate). The encoder (codebook, PCA)
// is the split's, fitted on all its training images without labels, so the
// held-out folds' images (not their labels) shaped the features; the test
// images take no part.
// Cost: `folds` trainings on (folds - 1) / folds of the rows (twice that
// with mirror rows) plus the out-of-fold predictions, one fold after the
// other, each parallel inside (TBB); the result does not depend on the
// number of threads. Memory: one fold's training matrix.
#pragma once

#include <cstdint>
#include <vector>

#include "classifiers/any_classifier.hpp"
#include "core/progress.hpp"
#include "kernels/matrix.hpp"

namespace centrist::pipeline {

/// Mean per-class accuracy in [0, 1] of `params` by `folds`-fold
/// cross-validation on the rows of X (labels 0..num_classes-1); `mirrored`
/// (null: none) holds the mirror image of each row of X in the same order.
/// Cancelled from `progress` propagates.
/// @throws std::invalid_argument for mismatched sizes or labels that
///         stratified_folds rejects.
double cross_validated_accuracy(const classifiers::ClassifierParams& params, const kernels::RowMatrixXf& X,
                                const kernels::RowMatrixXf* mirrored, const std::vector<int>& labels, int num_classes,
                                int folds, std::uint64_t seed, Progress& progress = no_progress());

}  // namespace centrist::pipeline
