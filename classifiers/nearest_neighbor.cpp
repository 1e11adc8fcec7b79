#include "classifiers/nearest_neighbor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "classifiers/block_scoring.hpp"
#include "core/enum_names.hpp"
#include "kernels/kernel_functions.hpp"

namespace centrist::classifiers {

CENTRIST_ENUM_NAMES(NeighborMetric, neighbor_metric_from_string, "nearest-neighbour metric",
                    {NeighborMetric::euclidean, "euclidean"}, {NeighborMetric::hik, "hik"},
                    {NeighborMetric::manhattan, "manhattan"})

void NearestNeighbor::do_train(const RowsRef& X, const std::vector<int>& labels, int /*num_classes*/,
                               Progress& /*progress*/) {
  RowMatrixXf scaled;
  samples_ = scale_for_training(params_.scaling, X, scaler_, scaled);
  labels_ = labels;
}

void NearestNeighbor::rebuild() const {
  const auto bad = [](const std::string& what) { throw std::runtime_error(std::string(kName) + " archive: " + what); };
  if (samples_.rows() < 1 || samples_.cols() != dimension_) bad("samples of the wrong shape");
  if (labels_.size() != static_cast<std::size_t>(samples_.rows())) bad("one label per sample expected");
  for (int l : labels_) {
    if (l < 0 || l >= num_classes_) bad("label out of range");
  }
  if (params_.scaling == FeatureScaling::unit_range && scaler_.dimension() != static_cast<std::size_t>(dimension_)) {
    bad("scaler of another dimension");
  }
}

float NearestNeighbor::similarity(const float* q, const float* sample) const noexcept {
  const auto d = static_cast<std::size_t>(dimension_);
  switch (params_.metric) {
    case NeighborMetric::hik: return kernels::hik(q, sample, d);
    case NeighborMetric::manhattan: return -kernels::l1_distance(q, sample, d);
    case NeighborMetric::euclidean: break;
  }
  return -std::sqrt(kernels::squared_distance(q, sample, d));
}

void NearestNeighbor::similarities(const float* x, std::vector<float>& out) const {
  std::vector<float> xs;
  const float* q = scale_query(params_.scaling, scaler_, x, xs);
  out.resize(static_cast<std::size_t>(samples_.rows()));
  for (Eigen::Index i = 0; i < samples_.rows(); ++i) out[static_cast<std::size_t>(i)] = similarity(q, samples_.row(i).data());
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

void NearestNeighbor::scores_from_similarities(const float* sim, float* out) const noexcept {
  std::fill(out, out + num_classes_, -std::numeric_limits<float>::infinity());
  for (std::size_t i = 0; i < labels_.size(); ++i) {
    float& o = out[labels_[i]];
    if (sim[i] > o) o = sim[i];
  }
}

void NearestNeighbor::do_scores(const float* x, float* out) const {
  std::vector<float> sim;
  similarities(x, sim);
  scores_from_similarities(sim.data(), out);
}

void NearestNeighbor::do_scores_block(const RowsRef& X, Eigen::Index begin, Eigen::Index end, float* out) const {
  const Eigen::Index rows = end - begin;
  const RowMatrixXf Q = detail::scaled_rows(X, begin, end, params_.scaling, scaler_);
  // Every entry is the same similarity() as do_scores computes.
  const RowMatrixXf sim = detail::tiled_matrix(rows, samples_.rows(), [&](Eigen::Index r, Eigen::Index j0, Eigen::Index j1, float* row) {
    for (Eigen::Index j = j0; j < j1; ++j) row[j] = similarity(Q.row(r).data(), samples_.row(j).data());
  });
  for (Eigen::Index r = 0; r < rows; ++r) scores_from_similarities(sim.row(r).data(), out + r * num_classes_);
}

}  // namespace centrist::classifiers
