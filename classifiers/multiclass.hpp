// Multi-class SVMs from binary ones: one-vs-rest (the default: C problems of
// all n samples sharing one kernel matrix) or one-vs-one (C (C - 1) / 2
// problems on the samples of two classes, LIBSVM's scheme), class weights
// for unbalanced data, and the training of all binary problems in parallel
// with TBB (each problem is solved serially, so results do not depend on the
// number of threads).
//
//   std::vector<BinaryTask> tasks = binary_tasks(MulticlassStrategy::one_vs_rest, 15);
//   KernelSource source(K);                              // K: n x n Gram matrix
//   DualModel dual = train_dual(source, labels, 15, C, SmoParams{}, MulticlassParams{}, progress);
//   // decision of task t: sum_s dual.coef(s, t) k(x_support[s], x) + dual.bias(t)
//   combine_decisions(dual.tasks, decision, 15, scores);
//
// Scores: one-vs-rest, the decision value of each class's problem; one-vs-
// one, the number of pairwise votes (LIBSVM's rule: f > 0 votes for the
// first class of the pair); two classes, one problem and scores (f, -f).
// Probability output (ProbabilityParams, LIBSVM's -b 1): for every task, a
// 5-fold cross-validation on that task's samples gives held-out decision
// values and Platt's sigmoid is fitted to them (probability.hpp), as
// LIBSVM's svm_binary_svc_probability; the task's final machine is still
// trained on all its samples. The folds of task t come from
// core::Rng(derive_seed(seed, t)), so they do not depend on the threads.
// Cost: one-vs-rest C solves on n samples; one-vs-one C^2 / 2 solves on
// about 2 n / C samples each; with probability output, folds more solves
// per task on (folds - 1) / folds of its samples plus the held-out decision
// values (kernel values of each held-out sample against the fold's support
// vectors). Memory: the kernel source (n x n floats when
// precomputed, or a row cache per problem) and O(n) per running problem.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "classifiers/kernel_rows.hpp"
#include "classifiers/probability.hpp"
#include "classifiers/smo_solver.hpp"
#include "core/progress.hpp"
#include "kernels/matrix.hpp"

namespace centrist::classifiers {

enum class MulticlassStrategy { one_vs_rest, one_vs_one };

/// "one-vs-rest", "one-vs-one".
std::string to_string(MulticlassStrategy strategy);
/// @throws std::invalid_argument for another name.
MulticlassStrategy multiclass_strategy_from_string(std::string_view name);

struct MulticlassParams {
  MulticlassStrategy strategy = MulticlassStrategy::one_vs_rest;  ///< shares one kernel matrix among the C problems (file comment)
  /// Per-class factors on C (a sample of class c gets C * class_weights[c]);
  /// empty means 1 for every class (LIBSVM's -wi).
  std::vector<double> class_weights;
  /// Also multiply by n / (num_classes * n_c), so every class weighs the same
  /// in total (scikit-learn's "balanced").
  bool balanced = false;

  /// @throws std::invalid_argument for a weight that is not finite and > 0.
  void validate() const;
  /// The factor of each class, checked against num_classes.
  /// @throws std::invalid_argument when class_weights has another size.
  std::vector<double> weights(const std::vector<int>& labels, int num_classes) const;
  bool operator==(const MulticlassParams&) const = default;
};

/// One binary problem: class `positive` (+1) against class `negative` (-1),
/// or against every other class when negative == -1.
struct BinaryTask {
  int positive = 0;
  int negative = -1;
  bool operator==(const BinaryTask&) const = default;
};

/// The problems of a strategy, in a fixed order (one-vs-one: (0,1), (0,2),
/// ..., (1,2), ...). Two classes always give the single task {0, 1}.
/// @throws std::invalid_argument for num_classes < 2.
std::vector<BinaryTask> binary_tasks(MulticlassStrategy strategy, int num_classes);

/// Per-class scores (num_classes floats) from the tasks' decision values.
void combine_decisions(const std::vector<BinaryTask>& tasks, const double* decision, int num_classes,
                       float* scores) noexcept;

/// Where the binary problems get their kernel rows from.
class KernelSource {
 public:
  /// out[t] = k(x_i, x_subset[t]) for t < subset.size().
  using RowFunction = std::function<void(std::size_t i, const std::vector<int>& subset, float* out)>;

