// Choosing an SVM's C (and the RBF gamma) by k-fold cross-validation on the
// training set (`--C auto`): stratified folds from a seed, a small grid, and
// the mean per-class accuracy of SPEC 5 as the criterion.
//
//   CvResult cv = cross_validate(default_params(ClassifierKind::hik_svm), X, labels, 15);
//   AnyClassifier svm = AnyClassifier::train(cv.chosen, X, labels, 15);
//   for (const CvPoint& p : cv.points) ... p.C, p.gamma, p.mean_per_class_accuracy
//
// Folds: each class's samples are shuffled with their own stream
// (core::Rng(derive_seed(seed, class))) and dealt to the folds in turn, the
// first class starting at fold 0 and each next class where the previous one
// stopped, so every fold holds floor or ceil(n_c / k) samples of class c and
// the folds' sizes differ by at most one.
// Criterion: the mean per-class accuracy of the out-of-fold predictions of
// all n samples pooled in one confusion matrix (each sample is predicted
// once, by the machine trained without its fold). Ties go to the smaller C,
// then the smaller gamma (the simpler model).
// Kernel reuse (HIK and kernel SVMs): the n x n Gram matrix of the training
// set is computed once (once per gamma for RBF), exactly as HikSvm /
// KernelSvm compute it; each fold's machines train on a copy of the fold's
// training block (train_dual_on_subset) and predict the held-out samples
// from the Gram rows (dual_decisions), with no further kernel evaluation.
// The features are scaled once over the whole training set when the
// classifier scales (KernelSvm unit_range), as LIBSVM's svm-scale +
// grid.py do; LinearSvm and HikLinearSvm have no kernel matrix and train
// each fold from its rows (LinearSvm's scaler, HikLinearSvm's map fitted on
// the fold), one fold at a time with its C values in parallel.
// Parallel (TBB) over the fold x C jobs, each solved as in training; the
// results do not depend on the number of threads.
// Cost: k x |C grid| x |gamma grid| trainings on (k - 1) / k of the samples
// (about |grid| x k x 0.8^2 times one training for SMO, whose cost grows
// faster than linearly in n), plus one Gram matrix per gamma. The jobs run
// in parallel, so with more cores than jobs the wall time is that of the
// slowest fold and grid point; an experiment's report.json gives the time
// per split (stage "classifier").
// Memory: the Gram matrix (n^2 floats, 9 MB for n = 1500) plus one fold
// training block per running job ((1 - 1/k)^2 n^2 floats, 5.8 MB for
// n = 1500, k = 5) and the out-of-fold predictions (n ints per grid point);
// the kernel path refuses (std::invalid_argument) when the Gram matrix
// exceeds the classifier's cache_mb. Linear SVM and hik-linear: one fold's
// rows at a time ((1 - 1/k) n d + n d / k floats) and the running trainings.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "classifiers/any_classifier.hpp"
#include "classifiers/multiclass.hpp"
#include "core/progress.hpp"

namespace centrist::classifiers {

struct CvParams {
  int folds = 5;            ///< our choice: the usual 5 (LIBSVM's grid.py default)
  std::uint64_t seed = 0;   ///< of the fold assignment
  /// C values to try; empty: default_C_grid() of the classifier kind.
  std::vector<double> C_grid;
  /// RBF kernel SVM only: factors on the kernel's gamma to try; empty:
  /// default_gamma_factors(). Other kernels keep their gamma.
  std::vector<double> gamma_factors;

  /// @throws std::invalid_argument for folds < 2 or a grid value that is not finite and > 0.
  void validate() const;
  bool operator==(const CvParams&) const = default;
};

/// Our choices, powers of two around each classifier's default:
/// HIK SVM and hik-linear 2^-2 .. 2^8 (defaults 8 and 4); kernel SVM 2^-1 .. 2^7
/// step 4x (the paper's 8 in the middle); linear SVM 2^-10 .. 2^4 (the
/// paper's 2^-5).
/// @throws std::invalid_argument for the nearest-neighbour classifier (no C).
std::vector<double> default_C_grid(ClassifierKind kind);
/// 2^-2, 1, 2^2: a quarter, one and four times the gamma of the parameters
/// (the paper's 2^-7, scaled with the feature length by TrainParams).
std::vector<double> default_gamma_factors();

/// Fold of each sample, in [0, folds) (see the file comment).
/// @throws std::invalid_argument for folds < 2, a label out of range, a
///         class without sample, or a class with fewer than 2 samples (its
///         only sample's fold would train without the class).
std::vector<int> stratified_folds(const std::vector<int>& labels, int num_classes, int folds, std::uint64_t seed);

/// One grid point.
struct CvPoint {
  double C = 0.0;
  double gamma = 0.0;  ///< the RBF gamma tried; 0 for other classifiers
  double mean_per_class_accuracy = 0.0;  ///< of the pooled out-of-fold predictions, in [0, 1]
  double overall_accuracy = 0.0;
  bool operator==(const CvPoint&) const = default;
};

struct CvResult {
  int folds = 0;
  /// In order of C ascending, then gamma ascending.
  std::vector<CvPoint> points;
  std::size_t best = 0;    ///< index into points
  ClassifierParams chosen; ///< the input parameters with the best C (and gamma)
  const CvPoint& best_point() const { return points.at(best); }
};

/// Cross-validates `params` (HIK, kernel, linear or hik-linear SVM) over the grid of `cv`
/// on the rows of X and returns every point's accuracy and the choice.
/// Progress: one step per fold x grid-point job; Cancelled propagates.
/// @throws std::invalid_argument for the nearest-neighbour classifier,
///         mismatched sizes, bad labels (see stratified_folds), invalid
///         parameters, or a Gram matrix larger than the classifier's cache_mb.
CvResult cross_validate(const ClassifierParams& params, const RowsRef& X, const std::vector<int>& labels,
                        int num_classes, const CvParams& cv = {}, Progress& progress = no_progress());

/// The multi-class SVM of train_dual() trained on the samples `subset`
/// (ascending indices into `gram`, the n x n Gram matrix of all samples;
/// `labels` has n entries) without computing any kernel: the block of
/// `subset` is copied (subset.size()^2 floats) and solved as training on
/// those samples alone would solve it. The returned support indices index
/// `gram` (not the subset).
/// @throws std::invalid_argument for a non-square gram, sizes that differ,
///         an index out of range or not ascending, or as train_dual().
DualModel train_dual_on_subset(const kernels::RowMatrixXf& gram, const std::vector<int>& subset,
                               const std::vector<int>& labels, int num_classes, double C, const SmoParams& smo,
                               const MulticlassParams& multiclass, Progress& progress = no_progress());

/// Decision values of `dual` (support indices into `gram`) for the samples
/// `rows` of gram: rows.size() x dual.tasks.size(), from the Gram rows.
/// Cost O(rows x support x tasks).
/// @throws std::invalid_argument for an index out of range.
kernels::RowMatrixXd dual_decisions(const kernels::RowMatrixXf& gram, const DualModel& dual, const std::vector<int>& rows);

}  // namespace centrist::classifiers
