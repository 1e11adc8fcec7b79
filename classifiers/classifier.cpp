#include "classifiers/classifier.hpp"

#include <stdexcept>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "core/enum_names.hpp"

namespace centrist::classifiers {

CENTRIST_ENUM_NAMES(ClassifierKind, classifier_kind_from_string, "classifier",
                    {ClassifierKind::hik_svm, "hik-svm"}, {ClassifierKind::kernel_svm, "kernel-svm"},
                    {ClassifierKind::linear_svm, "linear-svm"}, {ClassifierKind::nearest_neighbor, "1nn"},
                    {ClassifierKind::hik_linear, "hik-linear"})

int arg_max(const float* scores, int n) noexcept {
  int best = 0;
  for (int c = 1; c < n; ++c) {
    if (scores[c] > scores[best]) best = c;
  }
  return best;
}

void Classifier::train(const RowsRef& X, const std::vector<int>& labels, int num_classes, Progress& progress) {
  const auto fail = [](const std::string& what) { throw std::invalid_argument("Classifier::train: " + what); };
  if (X.rows() < 1 || X.cols() < 1) fail("empty training matrix");
  if (static_cast<std::size_t>(X.rows()) != labels.size()) {
    fail(std::to_string(X.rows()) + " samples but " + std::to_string(labels.size()) + " labels");
  }
  if (num_classes < 2) fail("need at least 2 classes, got " + std::to_string(num_classes));
  std::vector<std::size_t> count(static_cast<std::size_t>(num_classes), 0);
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (labels[i] < 0 || labels[i] >= num_classes) {
      fail("label " + std::to_string(labels[i]) + " of sample " + std::to_string(i) + " outside [0, " +
           std::to_string(num_classes) + ")");
    }
    ++count[static_cast<std::size_t>(labels[i])];
  }
  for (std::size_t c = 0; c < count.size(); ++c) {
    if (count[c] == 0) fail("class " + std::to_string(c) + " has no training sample");
  }
  if (!X.allFinite()) fail("non-finite feature value");
  if (X.cols() > std::numeric_limits<int>::max()) fail("too many dimensions");
  do_train(X, labels, num_classes, progress);
  num_classes_ = num_classes;
  dimension_ = static_cast<int>(X.cols());
}

void Classifier::require_trained(const char* what) const {
  if (!trained()) throw std::logic_error(std::string(what) + ": the " + to_string(kind()) + " classifier is not trained");
}

void Classifier::set_shape(int num_classes, int dimension) {
  if (num_classes < 2 || dimension < 1) throw std::runtime_error("classifier archive with an invalid shape");
  num_classes_ = num_classes;
  dimension_ = dimension;
}

void Classifier::scores(const float* x, float* out) const {
  require_trained("Classifier::scores");
  do_scores(x, out);
}

Eigen::VectorXf Classifier::scores(const float* x) const {
  require_trained("Classifier::scores");
  Eigen::VectorXf s(num_classes_);
  do_scores(x, s.data());
  return s;
}

int Classifier::predict(const float* x) const {
  const Eigen::VectorXf s = scores(x);
  return arg_max(s.data(), num_classes_);
}

RowMatrixXf Classifier::score_all(const RowsRef& X) const {
  require_trained("Classifier::score_all");
  if (X.cols() != dimension_) {
    throw std::invalid_argument("Classifier::score_all: " + std::to_string(X.cols()) + " columns, the classifier has " +
                                std::to_string(dimension_));
  }
  RowMatrixXf S(X.rows(), num_classes_);
  const Eigen::Index blocks = (X.rows() + kScoreBlock - 1) / kScoreBlock;
  tbb::parallel_for(tbb::blocked_range<Eigen::Index>(0, blocks, 1), [&](const tbb::blocked_range<Eigen::Index>& r) {
    for (Eigen::Index b = r.begin(); b < r.end(); ++b) {
      const Eigen::Index begin = b * kScoreBlock;
      do_scores_block(X, begin, std::min(X.rows(), begin + kScoreBlock), S.row(begin).data());
    }
  });
  return S;
}

void Classifier::do_scores_block(const RowsRef& X, Eigen::Index begin, Eigen::Index end, float* out) const {
  for (Eigen::Index i = begin; i < end; ++i) do_scores(X.row(i).data(), out + (i - begin) * num_classes_);
}

std::vector<int> Classifier::predict_all(const RowsRef& X) const {
  const RowMatrixXf S = score_all(X);
  std::vector<int> p(static_cast<std::size_t>(S.rows()));
  for (Eigen::Index i = 0; i < S.rows(); ++i) p[static_cast<std::size_t>(i)] = arg_max(S.row(i).data(), num_classes_);
  return p;
}

}  // namespace centrist::classifiers
