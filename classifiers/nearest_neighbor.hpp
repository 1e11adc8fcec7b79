// 1-nearest-neighbour classifier under the Euclidean distance or the
// histogram intersection similarity; Wu & Rehg use 1-NN on spatial PACT for
// place instance recognition (section III-F, Table II) and report it on
// 15-scene (63.84 %, SPEC 6).
//
//   NearestNeighbor nn(NearestNeighborParams{NeighborMetric::euclidean});
//   nn.train(X, labels, 15);
//   int c = nn.predict(x);
//
// Scores: per class, the similarity of the class's nearest training sample:
// minus the Euclidean distance, or the largest HIK value. predict() is the
// class of the nearest sample overall (ties: the lower class).
// Cost: O(n d) per query (all training samples, vectorised kernels);
// training copies the (optionally scaled) samples. Memory: n x d floats.
// Serialisable (BOOST_CLASS_VERSION 0): parameters, samples, labels.
#pragma once

#include <stdexcept>
#include <vector>

#include <boost/serialization/nvp.hpp>
#include <boost/serialization/split_member.hpp>
#include <boost/serialization/vector.hpp>
#include <boost/serialization/version.hpp>

#include "classifiers/archive.hpp"
#include "classifiers/classifier.hpp"
#include "classifiers/concrete_classifier.hpp"
#include "classifiers/feature_scaler.hpp"

namespace centrist::classifiers {

enum class NeighborMetric { euclidean, hik, manhattan };
/// "euclidean", "hik", "manhattan".
std::string to_string(NeighborMetric metric);
/// @throws std::invalid_argument for another name.
NeighborMetric neighbor_metric_from_string(std::string_view name);

struct NearestNeighborParams {
  NeighborMetric metric = NeighborMetric::euclidean;  ///< Wu & Rehg's 1-NN (Euclidean on PACT)
  FeatureScaling scaling = FeatureScaling::none;      ///< the paper's 1-NN uses raw PACT vectors
  void validate() const {}
  bool operator==(const NearestNeighborParams&) const = default;
};

class NearestNeighbor final
    : public ConcreteClassifier<Classifier, NearestNeighbor, NearestNeighborParams, ClassifierKind::nearest_neighbor> {
 public:
  explicit NearestNeighbor(NearestNeighborParams params = {}) : ConcreteClassifier(params) {}

  const RowMatrixXf& samples() const noexcept { return samples_; }
  const std::vector<int>& labels() const noexcept { return labels_; }

  /// Index of the nearest training sample (ties: the lower index).
  /// @throws std::logic_error when untrained.
  int nearest(const float* x) const;

 private:
  void do_train(const RowsRef& X, const std::vector<int>& labels, int num_classes, Progress& progress) override;
  void do_scores(const float* x, float* out) const override;
  void do_scores_block(const RowsRef& X, Eigen::Index begin, Eigen::Index end, float* out) const override;
  /// Similarity of a (scaled) query to one sample (larger = nearer).
  float similarity(const float* q, const float* sample) const noexcept;
  /// Similarity of x to every sample.
  void similarities(const float* x, std::vector<float>& out) const;
  /// Per class, the largest of the similarities to its samples.
  void scores_from_similarities(const float* sim, float* out) const noexcept;

  friend ConcreteClassifier;
  static constexpr const char* kName = "NearestNeighbor";
  void rebuild() const;
  template <class Archive>
  static void archive_fields(Archive& ar, NearestNeighbor& s, unsigned int version);

  FeatureScaler scaler_;
  RowMatrixXf samples_;
  std::vector<int> labels_;
};

}  // namespace centrist::classifiers

namespace boost::serialization {
template <class Archive>
void serialize(Archive& ar, centrist::classifiers::NearestNeighborParams& p, const unsigned int /*version*/) {
  centrist::classifiers::detail::archive_enum(ar, "metric", p.metric, centrist::classifiers::neighbor_metric_from_string);
  centrist::classifiers::detail::archive_enum(ar, "scaling", p.scaling, centrist::classifiers::feature_scaling_from_string);
}
}  // namespace boost::serialization

template <class Archive>
void centrist::classifiers::NearestNeighbor::archive_fields(Archive& ar, NearestNeighbor& s, unsigned int /*version*/) {
  if (s.params_.scaling == FeatureScaling::unit_range) ar& boost::serialization::make_nvp("scaler", s.scaler_);
  core::archive_named(ar, "samples", s.samples_, "labels", s.labels_);
}

BOOST_CLASS_VERSION(centrist::classifiers::NearestNeighborParams, 0)
BOOST_CLASS_VERSION(centrist::classifiers::NearestNeighbor, 0)
