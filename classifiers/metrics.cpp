#include "classifiers/metrics.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace centrist::classifiers {

ConfusionMatrix::ConfusionMatrix(int num_classes) {
  if (num_classes < 1) throw std::invalid_argument("ConfusionMatrix: need at least one class");
  counts_ = Counts::Zero(num_classes, num_classes);
}

ConfusionMatrix::ConfusionMatrix(const std::vector<int>& truth, const std::vector<int>& predicted, int num_classes)
    : ConfusionMatrix(num_classes) {
  if (truth.size() != predicted.size()) {
    throw std::invalid_argument("ConfusionMatrix: " + std::to_string(truth.size()) + " true labels but " +
                                std::to_string(predicted.size()) + " predictions");
  }
  for (std::size_t i = 0; i < truth.size(); ++i) add(truth[i], predicted[i]);
}

void ConfusionMatrix::add(int truth, int predicted) {
  const int C = num_classes();
  if (truth < 0 || truth >= C || predicted < 0 || predicted >= C) {
    throw std::invalid_argument("ConfusionMatrix::add: label pair (" + std::to_string(truth) + ", " +
                                std::to_string(predicted) + ") outside [0, " + std::to_string(C) + ")");
  }
  ++counts_(truth, predicted);
}

ConfusionMatrix& ConfusionMatrix::operator+=(const ConfusionMatrix& other) {
  if (other.num_classes() != num_classes()) throw std::invalid_argument("ConfusionMatrix: class counts differ");
  counts_ += other.counts_;
  return *this;
}

Eigen::MatrixXd ConfusionMatrix::row_normalized() const {
  Eigen::MatrixXd m = counts_.cast<double>();
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    const double s = m.row(r).sum();
    if (s > 0) m.row(r) /= s;
  }
  return m;
}

Eigen::VectorXd ConfusionMatrix::per_class_accuracy() const {
  Eigen::VectorXd a(num_classes());
  for (int c = 0; c < num_classes(); ++c) {
    const auto row = static_cast<double>(counts_.row(c).sum());
    a(c) = row > 0 ? static_cast<double>(counts_(c, c)) / row : std::numeric_limits<double>::quiet_NaN();
  }
  return a;
}

double ConfusionMatrix::mean_per_class_accuracy() const {
  const Eigen::VectorXd a = per_class_accuracy();
  double sum = 0;
  int n = 0;
  for (Eigen::Index c = 0; c < a.size(); ++c) {
    if (!std::isnan(a(c))) {
      sum += a(c);
      ++n;
    }
  }
  return n > 0 ? sum / n : std::numeric_limits<double>::quiet_NaN();
}

double ConfusionMatrix::overall_accuracy() const {
  const std::int64_t t = total();
  return t > 0 ? static_cast<double>(counts_.trace()) / static_cast<double>(t) : std::numeric_limits<double>::quiet_NaN();
}

MeanStd mean_std(const std::vector<double>& values) {
  if (values.empty()) throw std::invalid_argument("mean_std: no values");
  MeanStd r;
  for (double v : values) r.mean += v;
  r.mean /= static_cast<double>(values.size());
  if (values.size() > 1) {
    double ss = 0;
    for (double v : values) ss += (v - r.mean) * (v - r.mean);
    r.stddev = std::sqrt(ss / static_cast<double>(values.size() - 1));
  }
  return r;
}

}  // namespace centrist::classifiers
