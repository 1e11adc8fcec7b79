#include "classifiers/linear_svm.hpp"

#include <cmath>

#include "core/enum_names.hpp"
#include "core/random.hpp"

namespace centrist::classifiers {

CENTRIST_ENUM_NAMES(LinearLoss, linear_loss_from_string, "linear SVM loss",
                    {LinearLoss::hinge, "hinge"}, {LinearLoss::squared_hinge, "squared-hinge"})

void LinearSvmParams::validate() const {
  if (!(std::isfinite(C) && C > 0.0)) throw std::invalid_argument("LinearSvmParams: C must be finite and > 0, got " + std::to_string(C));
  if (!(std::isfinite(tolerance) && tolerance > 0.0)) throw std::invalid_argument("LinearSvmParams: tolerance must be finite and > 0");
  if (max_epochs < 1) throw std::invalid_argument("LinearSvmParams: max_epochs must be >= 1");
  if (!std::isfinite(bias)) throw std::invalid_argument("LinearSvmParams: bias must be finite");
  multiclass.validate();
}

DcdSettings dcd_settings(const LinearSvmParams& params) noexcept {
  return DcdSettings{params.loss == LinearLoss::hinge, params.tolerance, params.max_epochs, params.bias};
}

LinearDcdResult solve_linear_dcd(const RowsRef& X, const std::vector<int>& subset, const std::vector<std::int8_t>& y,
                                 const std::vector<double>& C, const LinearSvmParams& params, std::uint64_t seed) {
  if (y.size() != subset.size() || C.size() != subset.size()) {
    throw std::invalid_argument("solve_linear_dcd: subset, labels and bounds differ in size");
  }
  DenseDcdRows rows(X, subset);
  return dual_coordinate_descent(rows, y, C, dcd_settings(params), seed);
}

void LinearSvm::do_train(const RowsRef& X_in, const std::vector<int>& labels, int num_classes, Progress& progress) {
  params_.validate();
  RowMatrixXf scaled;
  const RowsRef X = scale_for_training(params_.scaling, X_in, scaler_, scaled);
  const std::vector<double> weight = params_.multiclass.weights(labels, num_classes);
  tasks_ = binary_tasks(params_.multiclass.strategy, num_classes);
  const std::size_t T = tasks_.size();
  const auto d = static_cast<Eigen::Index>(X.cols());
  weights_ = RowMatrixXd::Zero(static_cast<Eigen::Index>(T), d + 1);
  epochs_.assign(T, 0);
  ProgressTask task(progress, "training " + std::to_string(T) + " linear SVMs", T);
  const std::vector<LinearDcdResult> results =
      solve_binary_tasks(tasks_, labels, params_.C, weight, task, [&](std::size_t t, const BinaryProblem& p) {
        return solve_linear_dcd(X, p.subset, p.y, p.C, params_, core::derive_seed(params_.seed, t));
      });
  for (std::size_t t = 0; t < T; ++t) {
    const auto ti = static_cast<Eigen::Index>(t);
    const LinearDcdResult& res = results[t];
    for (Eigen::Index j = 0; j < d; ++j) weights_(ti, j) = res.w[static_cast<std::size_t>(j)];
    weights_(ti, d) = res.w[static_cast<std::size_t>(d)] * (params_.bias > 0.0 ? params_.bias : 0.0);
    epochs_[t] = res.epochs;
  }
}

void LinearSvm::rebuild() const {
  const auto bad = [](const std::string& what) { throw std::runtime_error(std::string(kName) + " archive: " + what); };
  params_.validate();
  check_tasks(params_.multiclass.strategy, kName);
  if (static_cast<std::size_t>(weights_.rows()) != tasks_.size() || weights_.cols() != dimension_ + 1) bad("weights of the wrong shape");
  if (epochs_.size() != tasks_.size()) bad("epochs of the wrong size");
  if (params_.scaling == FeatureScaling::unit_range && scaler_.dimension() != static_cast<std::size_t>(dimension_)) {
    bad("scaler of another dimension");
  }
}

void LinearSvm::compute_decisions(const float* x, double* out) const {
  const auto d = static_cast<std::size_t>(dimension_);
  std::vector<float> xs;
  const float* q = scale_query(params_.scaling, scaler_, x, xs);
  for (std::size_t t = 0; t < tasks_.size(); ++t) {
    const double* w = weights_.row(static_cast<Eigen::Index>(t)).data();
    double f = w[d];
    for (std::size_t j = 0; j < d; ++j) f += w[j] * static_cast<double>(q[j]);
    out[t] = f;
  }
}

}  // namespace centrist::classifiers
