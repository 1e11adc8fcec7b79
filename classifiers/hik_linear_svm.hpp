// A linear-time approximation of the histogram intersection kernel SVM
// (`--classifier hik-linear`): an explicit feature map of the intersection
// kernel (hik_feature_map.hpp: Vedaldi & Zisserman's homogeneous kernel map
// or Maji & Berg's piecewise-linear encoding) followed by a linear SVM
// trained by dual coordinate descent (dual_coordinate_descent.hpp, the
// LIBLINEAR method), one binary problem per task as the other SVMs
// (multiclass.hpp: one-vs-rest by default).
//
//   HikLinearSvm svm(HikLinearSvmParams{});
//   svm.train(X, labels, 15);              // X >= 0: BoW pyramids, one per row
//   int c = svm.predict(x);                // O(nnz(x) width T)
//
// Training keeps the sparse rows of X (8 bytes per non-zero) and their
// mapped form (8 bytes per output, 23 KB per 15-scene image with width 3)
// up to cache_mb; rows beyond are mapped each time the solver visits them
// (a table lookup per value). Up to 8 one-vs-rest problems are solved
// together on each visit (hik_linear_solver.hpp). Training costs
// O(nnz width) per epoch and memory O(min(nnz width, cache_mb) + T D width)
// with D the input dimension (model weights in double: 2.2 MB for D = 6200,
// width 3 (the default map), T = 15), whatever n is. Against the
// exact HikSvm, no n x n Gram matrix and no SMO: training grows linearly
// in n (times the epochs). Prediction: the non-zeros of x, each mapped
// (width outputs), times T weights: O(nnz(x) width T), independent of n.
// Features must be non-negative for training (the map is of the
// intersection kernel on histograms); a negative query value maps by
// VLFeat's odd extension (-psi(|x|)).
// Serialisable (BOOST_CLASS_VERSION 0): parameters, the map's fitted state
// (piecewise: the grid tops), tasks and weights; loading rebuilds the map's
// tables, so scores are bit-identical after a round trip.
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
#include "classifiers/hik_feature_map.hpp"
#include "classifiers/linear_svm.hpp"
#include "classifiers/multiclass.hpp"
#include "classifiers/task_classifier.hpp"

namespace centrist::classifiers {

struct HikLinearSvmParams {
  /// C and loss chosen by 5-fold cross-validation on the training images of
  /// two 15-scene splits, each fold trained with its mirror images as
  /// `train` does (docs/hik-linear.md): the squared hinge (LIBLINEAR's
  /// default) with C = 4 had the best mean accuracy, and it needs fewer
  /// epochs than the hinge, whose dual converges slowly on many similar
  /// samples.
  double C = 4.0;
  LinearLoss loss = LinearLoss::squared_hinge;
  double tolerance = 0.1;               ///< LIBLINEAR's default for its dual solvers
  int max_epochs = 1000;                ///< LIBLINEAR's max_iter
  /// Constant feature appended to every sample (LIBLINEAR -B); <= 0: none.
  /// Our choice 1: of the order of a BoW pyramid's kernel value k(x, x).
  double bias = 1.0;
  HikMapParams map;                     ///< see hik_feature_map.hpp
  MulticlassParams multiclass;          ///< one-vs-rest
  std::uint64_t seed = 1;               ///< order of the coordinate updates
  /// Mapped training rows kept in memory, in MiB (8 bytes per output; our
  /// choice, as HikSvmParams::cache_mb); rows beyond are mapped each time
  /// the solver visits them. Changes time, not results.
  double cache_mb = 1024.0;

  /// @throws std::invalid_argument for C, tolerance not finite and > 0,
  ///         max_epochs < 1, a non-finite bias, cache_mb not finite and >= 0,
  ///         bad map or multiclass parameters.
  void validate() const;
  /// The solver settings (loss, tolerance, epochs, bias).
  DcdSettings dcd() const noexcept;
  bool operator==(const HikLinearSvmParams&) const = default;
};

class HikLinearSvm final
    : public ConcreteClassifier<TaskClassifier, HikLinearSvm, HikLinearSvmParams, ClassifierKind::hik_linear> {
 public:
  explicit HikLinearSvm(HikLinearSvmParams params = {}) : ConcreteClassifier(std::move(params)) {}

  const HikFeatureMap& feature_map() const noexcept { return map_; }
  /// (feature_map().output_dimension() + 1) x tasks().size(): the weight of
  /// each mapped dimension per task (one row per mapped dimension, so that
  /// prediction reads the T weights of an output together), then the bias
  /// term (bias weight times params().bias).
  const RowMatrixXd& weights() const noexcept { return weights_; }
  const std::vector<int>& epochs() const noexcept { return epochs_; }

 private:
  void do_train(const RowsRef& X, const std::vector<int>& labels, int num_classes, Progress& progress) override;
  void compute_decisions(const float* x, double* out) const override;
  /// The map from params_ and tops_, and the shape checks of a loaded model.
  void rebuild();
  friend ConcreteClassifier;
  static constexpr const char* kName = "HikLinearSvm";
  template <class Archive>
  static void archive_fields(Archive& ar, HikLinearSvm& s, unsigned int version);

  HikFeatureMap map_;
  std::vector<float> tops_;  // the piecewise map's grid (archived); empty for homogeneous
  RowMatrixXd weights_;
  std::vector<int> epochs_;
};

}  // namespace centrist::classifiers

namespace boost::serialization {
template <class Archive>
void serialize(Archive& ar, centrist::classifiers::HikMapParams& p, const unsigned int /*version*/) {
  namespace c = centrist::classifiers;
  c::detail::archive_enum(ar, "kind", p.kind, c::hik_map_kind_from_string);
  CENTRIST_ARCHIVE_FIELDS(ar, p, (order)(period)(gamma));
  c::detail::archive_enum(ar, "window", p.window, c::hik_map_window_from_string);
  ar& make_nvp("bins", p.bins);
}

template <class Archive>
void serialize(Archive& ar, centrist::classifiers::HikLinearSvmParams& p, const unsigned int /*version*/) {
  namespace c = centrist::classifiers;
  ar& make_nvp("C", p.C);
  c::detail::archive_enum(ar, "loss", p.loss, c::linear_loss_from_string);
  CENTRIST_ARCHIVE_FIELDS(ar, p, (tolerance)(max_epochs)(bias)(map)(multiclass)(seed)(cache_mb));
}
}  // namespace boost::serialization

template <class Archive>
void centrist::classifiers::HikLinearSvm::archive_fields(Archive& ar, HikLinearSvm& s, unsigned int /*version*/) {
  core::archive_named(ar, "tops", s.tops_, "tasks", s.tasks_, "weights", s.weights_, "epochs", s.epochs_);
}

BOOST_CLASS_VERSION(centrist::classifiers::HikMapParams, 0)
BOOST_CLASS_VERSION(centrist::classifiers::HikLinearSvmParams, 0)
BOOST_CLASS_VERSION(centrist::classifiers::HikLinearSvm, 0)
