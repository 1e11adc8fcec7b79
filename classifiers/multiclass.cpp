#include "classifiers/multiclass.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "core/enum_names.hpp"
#include "core/random.hpp"

namespace centrist::classifiers {

CENTRIST_ENUM_NAMES(MulticlassStrategy, multiclass_strategy_from_string, "multi-class strategy",
                    {MulticlassStrategy::one_vs_rest, "one-vs-rest"}, {MulticlassStrategy::one_vs_one, "one-vs-one"})

void MulticlassParams::validate() const {
  for (double w : class_weights) {
    if (!(std::isfinite(w) && w > 0.0)) {
      throw std::invalid_argument("MulticlassParams: class weights must be finite and > 0, got " + std::to_string(w));
    }
  }
}

std::vector<double> MulticlassParams::weights(const std::vector<int>& labels, int num_classes) const {
  validate();
  if (!class_weights.empty() && class_weights.size() != static_cast<std::size_t>(num_classes)) {
    throw std::invalid_argument("MulticlassParams: " + std::to_string(class_weights.size()) + " class weights for " +
                                std::to_string(num_classes) + " classes");
  }
  std::vector<double> w = class_weights.empty() ? std::vector<double>(static_cast<std::size_t>(num_classes), 1.0)
                                                : class_weights;
  if (balanced) {
    std::vector<std::size_t> count(static_cast<std::size_t>(num_classes), 0);
    for (int l : labels) ++count[static_cast<std::size_t>(l)];
    for (std::size_t c = 0; c < w.size(); ++c) {
      if (count[c] > 0) {
        w[c] *= static_cast<double>(labels.size()) / (static_cast<double>(num_classes) * static_cast<double>(count[c]));
      }
    }
  }
  return w;
}

std::vector<BinaryTask> binary_tasks(MulticlassStrategy strategy, int num_classes) {
  if (num_classes < 2) throw std::invalid_argument("binary_tasks: need at least 2 classes, got " + std::to_string(num_classes));
  if (num_classes == 2) return {BinaryTask{0, 1}};
  std::vector<BinaryTask> tasks;
  if (strategy == MulticlassStrategy::one_vs_rest) {
    for (int c = 0; c < num_classes; ++c) tasks.push_back({c, -1});
  } else {
    for (int a = 0; a < num_classes; ++a)
      for (int b = a + 1; b < num_classes; ++b) tasks.push_back({a, b});
  }
  return tasks;
}

void combine_decisions(const std::vector<BinaryTask>& tasks, const double* decision, int num_classes,
                       float* scores) noexcept {
  std::fill(scores, scores + num_classes, 0.0f);
  if (tasks.size() == 1 && num_classes == 2) {
    scores[0] = static_cast<float>(decision[0]);
    scores[1] = static_cast<float>(-decision[0]);
    return;
  }
  for (std::size_t t = 0; t < tasks.size(); ++t) {
    if (tasks[t].negative < 0) {
      scores[tasks[t].positive] = static_cast<float>(decision[t]);
    } else {
      scores[decision[t] > 0.0 ? tasks[t].positive : tasks[t].negative] += 1.0f;
    }
  }
}

KernelSource::KernelSource(const kernels::RowMatrixXf& gram)
    : n_(static_cast<std::size_t>(gram.rows())), gram_(&gram) {
  if (gram.rows() != gram.cols()) throw std::invalid_argument("KernelSource: the Gram matrix is not square");
}

KernelSource::KernelSource(std::size_t n, RowFunction row, std::vector<float> diagonal,
                           std::size_t cache_bytes_per_problem)
    : n_(n), row_(std::move(row)), diagonal_(std::move(diagonal)), cache_bytes_(cache_bytes_per_problem) {
  if (!row_) throw std::invalid_argument("KernelSource: no row function");
  if (diagonal_.size() != n_) throw std::invalid_argument("KernelSource: diagonal size differs from n");
}

void ProbabilityParams::validate() const {
  if (folds < 2) throw std::invalid_argument("ProbabilityParams: folds must be >= 2, got " + std::to_string(folds));
}

void KernelSource::values(std::size_t i, const std::vector<int>& subset, float* out) const {
  if (gram_ != nullptr) {
    const float* row = gram_->row(static_cast<Eigen::Index>(i)).data();
    for (std::size_t t = 0; t < subset.size(); ++t) out[t] = row[subset[t]];
    return;
  }
  row_(i, subset, out);
}

namespace {

// A dense square matrix owned together with its rows view.
class OwnedDenseRows final : public KernelRows {
 public:
  explicit OwnedDenseRows(kernels::RowMatrixXf K) : K_(std::move(K)), rows_(K_) {}
  std::size_t size() const noexcept override { return rows_.size(); }
  float diagonal(std::size_t i) const noexcept override { return rows_.diagonal(i); }
  const float* row(std::size_t i) noexcept override { return rows_.row(i); }

