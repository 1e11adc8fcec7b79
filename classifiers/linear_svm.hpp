// Linear SVM trained by dual coordinate descent (Hsieh, Chang, Lin, Keerthi
// & Sundararajan, "A dual coordinate descent method for large-scale linear
// SVM", ICML 2008; LIBLINEAR's solve_l2r_l1l2_svc with its shrinking), the
// fast-testing classifier of Wu & Rehg (section V: C = 2^-5 on spatial PACT
// scaled to [-1, 1]).
//
//   LinearSvm svm(LinearSvmParams{});                 // C = 2^-5, hinge loss, svm-scale
//   svm.train(X, labels, 15);
//   int c = svm.predict(x);                           // O(d T)
//
// Problem (per binary task, labels y_i = +-1, bias as a constant feature B
// appended to every sample, as LIBLINEAR's -B):
//   min_w 1/2 |w|^2 + sum_i C_i xi_i   (hinge: xi = max(0, 1 - y w.x);
//   squared hinge: xi^2). The dual is solved one coordinate at a time in a
// random order per epoch (from `seed`, one stream per task: independent of
// threads), until the projected-gradient gap is below `tolerance`.
// Cost: O(nnz) per epoch; typically tens of epochs. Memory: the weights,
// T x (d + 1) doubles, and O(n) per running task.
// Serialisable (BOOST_CLASS_VERSION 0).
#pragma once

#include <cstdint>
#include <stdexcept>
#include <utility>
#include <vector>

#include <boost/serialization/nvp.hpp>
#include <boost/serialization/split_member.hpp>
#include <boost/serialization/vector.hpp>
#include <boost/serialization/version.hpp>

#include "classifiers/archive.hpp"
#include "classifiers/concrete_classifier.hpp"
#include "classifiers/task_classifier.hpp"
#include "classifiers/dual_coordinate_descent.hpp"
#include "classifiers/feature_scaler.hpp"
#include "classifiers/multiclass.hpp"

namespace centrist::classifiers {

enum class LinearLoss {
  hinge,          ///< L1 loss, as LIBSVM's linear kernel (where C = 2^-5 comes from)
  squared_hinge,  ///< L2 loss, LIBLINEAR's default
};
/// "hinge", "squared-hinge".
std::string to_string(LinearLoss loss);
/// @throws std::invalid_argument for another name.
LinearLoss linear_loss_from_string(std::string_view name);

struct LinearSvmParams {
  double C = 0x1p-5;                      ///< Wu & Rehg: C = 2^-5 for the linear SVM
  LinearLoss loss = LinearLoss::hinge;    ///< the loss of LIBSVM's C-SVC
  double tolerance = 0.1;                 ///< LIBLINEAR's default for its dual solvers
  int max_epochs = 1000;                  ///< LIBLINEAR's max_iter
  /// Constant feature appended to every sample (LIBLINEAR -B); <= 0: no bias.
  /// Our choice 1: without a bias, [-1, 1]-scaled features lose accuracy.
  double bias = 1.0;
  FeatureScaling scaling = FeatureScaling::unit_range;  ///< svm-scale (SPEC 3)
  MulticlassParams multiclass;            ///< one-vs-rest
  std::uint64_t seed = 1;                 ///< order of the coordinate updates

  /// @throws std::invalid_argument for C, tolerance not finite and > 0,
  ///         max_epochs < 1, a non-finite bias, bad multiclass parameters.
  void validate() const;
  bool operator==(const LinearSvmParams&) const = default;
};

/// The solver settings of `params` (loss, tolerance, epochs, bias).
DcdSettings dcd_settings(const LinearSvmParams& params) noexcept;

/// Dual coordinate descent (dual_coordinate_descent.hpp) on the rows `subset` of X with labels y (+-1) and
/// per-sample bounds C (hinge) or penalties (squared hinge).
/// @throws std::invalid_argument for mismatched sizes.
LinearDcdResult solve_linear_dcd(const RowsRef& X, const std::vector<int>& subset, const std::vector<std::int8_t>& y,
                                 const std::vector<double>& C, const LinearSvmParams& params, std::uint64_t seed);

class LinearSvm final
    : public ConcreteClassifier<TaskClassifier, LinearSvm, LinearSvmParams, ClassifierKind::linear_svm> {
 public:
  explicit LinearSvm(LinearSvmParams params = {}) : ConcreteClassifier(std::move(params)) {}

  /// tasks().size() x (dimension() + 1): weights on the scaled features, then
  /// the bias term (bias weight times params().bias; 0 without bias).
  const RowMatrixXd& weights() const noexcept { return weights_; }
  const FeatureScaler& scaler() const noexcept { return scaler_; }
  const std::vector<int>& epochs() const noexcept { return epochs_; }

 private:
  void do_train(const RowsRef& X, const std::vector<int>& labels, int num_classes, Progress& progress) override;
  void compute_decisions(const float* x, double* out) const override;

  friend ConcreteClassifier;
  static constexpr const char* kName = "LinearSvm";
  void rebuild() const;
  template <class Archive>
  static void archive_fields(Archive& ar, LinearSvm& s, unsigned int version);

  FeatureScaler scaler_;
  RowMatrixXd weights_;
  std::vector<int> epochs_;
};

}  // namespace centrist::classifiers

namespace boost::serialization {
template <class Archive>
void serialize(Archive& ar, centrist::classifiers::LinearSvmParams& p, const unsigned int /*version*/) {
  ar& make_nvp("C", p.C);
  centrist::classifiers::detail::archive_enum(ar, "loss", p.loss, centrist::classifiers::linear_loss_from_string);
  CENTRIST_ARCHIVE_FIELDS(ar, p, (tolerance)(max_epochs)(bias));
  centrist::classifiers::detail::archive_enum(ar, "scaling", p.scaling, centrist::classifiers::feature_scaling_from_string);
  CENTRIST_ARCHIVE_FIELDS(ar, p, (multiclass)(seed));
}
}  // namespace boost::serialization

template <class Archive>
void centrist::classifiers::LinearSvm::archive_fields(Archive& ar, LinearSvm& s, unsigned int /*version*/) {
  if (s.params_.scaling == FeatureScaling::unit_range) ar& boost::serialization::make_nvp("scaler", s.scaler_);
  core::archive_named(ar, "tasks", s.tasks_, "weights", s.weights_, "epochs", s.epochs_);
}

BOOST_CLASS_VERSION(centrist::classifiers::LinearSvmParams, 0)
BOOST_CLASS_VERSION(centrist::classifiers::LinearSvm, 0)
