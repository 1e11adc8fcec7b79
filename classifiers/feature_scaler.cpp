#include "classifiers/feature_scaler.hpp"

#include <cmath>
#include <string>

#include "core/enum_names.hpp"

namespace centrist::classifiers {

CENTRIST_ENUM_NAMES(FeatureScaling, feature_scaling_from_string, "feature scaling",
                    {FeatureScaling::none, "none"}, {FeatureScaling::unit_range, "unit-range"})

FeatureScaler FeatureScaler::fit(const kernels::RowsRef& X, float lower, float upper) {
  if (X.rows() < 1 || X.cols() < 1) throw std::invalid_argument("FeatureScaler::fit: empty matrix");
  if (!(std::isfinite(lower) && std::isfinite(upper) && lower < upper)) {
    throw std::invalid_argument("FeatureScaler::fit: need finite lower < upper");
  }
  if (!X.allFinite()) throw std::invalid_argument("FeatureScaler::fit: non-finite feature value");
  FeatureScaler s;
  s.lower_ = lower;
  s.upper_ = upper;
  const auto d = static_cast<std::size_t>(X.cols());
  s.min_.assign(X.row(0).data(), X.row(0).data() + d);
  s.max_ = s.min_;
  for (Eigen::Index i = 1; i < X.rows(); ++i) {
    const float* r = X.row(i).data();
    for (std::size_t j = 0; j < d; ++j) {
      s.min_[j] = std::min(s.min_[j], r[j]);
      s.max_[j] = std::max(s.max_[j], r[j]);
    }
  }
  s.prepare();
  return s;
}

void FeatureScaler::prepare() {
  if (min_.size() != max_.size() || min_.empty() || !(lower_ < upper_)) {
    throw std::runtime_error("FeatureScaler: inconsistent ranges");
  }
  offset_.resize(min_.size());
  factor_.resize(min_.size());
  for (std::size_t j = 0; j < min_.size(); ++j) {
    if (!(min_[j] <= max_[j])) throw std::runtime_error("FeatureScaler: minimum above maximum");
    if (min_[j] == max_[j]) {
      offset_[j] = 0.0;
      factor_[j] = 0.0;
    } else {
      factor_[j] = (static_cast<double>(upper_) - lower_) / (static_cast<double>(max_[j]) - min_[j]);
      offset_[j] = static_cast<double>(lower_) - static_cast<double>(min_[j]) * factor_[j];
    }
  }
}

void FeatureScaler::transform(const float* x, float* out) const noexcept {
  for (std::size_t j = 0; j < offset_.size(); ++j) {
    out[j] = static_cast<float>(offset_[j] + static_cast<double>(x[j]) * factor_[j]);
  }
}

kernels::RowMatrixXf FeatureScaler::transform(const kernels::RowsRef& X) const {
  if (!fitted()) throw std::logic_error("FeatureScaler::transform: not fitted");
  if (static_cast<std::size_t>(X.cols()) != dimension()) {
    throw std::invalid_argument("FeatureScaler::transform: " + std::to_string(X.cols()) + " columns, fitted on " +
                                std::to_string(dimension()));
  }
  kernels::RowMatrixXf out(X.rows(), X.cols());
  for (Eigen::Index i = 0; i < X.rows(); ++i) transform(X.row(i).data(), out.row(i).data());
  return out;
}

RowsRef scale_for_training(FeatureScaling scaling, const RowsRef& X, FeatureScaler& scaler, RowMatrixXf& storage) {
  if (scaling != FeatureScaling::unit_range) {
    scaler = FeatureScaler();
    return X;
  }
  scaler = FeatureScaler::fit(X);
  storage = scaler.transform(X);
  return storage;
}

const float* scale_query(FeatureScaling scaling, const FeatureScaler& scaler, const float* x, std::vector<float>& buffer) {
  if (scaling != FeatureScaling::unit_range) return x;
  buffer.resize(scaler.dimension());
  scaler.transform(x, buffer.data());
  return buffer.data();
}

}  // namespace centrist::classifiers