 private:
  kernels::RowMatrixXf K_;
  DenseKernelRows rows_;
};

}  // namespace

std::unique_ptr<KernelRows> KernelSource::rows_for(const std::vector<int>& subset) const {
  const std::size_t m = subset.size();
  const bool all = (m == n_);  // subsets are ascending, so all == identity
  if (gram_ != nullptr) {
    if (all) return std::make_unique<DenseKernelRows>(*gram_);
    kernels::RowMatrixXf K(static_cast<Eigen::Index>(m), static_cast<Eigen::Index>(m));
    for (std::size_t a = 0; a < m; ++a)
      for (std::size_t b = 0; b < m; ++b) K(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b)) = (*gram_)(subset[a], subset[b]);
    return std::make_unique<OwnedDenseRows>(std::move(K));
  }
  std::vector<float> diag(m);
  for (std::size_t a = 0; a < m; ++a) diag[a] = diagonal_[static_cast<std::size_t>(subset[a])];
  auto compute = [this, subset](std::size_t i, float* out) { row_(static_cast<std::size_t>(subset[i]), subset, out); };
  return std::make_unique<CachedKernelRows>(m, std::move(compute), std::move(diag), cache_bytes_);
}

Sigmoid fit_task_sigmoid(const KernelSource& source, const std::vector<int>& subset, const std::vector<std::int8_t>& y,
                         const std::vector<double>& C, const SmoParams& smo, int folds, std::uint64_t seed,
                         const std::function<void()>& poll) {
  const std::size_t m = subset.size();
  if (y.size() != m || C.size() != m) throw std::invalid_argument("fit_task_sigmoid: subset, labels and C differ in size");
  const std::vector<int> fold = probability_folds(m, folds, seed);
  std::vector<double> decision(m, 0.0);
  std::vector<int> train, train_pos, held, support;
  std::vector<std::int8_t> ty;
  std::vector<double> tC, coef;
  std::vector<float> k;
  for (int f = 0; f < folds; ++f) {
    train.clear();
    train_pos.clear();
    held.clear();
    ty.clear();
    tC.clear();
    for (std::size_t a = 0; a < m; ++a) {
      if (fold[a] == f) {
        held.push_back(static_cast<int>(a));
      } else {
        train.push_back(subset[a]);
        train_pos.push_back(static_cast<int>(a));
        ty.push_back(y[a]);
        tC.push_back(C[a]);
      }
    }
    if (held.empty()) continue;
    const auto positives = static_cast<std::size_t>(std::count(ty.begin(), ty.end(), std::int8_t{1}));
    if (positives == 0 || positives == ty.size()) {
      // One label (or none) to train on: LIBSVM's constant decision values.
      const double v = ty.empty() ? 0.0 : (positives > 0 ? 1.0 : -1.0);
      for (int h : held) decision[static_cast<std::size_t>(h)] = v;
      continue;
    }
    const std::unique_ptr<KernelRows> rows = source.rows_for(train);
    const SmoResult r = solve_smo(*rows, ty, tC, smo, poll);
    support.clear();
    coef.clear();
    for (std::size_t a = 0; a < train.size(); ++a) {
      if (r.alpha[a] != 0.0) {
        support.push_back(train[a]);
        coef.push_back(r.alpha[a] * ty[a]);
      }
    }
    k.resize(support.size());
    for (int h : held) {
      source.values(static_cast<std::size_t>(subset[static_cast<std::size_t>(h)]), support, k.data());
      double v = 0.0;
      for (std::size_t s = 0; s < support.size(); ++s) v += coef[s] * k[s];
      decision[static_cast<std::size_t>(h)] = v + r.bias;
    }
  }
  std::vector<int> labels(y.begin(), y.end());
  return sigmoid_train(decision, labels);
}