  /// A precomputed n x n matrix (not copied: it must outlive the source).
  explicit KernelSource(const kernels::RowMatrixXf& gram);
  /// Rows on demand, cached per problem within `cache_bytes_per_problem`;
  /// `diagonal` holds k(x_i, x_i).
  KernelSource(std::size_t n, RowFunction row, std::vector<float> diagonal, std::size_t cache_bytes_per_problem);

  std::size_t size() const noexcept { return n_; }
  bool precomputed() const noexcept { return gram_ != nullptr; }
  /// out[t] = k(x_i, x_subset[t]) for t < subset.size() (any order). Thread-safe.
  void values(std::size_t i, const std::vector<int>& subset, float* out) const;
  /// Rows of the problem on `subset` (ascending sample indices).
  std::unique_ptr<KernelRows> rows_for(const std::vector<int>& subset) const;

 private:
  std::size_t n_ = 0;
  const kernels::RowMatrixXf* gram_ = nullptr;
  RowFunction row_;
  std::vector<float> diagonal_;
  std::size_t cache_bytes_ = 0;
};

/// Platt sigmoids of the tasks' decision values (LIBSVM's -b 1).
struct ProbabilityParams {
  bool enabled = false;    ///< off: no sigmoids, no extra solves
  int folds = 5;           ///< LIBSVM's internal cross-validation (fixed at 5 there)
  std::uint64_t seed = 0;  ///< of the folds (task t: derive_seed(seed, t))

  /// @throws std::invalid_argument for folds < 2.
  void validate() const;
  bool operator==(const ProbabilityParams&) const = default;
};

/// All binary machines of a multi-class SVM, over the union of their support vectors.
struct DualModel {
  std::vector<BinaryTask> tasks;
  std::vector<int> support;      ///< ascending training indices with a non-zero coefficient in some task
  kernels::RowMatrixXd coef;     ///< support.size() x tasks.size(): y_i alpha_i of each task
  Eigen::VectorXd bias;          ///< per task
  std::vector<SmoStats> stats;   ///< per task
  /// Per task: P(positive | f) = 1 / (1 + exp(A f + B)); empty without probability output.
  std::vector<Sigmoid> sigmoids;
};

/// Trains every task of `multiclass.strategy` (in parallel over tasks), and
/// with `probability.enabled` fits each task's sigmoid (see the file comment).
/// Labels are 0..num_classes-1 and every class must occur.
/// Progress: one step per finished task; Cancelled propagates.
/// @throws std::invalid_argument for bad labels or parameters.
DualModel train_dual(const KernelSource& source, const std::vector<int>& labels, int num_classes, double C,
                     const SmoParams& smo, const MulticlassParams& multiclass, Progress& progress = no_progress(),
                     const ProbabilityParams& probability = {});

/// The sigmoid of one binary problem as LIBSVM's svm_binary_svc_probability:
/// held-out decision values of a `probability.folds`-fold cross-validation
/// on the samples `subset` (indices into `source`, labels `y` +1 / -1,
/// bounds `C`), folds from probability_folds(subset.size(), folds, seed);
/// a fold whose training part holds one label only gives its held-out
/// samples the value +1 or -1 (0 if empty), as LIBSVM. Then sigmoid_train.
/// @throws std::invalid_argument for sizes that differ; as solve_smo.
Sigmoid fit_task_sigmoid(const KernelSource& source, const std::vector<int>& subset, const std::vector<std::int8_t>& y,
                         const std::vector<double>& C, const SmoParams& smo, int folds, std::uint64_t seed,
                         const std::function<void()>& poll = {});

}  // namespace centrist::classifiers
