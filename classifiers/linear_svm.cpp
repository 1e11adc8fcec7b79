#include "classifiers/linear_svm.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "core/random.hpp"

namespace centrist::classifiers {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double dot_row(const std::vector<double>& w, const float* x, std::size_t d) noexcept {
  double s = 0.0;
  for (std::size_t j = 0; j < d; ++j) s += w[j] * static_cast<double>(x[j]);
  return s;
}

}  // namespace

std::string to_string(LinearLoss loss) { return loss == LinearLoss::hinge ? "hinge" : "squared-hinge"; }

LinearLoss linear_loss_from_string(std::string_view name) {
  if (name == "hinge") return LinearLoss::hinge;
  if (name == "squared-hinge") return LinearLoss::squared_hinge;
  throw std::invalid_argument("linear_loss_from_string: unknown loss '" + std::string(name) +
                              "' (expected hinge or squared-hinge)");
}

void LinearSvmParams::validate() const {
  if (!(std::isfinite(C) && C > 0.0)) throw std::invalid_argument("LinearSvmParams: C must be finite and > 0, got " + std::to_string(C));
  if (!(std::isfinite(tolerance) && tolerance > 0.0)) throw std::invalid_argument("LinearSvmParams: tolerance must be finite and > 0");
  if (max_epochs < 1) throw std::invalid_argument("LinearSvmParams: max_epochs must be >= 1");
  if (!std::isfinite(bias)) throw std::invalid_argument("LinearSvmParams: bias must be finite");
  multiclass.validate();
}

LinearDcdResult solve_linear_dcd(const RowsRef& X, const std::vector<int>& subset, const std::vector<std::int8_t>& y,
                                 const std::vector<double>& C, const LinearSvmParams& params, std::uint64_t seed) {
  const std::size_t l = subset.size();
  if (y.size() != l || C.size() != l) throw std::invalid_argument("solve_linear_dcd: subset, labels and bounds differ in size");
  const auto d = static_cast<std::size_t>(X.cols());
  const bool has_bias = params.bias > 0.0;
  const double B = has_bias ? params.bias : 0.0;
  const bool hinge = params.loss == LinearLoss::hinge;

  LinearDcdResult r;
  r.w.assign(d + 1, 0.0);
  r.alpha.assign(l, 0.0);
  std::vector<double> diag(l), upper(l), QD(l);
  for (std::size_t i = 0; i < l; ++i) {
    diag[i] = hinge ? 0.0 : 0.5 / C[i];
    upper[i] = hinge ? C[i] : kInf;
    const float* xi = X.row(subset[i]).data();
    double sq = 0.0;
    for (std::size_t j = 0; j < d; ++j) sq += static_cast<double>(xi[j]) * xi[j];
    QD[i] = diag[i] + sq + B * B;
  }
  std::vector<std::size_t> index(l);
  for (std::size_t i = 0; i < l; ++i) index[i] = i;
  std::size_t active = l;
  double PGmax_old = kInf, PGmin_old = -kInf;
  core::Rng rng(seed);
  int epoch = 0;
  while (epoch < params.max_epochs) {
    double PGmax_new = -kInf, PGmin_new = kInf;
    for (std::size_t i = 0; i < active; ++i) std::swap(index[i], index[i + rng.below(active - i)]);
    for (std::size_t s = 0; s < active; ++s) {
      const std::size_t i = index[s];
      const float* xi = X.row(subset[i]).data();
      const double yi = y[i];
      double& a = r.alpha[i];
      const double G = yi * (dot_row(r.w, xi, d) + r.w[d] * B) - 1.0 + diag[i] * a;
      double PG = 0.0;
      if (a == 0.0) {
        if (G > PGmax_old) {
          std::swap(index[s], index[--active]);
          --s;
          continue;
        }
        if (G < 0.0) PG = G;
      } else if (a == upper[i]) {
        if (G < PGmin_old) {
          std::swap(index[s], index[--active]);
          --s;
          continue;
        }
        if (G > 0.0) PG = G;
      } else {
        PG = G;
      }
      PGmax_new = std::max(PGmax_new, PG);
      PGmin_new = std::min(PGmin_new, PG);
      if (std::abs(PG) > 1e-12) {
        const double old = a;
        a = std::min(std::max(a - G / QD[i], 0.0), upper[i]);
        const double delta = (a - old) * yi;
        for (std::size_t j = 0; j < d; ++j) r.w[j] += delta * static_cast<double>(xi[j]);
        r.w[d] += delta * B;
      }
    }
    ++epoch;
    if (PGmax_new - PGmin_new <= params.tolerance) {
      if (active == l) {
        r.converged = true;
        break;
      }
      active = l;
      PGmax_old = kInf;
      PGmin_old = -kInf;
      continue;
    }
    PGmax_old = PGmax_new <= 0.0 ? kInf : PGmax_new;
    PGmin_old = PGmin_new >= 0.0 ? -kInf : PGmin_new;
  }
  r.epochs = epoch;
  return r;
}

