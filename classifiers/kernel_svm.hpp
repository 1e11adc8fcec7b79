// Kernel SVM with any kernel of kernels/kernel_functions.hpp, by default
// the RBF SVM that spatial PACT uses (Wu & Rehg section III-F; SPEC 3):
// (C, gamma) = (8, 2^-7) on features scaled to [-1, 1] per dimension over
// the training set, as LIBSVM's svm-scale does (feature_scaler.hpp).
//
//   KernelSvm svm(KernelSvmParams{});            // RBF, C = 8, gamma = 2^-7, svm-scale
//   svm.train(X, labels, 15);
//   int c = svm.predict(x);
//
// Training: the scaled training set's Gram matrix (kernels/kernel_matrix.hpp,
// n^2 * 4 bytes; rows on demand with an LRU cache when it would exceed
// cache_mb) shared by the binary SMO problems (multiclass.hpp), solved in
// parallel. Prediction: the naive sum over the support vectors,
// O(n_sv (d + T)) per sample (kernel row of the sample against the support
// vectors, then T dot products). Memory: the scaler (2 d floats) and the
// support vectors (n_sv x d floats) with their coefficients.
// Probability output (KernelSvmParams::probability, LIBSVM's -b 1; one-vs-
// one only): training also fits a Platt sigmoid per pairwise problem on the
// held-out decision values of a 5-fold cross-validation on that pair's
// samples (multiclass.hpp, probability.hpp), about 5 more solves on 4/5 of
// each pair's samples, from sub-blocks of the same Gram matrix (15-scene
// PACT, 3000 samples: the solves 0.1 s -> 0.36 s, the whole training
// 0.67 s -> 0.96 s; prediction cost unchanged). Then the
// scores are the class probabilities (sum 1): r_ij = sigmoid_ij(f_ij)
// clipped to [1e-7, 1 - 1e-7], coupled by Wu, Lin & Weng's method 2; two
// classes give (r_01, 1 - r_01) directly. predict() is their arg max (the
// lowest class among ties of the float scores); decisions() stays the raw
// decision values. Without probability output the scores are the votes
// (one-vs-one) or decision values (one-vs-rest), multiclass.hpp.
// Serialisable (BOOST_CLASS_VERSION 1; version-0 files load with probability
// off): parameters, scaler, support vectors, coefficients, solver
// statistics, and with probability output each task's sigmoid (A, B).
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
#include "classifiers/feature_scaler.hpp"
#include "classifiers/multiclass.hpp"
#include "classifiers/probability.hpp"
#include "classifiers/smo_solver.hpp"
#include "kernels/kernel_functions.hpp"

namespace centrist::classifiers {

struct KernelSvmParams {
  /// Wu & Rehg: RBF with gamma = 2^-7 (on [-1, 1]-scaled features).
  kernels::KernelParams kernel{kernels::KernelKind::rbf, 0x1p-7};
  double C = 8.0;  ///< Wu & Rehg: C = 8 with that RBF kernel
  /// svm-scale to [-1, 1], the practice the paper's (C, gamma) come from.
  FeatureScaling scaling = FeatureScaling::unit_range;
  SmoParams solver;             ///< LIBSVM defaults
  MulticlassParams multiclass;  ///< one-vs-rest
  double cache_mb = 1024.0;     ///< largest Gram matrix kept whole (our choice), else per-problem row cache
  /// LIBSVM's -b 1: pairwise Platt sigmoids and coupled class probabilities
  /// as the scores (see the file comment). One-vs-one only. Off by default.
  bool probability = false;
  std::uint64_t probability_seed = 0;  ///< of the internal cross-validation folds

