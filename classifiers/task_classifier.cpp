#include "classifiers/task_classifier.hpp"

#include <stdexcept>
#include <string>

namespace centrist::classifiers {

void TaskClassifier::decisions(const float* x, double* out) const {
  require_trained("decisions");
  compute_decisions(x, out);
}

void TaskClassifier::scores_from_decisions(const double* decision, float* out) const {
  combine_decisions(tasks_, decision, num_classes_, out);
}

void TaskClassifier::do_scores(const float* x, float* out) const {
  std::vector<double> decision(tasks_.size());
  compute_decisions(x, decision.data());
  scores_from_decisions(decision.data(), out);
}

void TaskClassifier::check_tasks(MulticlassStrategy strategy, const char* archive) const {
  if (tasks_ != binary_tasks(strategy, num_classes_)) {
    throw std::runtime_error(std::string(archive) + " archive: binary tasks do not match the classes");
  }
}

}  // namespace centrist::classifiers
