// The interface every classifier implements: trained on one sample per row
// of a row-major float matrix with labels 0..C-1, it gives C scores per
// sample (larger means more likely; predict() is their arg max, ties to the
// lower class) and predicts batches in parallel over blocks of samples with
// TBB (score_all gives exactly the values of scores() row by row).
//
//   HikSvm svm(HikSvmParams{});                  // or KernelSvm, LinearSvm, HikLinearSvm, NearestNeighbor
//   svm.train(X, labels, 15, progress);
//   int c = svm.predict(x);                      // x: dimension() floats
//   RowMatrixXf S = svm.score_all(Xtest);        // n x 15, parallel
//   std::vector<int> p = svm.predict_all(Xtest);
//
// Implementations: hik_svm.hpp (SVM with the histogram intersection kernel,
// fast prediction), kernel_svm.hpp (any kernel, e.g. RBF), linear_svm.hpp,
// hik_linear_svm.hpp (a HIK feature map + linear SVM, linear in n),
// nearest_neighbor.hpp (1-NN); any_classifier.hpp holds any of them in one
// serialisable value. train() checks its input (sizes, label range, every
// class present, finite values) and then calls the implementation. Using an
// untrained classifier (scoring, saving) throws std::logic_error.
// Scoring is const and thread-safe.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "core/progress.hpp"
#include "kernels/matrix.hpp"

namespace centrist::classifiers {

using kernels::RowMatrixXd;
using kernels::RowMatrixXf;
using kernels::RowsRef;

enum class ClassifierKind { hik_svm, kernel_svm, linear_svm, nearest_neighbor, hik_linear };

/// "hik-svm", "kernel-svm", "linear-svm", "1nn", "hik-linear" (each fits a model-file kind).
std::string to_string(ClassifierKind kind);
/// @throws std::invalid_argument for another name.
ClassifierKind classifier_kind_from_string(std::string_view name);

class Classifier {
 public:
  virtual ~Classifier() = default;

  virtual ClassifierKind kind() const noexcept = 0;
  bool trained() const noexcept { return num_classes_ > 0; }
  int num_classes() const noexcept { return num_classes_; }
  int dimension() const noexcept { return dimension_; }

  /// Trains on the rows of X with labels[i] in [0, num_classes).
  /// @throws std::invalid_argument when X.rows() != labels.size(), X is
  ///         empty, num_classes < 2, a label is out of range, a class has no
  ///         sample or X has a non-finite value; Cancelled from `progress`.
  void train(const RowsRef& X, const std::vector<int>& labels, int num_classes, Progress& progress = no_progress());

  /// out[c], c < num_classes(): the score of class c for the sample x
  /// (dimension() floats). @throws std::logic_error when not trained.
  void scores(const float* x, float* out) const;
  Eigen::VectorXf scores(const float* x) const;
  /// arg max of the scores (the lowest class among ties).
  int predict(const float* x) const;

  /// Rows per do_scores_block call in score_all (64 rows share one pass over
  /// the stored samples: a 64-sample tile of 1302 floats stays in L2).
  static constexpr Eigen::Index kScoreBlock = 64;

  /// Scores of every row, parallel over blocks of kScoreBlock rows: X.rows() x num_classes().
  /// @throws std::logic_error when not trained, std::invalid_argument when
  ///         X.cols() != dimension().
  RowMatrixXf score_all(const RowsRef& X) const;
  std::vector<int> predict_all(const RowsRef& X) const;

 protected:
  Classifier() = default;
  Classifier(const Classifier&) = default;
  Classifier& operator=(const Classifier&) = default;
  Classifier(Classifier&&) = default;
  Classifier& operator=(Classifier&&) = default;

  /// Input already checked. Implementations set nothing of the base: train()
  /// records num_classes and dimension when do_train returns.
  virtual void do_train(const RowsRef& X, const std::vector<int>& labels, int num_classes, Progress& progress) = 0;
  /// Trained, x has dimension() floats, out num_classes().
  virtual void do_scores(const float* x, float* out) const = 0;
  /// Scores of the rows [begin, end) of X (at most kScoreBlock of them) into
  /// the rows of `out` (num_classes() floats each, contiguous). The default
  /// calls do_scores per row. Classifiers that read every stored sample for
  /// each query (kernel SVM, 1-NN) override it to read each sample once per
  /// block instead of once per row; they must give exactly do_scores' values.
  virtual void do_scores_block(const RowsRef& X, Eigen::Index begin, Eigen::Index end, float* out) const;

  /// For load(): restores the shape. @throws std::runtime_error for values < 1.
  void set_shape(int num_classes, int dimension);
  /// @throws std::logic_error naming `what` when not trained.
  void require_trained(const char* what) const;

  int num_classes_ = 0;
  int dimension_ = 0;
};

/// Index of the largest score (first among ties).
int arg_max(const float* scores, int n) noexcept;

}  // namespace centrist::classifiers
