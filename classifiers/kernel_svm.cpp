#include "classifiers/kernel_svm.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include <tbb/info.h>

#include "classifiers/block_scoring.hpp"
#include "core/memory.hpp"
#include "kernels/kernel_matrix.hpp"

namespace centrist::classifiers {

void KernelSvmParams::validate() const {
  kernel.validate();
  if (!(std::isfinite(C) && C > 0.0)) throw std::invalid_argument("KernelSvmParams: C must be finite and > 0, got " + std::to_string(C));
  if (!(std::isfinite(cache_mb) && cache_mb > 0.0)) throw std::invalid_argument("KernelSvmParams: cache_mb must be finite and > 0");
  solver.validate();
  multiclass.validate();
  if (probability && multiclass.strategy != MulticlassStrategy::one_vs_one) {
    throw std::invalid_argument(
        "KernelSvmParams: probability output is implemented for the one-vs-one strategy only (LIBSVM's -b 1); "
        "set multiclass.strategy to one-vs-one");
  }
}

void KernelSvm::do_train(const RowsRef& X_in, const std::vector<int>& labels, int num_classes, Progress& progress) {
  params_.validate();
  RowMatrixXf scaled;
  const RowsRef X = scale_for_training(params_.scaling, X_in, scaler_, scaled);
  const auto n = static_cast<std::size_t>(X.rows());
  const auto d = static_cast<std::size_t>(X.cols());
  const double budget = params_.cache_mb * 1024.0 * 1024.0;

  RowMatrixXf gram;
  std::optional<KernelSource> source;
  if (static_cast<double>(n) * static_cast<double>(n) * sizeof(float) <= budget) {
    core::require_memory("KernelSvm: " + to_string(params_.kernel.kind) + " kernel matrix", n, n, sizeof(float));
    ProgressTask task(progress, to_string(params_.kernel.kind) + " kernel matrix", 0);
    gram = kernels::gram_matrix(params_.kernel, X);
    source.emplace(gram);
  } else {
    std::vector<float> diagonal(n);
    for (std::size_t i = 0; i < n; ++i) {
      const float* xi = X.row(static_cast<Eigen::Index>(i)).data();
      diagonal[i] = kernels::kernel_value(params_.kernel, xi, xi, d);
    }
    const kernels::KernelParams kp = params_.kernel;
    auto row = [&X, kp, d](std::size_t i, const std::vector<int>& subset, float* out) {
      const float* xi = X.row(static_cast<Eigen::Index>(i)).data();
      for (std::size_t t = 0; t < subset.size(); ++t) out[t] = kernels::kernel_value(kp, xi, X.row(subset[t]).data(), d);
    };
    const auto workers = static_cast<double>(std::max(1, tbb::info::default_concurrency()));
    source.emplace(n, std::move(row), std::move(diagonal), static_cast<std::size_t>(budget / workers));
  }
  ProbabilityParams probability;
  probability.enabled = params_.probability;
  probability.seed = params_.probability_seed;
  DualModel dual =
      train_dual(*source, labels, num_classes, params_.C, params_.solver, params_.multiclass, progress, probability);
  tasks_ = std::move(dual.tasks);
  support_.resize(static_cast<Eigen::Index>(dual.support.size()), X.cols());
  for (std::size_t s = 0; s < dual.support.size(); ++s) support_.row(static_cast<Eigen::Index>(s)) = X.row(dual.support[s]);
  coef_ = std::move(dual.coef);
  bias_ = std::move(dual.bias);
  stats_ = std::move(dual.stats);
  sigmoids_ = std::move(dual.sigmoids);
}

void KernelSvm::rebuild() const {
  const auto bad = [](const std::string& what) { throw std::runtime_error(std::string(kName) + " archive: " + what); };
  params_.validate();
  check_tasks(params_.multiclass.strategy, kName);
  if (support_.cols() != dimension_ && support_.rows() > 0) bad("support vectors of another dimension");
  if (coef_.rows() != support_.rows() || static_cast<std::size_t>(coef_.cols()) != tasks_.size()) bad("coefficients of the wrong shape");
  if (static_cast<std::size_t>(bias_.size()) != tasks_.size()) bad("bias of the wrong size");
  if (params_.scaling == FeatureScaling::unit_range && scaler_.dimension() != static_cast<std::size_t>(dimension_)) {
    bad("scaler of another dimension");
  }
  if (params_.probability) {
    if (sigmoids_.size() != tasks_.size()) bad("a sigmoid per task expected with probability output");
    for (const Sigmoid& s : sigmoids_) {
      if (!std::isfinite(s.A) || !std::isfinite(s.B)) bad("a sigmoid parameter is not finite");
    }
  } else if (!sigmoids_.empty()) {
    bad("sigmoids without probability output");
  }
}

void KernelSvm::compute_decisions(const float* x, double* out) const {
  std::vector<float> xs;
  const float* q = scale_query(params_.scaling, scaler_, x, xs);
  std::vector<float> k(static_cast<std::size_t>(support_.rows()));
  if (!k.empty()) kernels::kernel_row(params_.kernel, q, support_, k.data());
  decisions_from_kernel_row(k.data(), out);
}

void KernelSvm::decisions_from_kernel_row(const float* k, double* out) const {
  // Support vectors outer, tasks inner: the coefficient rows are contiguous
  // and each task's sum still adds its terms in support-vector order.
  const std::size_t T = tasks_.size();
  std::fill(out, out + T, 0.0);
  for (Eigen::Index s = 0; s < support_.rows(); ++s) {
    const double* c = coef_.row(s).data();
    const double ks = k[s];
    for (std::size_t t = 0; t < T; ++t) out[t] += c[t] * ks;
  }
  for (std::size_t t = 0; t < T; ++t) out[t] += bias_(static_cast<Eigen::Index>(t));
}

void KernelSvm::compute_probabilities(const double* decision, double* out) const {
  const auto k = static_cast<std::size_t>(num_classes_);
  const auto pairwise = [&](std::size_t t) {
    return std::clamp(sigmoid_predict(decision[t], sigmoids_[t]), kMinPairwiseProbability, 1.0 - kMinPairwiseProbability);
  };
  if (k == 2) {
    out[0] = pairwise(0);
    out[1] = 1.0 - out[0];
    return;
  }
  RowMatrixXd R = RowMatrixXd::Zero(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(k));
  for (std::size_t t = 0; t < tasks_.size(); ++t) {
    const double r = pairwise(t);
    R(tasks_[t].positive, tasks_[t].negative) = r;
    R(tasks_[t].negative, tasks_[t].positive) = 1.0 - r;
  }
  const std::vector<double> p = couple_pairwise(R);
  std::copy(p.begin(), p.end(), out);
}

void KernelSvm::probabilities(const float* x, double* out) const {
  require_trained("KernelSvm::probabilities");
  if (!params_.probability) throw std::logic_error("KernelSvm::probabilities: the model was trained without probability output");
  std::vector<double> decision(tasks_.size());
  compute_decisions(x, decision.data());
  compute_probabilities(decision.data(), out);
}

void KernelSvm::scores_from_decisions(const double* decision, float* out) const {
  if (params_.probability) {
    std::vector<double> p(static_cast<std::size_t>(num_classes_));
    compute_probabilities(decision, p.data());
    for (std::size_t c = 0; c < p.size(); ++c) out[c] = static_cast<float>(p[c]);
    return;
  }
  TaskClassifier::scores_from_decisions(decision, out);
}

void KernelSvm::do_scores_block(const RowsRef& X, Eigen::Index begin, Eigen::Index end, float* out) const {
  const Eigen::Index rows = end - begin;
  const RowMatrixXf Q = detail::scaled_rows(X, begin, end, params_.scaling, scaler_);
  // Per row, kernel_row streamed every support vector: the prediction was
  // bound by memory bandwidth. Same kernel values, tile by tile.
  const RowMatrixXf K = detail::tiled_matrix(rows, support_.rows(), [&](Eigen::Index r, Eigen::Index j0, Eigen::Index j1, float* row) {
    kernels::kernel_row_range(params_.kernel, Q.row(r).data(), support_, static_cast<std::size_t>(j0),
                              static_cast<std::size_t>(j1), row);
  });
  std::vector<double> decision(tasks_.size());
  for (Eigen::Index r = 0; r < rows; ++r) {
    decisions_from_kernel_row(K.row(r).data(), decision.data());
    scores_from_decisions(decision.data(), out + r * num_classes_);
  }
}

}  // namespace centrist::classifiers
