// Classification metrics: the confusion matrix (rows: true class, columns:
// predicted class), per-class accuracy, the mean per-class accuracy that
// the paper reports (SPEC 5: the mean of the diagonal of the row-normalised
// confusion matrix), overall accuracy, and mean / standard deviation over
// splits.
//
//   ConfusionMatrix cm(truth, predicted, 15);
//   double rate = cm.mean_per_class_accuracy();     // in [0, 1]
//   MeanStd s = mean_std({0.81, 0.80, 0.82, 0.79, 0.80});
//
// Classes with no test sample have an undefined (NaN) per-class accuracy
// and are left out of the mean. Cost O(n + C^2). Memory C^2 counts.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace centrist::classifiers {

class ConfusionMatrix {
 public:
  using Counts = Eigen::Matrix<std::int64_t, Eigen::Dynamic, Eigen::Dynamic>;

  /// @throws std::invalid_argument for num_classes < 1.
  explicit ConfusionMatrix(int num_classes);
  /// @throws std::invalid_argument for sizes that differ or a label out of range.
  ConfusionMatrix(const std::vector<int>& truth, const std::vector<int>& predicted, int num_classes);

  /// @throws std::invalid_argument for a label outside [0, num_classes()).
  void add(int truth, int predicted);
  ConfusionMatrix& operator+=(const ConfusionMatrix& other);

  int num_classes() const noexcept { return static_cast<int>(counts_.rows()); }
  const Counts& counts() const noexcept { return counts_; }
  std::int64_t count(int truth, int predicted) const { return counts_(truth, predicted); }
  std::int64_t total() const noexcept { return counts_.sum(); }

  /// Each row divided by its total (rows without samples stay 0).
  Eigen::MatrixXd row_normalized() const;
  /// counts(c, c) / row total; NaN for a class without samples.
  Eigen::VectorXd per_class_accuracy() const;
  /// Mean of per_class_accuracy() over classes with samples (NaN if none).
  double mean_per_class_accuracy() const;
  /// Correct / total (NaN if empty).
  double overall_accuracy() const;

 private:
  Counts counts_;
};

struct MeanStd {
  double mean = 0;
  double stddev = 0;  ///< sample standard deviation (n - 1); 0 for one value
};
/// @throws std::invalid_argument for an empty list.
MeanStd mean_std(const std::vector<double>& values);

}  // namespace centrist::classifiers