DualModel train_dual(const KernelSource& source, const std::vector<int>& labels, int num_classes, double C,
                     const SmoParams& smo, const MulticlassParams& multiclass, Progress& progress,
                     const ProbabilityParams& probability) {
  smo.validate();
  probability.validate();
  if (!(std::isfinite(C) && C > 0.0)) throw std::invalid_argument("train_dual: C must be finite and > 0, got " + std::to_string(C));
  if (labels.size() != source.size()) {
    throw std::invalid_argument("train_dual: " + std::to_string(labels.size()) + " labels for " +
                                std::to_string(source.size()) + " samples");
  }
  std::vector<std::size_t> count(static_cast<std::size_t>(std::max(num_classes, 0)), 0);
  for (int l : labels) {
    if (l < 0 || l >= num_classes) throw std::invalid_argument("train_dual: label " + std::to_string(l) + " out of range");
    ++count[static_cast<std::size_t>(l)];
  }
  for (std::size_t c = 0; c < count.size(); ++c) {
    if (count[c] == 0) throw std::invalid_argument("train_dual: class " + std::to_string(c) + " has no sample");
  }
  const std::vector<double> weight = multiclass.weights(labels, num_classes);

  DualModel dual;
  dual.tasks = binary_tasks(multiclass.strategy, num_classes);
  const std::size_t T = dual.tasks.size();
  std::vector<std::vector<int>> subsets(T);
  std::vector<SmoResult> results(T);
  if (probability.enabled) dual.sigmoids.resize(T);
  ProgressTask task(progress, "training " + std::to_string(T) + " binary SVMs", T);
  const auto poll = [&progress] { progress.advance(0); };
  std::function<void()> poll_fn = poll;

  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, T, 1), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t t = r.begin(); t < r.end(); ++t) {
      const BinaryTask bt = dual.tasks[t];
      std::vector<int>& subset = subsets[t];
      std::vector<std::int8_t> y;
      std::vector<double> Ci;
      for (std::size_t i = 0; i < labels.size(); ++i) {
        const int l = labels[i];
        if (bt.negative >= 0 && l != bt.positive && l != bt.negative) continue;
        subset.push_back(static_cast<int>(i));
        y.push_back(l == bt.positive ? 1 : -1);
        Ci.push_back(C * weight[static_cast<std::size_t>(l)]);
      }
      const std::unique_ptr<KernelRows> rows = source.rows_for(subset);
      results[t] = solve_smo(*rows, y, Ci, smo, poll_fn);
      // Store y_i alpha_i in place of alpha_i.
      for (std::size_t a = 0; a < y.size(); ++a) results[t].alpha[a] *= y[a];
      if (probability.enabled) {
        dual.sigmoids[t] = fit_task_sigmoid(source, subset, y, Ci, smo, probability.folds,
                                            core::derive_seed(probability.seed, t), poll_fn);
      }
      task.advance();
    }
  });

  std::vector<char> is_support(labels.size(), 0);
  for (std::size_t t = 0; t < T; ++t)
    for (std::size_t a = 0; a < subsets[t].size(); ++a)
      if (results[t].alpha[a] != 0.0) is_support[static_cast<std::size_t>(subsets[t][a])] = 1;
  std::vector<int> position(labels.size(), -1);
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (is_support[i]) {
      position[i] = static_cast<int>(dual.support.size());
      dual.support.push_back(static_cast<int>(i));
    }
  }
  dual.coef = kernels::RowMatrixXd::Zero(static_cast<Eigen::Index>(dual.support.size()), static_cast<Eigen::Index>(T));
  dual.bias.resize(static_cast<Eigen::Index>(T));
  for (std::size_t t = 0; t < T; ++t) {
    for (std::size_t a = 0; a < subsets[t].size(); ++a) {
      const double c = results[t].alpha[a];
      if (c != 0.0) dual.coef(position[static_cast<std::size_t>(subsets[t][a])], static_cast<Eigen::Index>(t)) = c;
    }
    dual.bias(static_cast<Eigen::Index>(t)) = results[t].bias;
    dual.stats.push_back(results[t].stats);
  }
  return dual;
}

}  // namespace centrist::classifiers