LinearSvm::LinearSvm(LinearSvmParams params) : params_(std::move(params)) { params_.validate(); }

void LinearSvm::do_train(const RowsRef& X_in, const std::vector<int>& labels, int num_classes, Progress& progress) {
  params_.validate();
  RowMatrixXf scaled;
  if (params_.scaling == FeatureScaling::unit_range) {
    scaler_ = FeatureScaler::fit(X_in);
    scaled = scaler_.transform(X_in);
  } else {
    scaler_ = FeatureScaler();
  }
  const RowsRef X = params_.scaling == FeatureScaling::unit_range ? RowsRef(scaled) : X_in;
  const std::vector<double> weight = params_.multiclass.weights(labels, num_classes);
  tasks_ = binary_tasks(params_.multiclass.strategy, num_classes);
  const std::size_t T = tasks_.size();
  const auto d = static_cast<Eigen::Index>(X.cols());
  weights_ = RowMatrixXd::Zero(static_cast<Eigen::Index>(T), d + 1);
  epochs_.assign(T, 0);
  ProgressTask task(progress, "training " + std::to_string(T) + " linear SVMs", T);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, T, 1), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t t = r.begin(); t < r.end(); ++t) {
      const BinaryTask bt = tasks_[t];
      std::vector<int> subset;
      std::vector<std::int8_t> y;
      std::vector<double> Ci;
      for (std::size_t i = 0; i < labels.size(); ++i) {
        const int l = labels[i];
        if (bt.negative >= 0 && l != bt.positive && l != bt.negative) continue;
        subset.push_back(static_cast<int>(i));
        y.push_back(l == bt.positive ? 1 : -1);
        Ci.push_back(params_.C * weight[static_cast<std::size_t>(l)]);
      }
      const LinearDcdResult res = solve_linear_dcd(X, subset, y, Ci, params_, core::derive_seed(params_.seed, t));
      const auto ti = static_cast<Eigen::Index>(t);
      for (Eigen::Index j = 0; j < d; ++j) weights_(ti, j) = res.w[static_cast<std::size_t>(j)];
      weights_(ti, d) = res.w[static_cast<std::size_t>(d)] * (params_.bias > 0.0 ? params_.bias : 0.0);
      epochs_[t] = res.epochs;
      task.advance();
    }
  });
}

void LinearSvm::check_loaded() const {
  const auto bad = [](const std::string& what) { throw std::runtime_error("LinearSvm archive: " + what); };
  params_.validate();
  if (tasks_ != binary_tasks(params_.multiclass.strategy, num_classes_)) bad("binary tasks do not match the classes");
  if (static_cast<std::size_t>(weights_.rows()) != tasks_.size() || weights_.cols() != dimension_ + 1) bad("weights of the wrong shape");
  if (epochs_.size() != tasks_.size()) bad("epochs of the wrong size");
  if (params_.scaling == FeatureScaling::unit_range && scaler_.dimension() != static_cast<std::size_t>(dimension_)) {
    bad("scaler of another dimension");
  }
}

void LinearSvm::compute_decisions(const float* x, double* out) const {
  const auto d = static_cast<std::size_t>(dimension_);
  std::vector<float> xs;
  const float* q = x;
  if (params_.scaling == FeatureScaling::unit_range) {
    xs.resize(d);
    scaler_.transform(x, xs.data());
    q = xs.data();
  }
  for (std::size_t t = 0; t < tasks_.size(); ++t) {
    const double* w = weights_.row(static_cast<Eigen::Index>(t)).data();
    double f = w[d];
    for (std::size_t j = 0; j < d; ++j) f += w[j] * static_cast<double>(q[j]);
    out[t] = f;
  }
}

void LinearSvm::decisions(const float* x, double* out) const {
  require_trained("LinearSvm::decisions");
  compute_decisions(x, out);
}

void LinearSvm::do_scores(const float* x, float* out) const {
  std::vector<double> decision(tasks_.size());
  compute_decisions(x, decision.data());
  combine_decisions(tasks_, decision.data(), num_classes_, out);
}

}  // namespace centrist::classifiers
