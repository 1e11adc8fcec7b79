#include "classifiers/pipeline/selection_cv.hpp"

#include <stdexcept>
#include <string>

#include "classifiers/cross_validation.hpp"
#include "classifiers/metrics.hpp"
#include "classifiers/pipeline/feature_rows.hpp"

namespace centrist::pipeline {

double cross_validated_accuracy(const classifiers::ClassifierParams& params, const kernels::RowMatrixXf& X,
                                const kernels::RowMatrixXf* mirrored, const std::vector<int>& labels, int num_classes,
                                int folds, std::uint64_t seed, Progress& progress) {
  if (static_cast<std::size_t>(X.rows()) != labels.size() || (mirrored && mirrored->rows() != X.rows())) {
    throw std::invalid_argument("cross_validated_accuracy: " + std::to_string(X.rows()) + " rows, " +
                                std::to_string(labels.size()) + " labels" +
                                (mirrored ? ", " + std::to_string(mirrored->rows()) + " mirror rows" : std::string()));
  }
  const std::vector<int> fold_of = classifiers::stratified_folds(labels, num_classes, folds, seed);
  std::vector<int> predicted(labels.size(), -1);
  for (int f = 0; f < folds; ++f) {
    std::vector<std::size_t> fit, held_out;
    std::vector<int> fit_labels;
    for (std::size_t i = 0; i < labels.size(); ++i) {
      if (fold_of[i] == f) {
        held_out.push_back(i);
      } else {
        fit.push_back(i);
        fit_labels.push_back(labels[i]);
      }
    }
    const kernels::RowMatrixXf X_fit = select_rows(X, fit);
    const classifiers::AnyClassifier classifier =
        mirrored ? classifiers::AnyClassifier::train(params, stack_rows(X_fit, select_rows(*mirrored, fit)),
                                                     twice(fit_labels), num_classes, progress)
                 : classifiers::AnyClassifier::train(params, X_fit, fit_labels, num_classes, progress);
    const std::vector<int> p = classifier.get().predict_all(select_rows(X, held_out));
    for (std::size_t r = 0; r < held_out.size(); ++r) predicted[held_out[r]] = p[r];
  }
  return classifiers::ConfusionMatrix(labels, predicted, num_classes).mean_per_class_accuracy();
}

}  // namespace centrist::pipeline
