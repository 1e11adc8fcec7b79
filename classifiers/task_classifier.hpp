// The classifiers made of binary tasks (multiclass.hpp): HikSvm, KernelSvm,
// LinearSvm and HikLinearSvm. Each gives one decision value per task and
// combines them into class scores the same way (one-vs-rest: the decision
// of each class's task; one-vs-one: votes), so this layer holds the tasks,
// the public decisions() and the scores; an implementation computes the
// decision values of one sample and may turn them into scores otherwise
// (KernelSvm's probability output).
#pragma once

#include <vector>

#include "classifiers/classifier.hpp"
#include "classifiers/multiclass.hpp"

namespace centrist::classifiers {

class TaskClassifier : public Classifier {
 public:
  const std::vector<BinaryTask>& tasks() const noexcept { return tasks_; }

  /// Decision values of the tasks (out: tasks().size() doubles), the
  /// values the scores are made of. @throws std::logic_error when untrained.
  void decisions(const float* x, double* out) const;

 protected:
  TaskClassifier() = default;

  /// Trained; x has dimension() floats, out tasks().size() doubles.
  virtual void compute_decisions(const float* x, double* out) const = 0;
  /// The class scores (num_classes() floats) from the decision values; the
  /// default combines them (combine_decisions).
  virtual void scores_from_decisions(const double* decision, float* out) const;
  void do_scores(const float* x, float* out) const final;

  /// For load(): @throws std::runtime_error naming `archive` unless the tasks
  /// are those of `strategy` for num_classes().
  void check_tasks(MulticlassStrategy strategy, const char* archive) const;

  std::vector<BinaryTask> tasks_;
};

}  // namespace centrist::classifiers