  /// @throws std::invalid_argument for C or cache_mb not finite and > 0,
  ///         invalid kernel / solver / multiclass parameters, or probability
  ///         output with the one-vs-rest strategy.
  void validate() const;
  bool operator==(const KernelSvmParams&) const = default;
};

class KernelSvm final
    : public ConcreteClassifier<TaskClassifier, KernelSvm, KernelSvmParams, ClassifierKind::kernel_svm> {
 public:
  explicit KernelSvm(KernelSvmParams params = {}) : ConcreteClassifier(std::move(params)) {}

  /// Class probabilities (num_classes() doubles, sum 1) of a model trained
  /// with probability output. @throws std::logic_error when untrained or
  /// trained without probability output.
  void probabilities(const float* x, double* out) const;

  /// Per task, P(positive | f) = 1 / (1 + exp(A f + B)); empty without probability output.
  const std::vector<Sigmoid>& sigmoids() const noexcept { return sigmoids_; }
  /// Support vectors after scaling, n_sv x dimension().
  const RowMatrixXf& support_vectors() const noexcept { return support_; }
  const RowMatrixXd& coefficients() const noexcept { return coef_; }
  const Eigen::VectorXd& bias() const noexcept { return bias_; }
  const FeatureScaler& scaler() const noexcept { return scaler_; }
  const std::vector<SmoStats>& solver_stats() const noexcept { return stats_; }

 private:
  void do_train(const RowsRef& X, const std::vector<int>& labels, int num_classes, Progress& progress) override;
  void do_scores_block(const RowsRef& X, Eigen::Index begin, Eigen::Index end, float* out) const override;
  void compute_decisions(const float* x, double* out) const override;
  /// The decision values from the kernel values k[s] = k(x, support vector s).
  void decisions_from_kernel_row(const float* k, double* out) const;
  /// Probabilities (with probability output) or votes / decisions.
  void scores_from_decisions(const double* decision, float* out) const override;
  void compute_probabilities(const double* decision, double* out) const;

  friend ConcreteClassifier;
  static constexpr const char* kName = "KernelSvm";
  void rebuild() const;
  template <class Archive>
  static void archive_fields(Archive& ar, KernelSvm& s, unsigned int version);

  FeatureScaler scaler_;  // fitted only with FeatureScaling::unit_range
  RowMatrixXf support_;
  RowMatrixXd coef_;
  Eigen::VectorXd bias_;
  std::vector<SmoStats> stats_;
  std::vector<Sigmoid> sigmoids_;  // per task with probability output, else empty
};

}  // namespace centrist::classifiers

namespace boost::serialization {
template <class Archive>
void serialize(Archive& ar, centrist::classifiers::KernelSvmParams& p, const unsigned int version) {
  CENTRIST_ARCHIVE_FIELDS(ar, p, (kernel)(C));
  centrist::classifiers::detail::archive_enum(ar, "scaling", p.scaling, centrist::classifiers::feature_scaling_from_string);
  CENTRIST_ARCHIVE_FIELDS(ar, p, (solver)(multiclass)(cache_mb));
  // Version 1: probability output (version 0 had none).
  if (version >= 1) {
    CENTRIST_ARCHIVE_FIELDS(ar, p, (probability)(probability_seed));
  } else {
    p.probability = false;
    p.probability_seed = 0;
  }
}
}  // namespace boost::serialization

template <class Archive>
void centrist::classifiers::KernelSvm::archive_fields(Archive& ar, KernelSvm& s, unsigned int version) {
  if (s.params_.scaling == FeatureScaling::unit_range) ar& boost::serialization::make_nvp("scaler", s.scaler_);
  core::archive_named(ar, "tasks", s.tasks_, "support_vectors", s.support_, "coefficients", s.coef_, "bias", s.bias_,
                      "solver_stats", s.stats_);
  // Version 1: the sigmoids of a model with probability output, as A and B per task.
  if (version >= 1 && s.params_.probability) {
    std::vector<double> A, B;
    for (const Sigmoid& sg : s.sigmoids_) {
      A.push_back(sg.A);
      B.push_back(sg.B);
    }
    core::archive_named(ar, "sigmoid_A", A, "sigmoid_B", B);
    if constexpr (Archive::is_loading::value) {
      if (A.size() != B.size()) throw std::runtime_error("KernelSvm archive: sigmoid_A and sigmoid_B differ in size");
      s.sigmoids_.clear();
      for (std::size_t t = 0; t < A.size(); ++t) s.sigmoids_.push_back(Sigmoid{A[t], B[t]});
    }
  } else if constexpr (Archive::is_loading::value) {
    s.sigmoids_.clear();
  }
}

BOOST_CLASS_VERSION(centrist::classifiers::KernelSvmParams, 1)
BOOST_CLASS_VERSION(centrist::classifiers::KernelSvm, 1)
