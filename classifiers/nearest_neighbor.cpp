#include "classifiers/nearest_neighbor.hpp"

#include <cmath>
#include <limits>

#include "kernels/kernel_functions.hpp"

namespace centrist::classifiers {

std::string to_string(NeighborMetric metric) { return metric == NeighborMetric::euclidean ? "euclidean" : "hik"; }

NeighborMetric neighbor_metric_from_string(std::string_view name) {
  if (name == "euclidean") return NeighborMetric::euclidean;
  if (name == "hik") return NeighborMetric::hik;
  throw std::invalid_argument("neighbor_metric_from_string: unknown metric '" + std::string(name) +
                              "' (expected euclidean or hik)");
}

void NearestNeighbor::do_train(const RowsRef& X, const std::vector<int>& labels, int /*num_classes*/,
                               Progress& /*progress*/) {
  if (params_.scaling == FeatureScaling::unit_range) {
    scaler_ = FeatureScaler::fit(X);
    samples_ = scaler_.transform(X);
  } else {
    scaler_ = FeatureScaler();
    samples_ = X;
  }
  labels_ = labels;
}

void NearestNeighbor::check_loaded() const {
  const auto bad = [](const std::string& what) { throw std::runtime_error("NearestNeighbor archive: " + what); };
  if (samples_.rows() < 1 || samples_.cols() != dimension_) bad("samples of the wrong shape");
  if (labels_.size() != static_cast<std::size_t>(samples_.rows())) bad("one label per sample expected");
  for (int l : labels_) {
    if (l < 0 || l >= num_classes_) bad("label out of range");
  }
  if (params_.scaling == FeatureScaling::unit_range && scaler_.dimension() != static_cast<std::size_t>(dimension_)) {
    bad("scaler of another dimension");
  }
}

void NearestNeighbor::similarities(const float* x, std::vector<float>& out) const {
  const auto d = static_cast<std::size_t>(dimension_);
  std::vector<float> xs;
  const float* q = x;
  if (params_.scaling == FeatureScaling::unit_range) {
    xs.resize(d);
    scaler_.transform(x, xs.data());
    q = xs.data();
  }
  out.resize(static_cast<std::size_t>(samples_.rows()));
  for (Eigen::Index i = 0; i < samples_.rows(); ++i) {
    const float* s = samples_.row(i).data();
    out[static_cast<std::size_t>(i)] =
        params_.metric == NeighborMetric::hik ? kernels::hik(q, s, d) : -std::sqrt(kernels::squared_distance(q, s, d));
  }
}

int NearestNeighbor::nearest(const float* x) const {
  require_trained("NearestNeighbor::nearest");
  std::vector<float> sim;
  similarities(x, sim);
  std::size_t best = 0;
  for (std::size_t i = 1; i < sim.size(); ++i) {
    if (sim[i] > sim[best]) best = i;
  }
  return static_cast<int>(best);
}

void NearestNeighbor::do_scores(const float* x, float* out) const {
  std::vector<float> sim;
  similarities(x, sim);
  std::fill(out, out + num_classes_, -std::numeric_limits<float>::infinity());
  for (std::size_t i = 0; i < sim.size(); ++i) {
    float& o = out[labels_[i]];
    if (sim[i] > o) o = sim[i];
  }
}

}  // namespace centrist::classifiers
