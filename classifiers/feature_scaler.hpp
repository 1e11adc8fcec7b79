// Per-dimension linear scaling of features to [lower, upper] over the
// training set, as LIBSVM's svm-scale does (Hsu, Chang & Lin, "A practical
// guide to support vector classification", 2003): the (C, gamma) = (8, 2^-7)
// RBF and C = 2^-5 linear defaults of Wu & Rehg assume features in [-1, 1]
// (SPEC 3).
//
//   FeatureScaler scaler = FeatureScaler::fit(X_train);          // [-1, 1]
//   RowMatrixXf Xs = scaler.transform(X_train);
//   scaler.transform(x, xs);                                    // one row
//
// x' = lower + (upper - lower) (x - min) / (max - min), with min and max of
// the dimension over the training set; test values outside the training
// range map outside [lower, upper] (svm-scale does not clip). A dimension
// that is constant on the training set maps to 0 (svm-scale leaves it out,
// which for sparse LIBSVM input means 0).
// Cost: fit O(n d), transform O(d) per row. Memory: 2 d floats.
// Serialisable (Boost, BOOST_CLASS_VERSION 0).
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <boost/serialization/nvp.hpp>
#include <boost/serialization/version.hpp>
#include <boost/serialization/vector.hpp>

#include "core/serialization.hpp"
#include "kernels/matrix.hpp"

namespace centrist::classifiers {

using kernels::RowMatrixXf;
using kernels::RowsRef;

/// Whether a classifier scales its input first.
enum class FeatureScaling {
  none,
  unit_range,  ///< svm-scale to [-1, 1]
};
/// "none", "unit-range".
std::string to_string(FeatureScaling scaling);
/// @throws std::invalid_argument for another name.
FeatureScaling feature_scaling_from_string(std::string_view name);

class FeatureScaler {
 public:
  FeatureScaler() = default;

  /// Ranges of the columns of X (X finite, at least one row).
  /// @throws std::invalid_argument for an empty X, lower >= upper, or a
  ///         non-finite entry.
  static FeatureScaler fit(const kernels::RowsRef& X, float lower = -1.0f, float upper = 1.0f);

  bool fitted() const noexcept { return !offset_.empty(); }
  std::size_t dimension() const noexcept { return offset_.size(); }
  float lower() const noexcept { return lower_; }
  float upper() const noexcept { return upper_; }
  const std::vector<float>& minimum() const noexcept { return min_; }
  const std::vector<float>& maximum() const noexcept { return max_; }

  /// out[i] = scaled x[i], i < dimension() (out may equal x).
  void transform(const float* x, float* out) const noexcept;
  /// Every row. @throws std::logic_error when not fitted,
  /// std::invalid_argument for another number of columns.
  kernels::RowMatrixXf transform(const kernels::RowsRef& X) const;

  bool operator==(const FeatureScaler& o) const noexcept {
    return lower_ == o.lower_ && upper_ == o.upper_ && min_ == o.min_ && max_ == o.max_;
  }

  template <class Archive>
  void serialize(Archive& ar, const unsigned int /*version*/) {
    if constexpr (Archive::is_saving::value) {
      if (!fitted()) throw std::logic_error("FeatureScaler: saving a scaler that was not fitted");
    }
    core::archive_named(ar, "lower", lower_, "upper", upper_, "minimum", min_, "maximum", max_);
    if constexpr (Archive::is_loading::value) prepare();
  }

 private:
  void prepare();  // factors from the ranges; throws std::runtime_error on inconsistent data

  float lower_ = -1.0f;
  float upper_ = 1.0f;
  std::vector<float> min_;
  std::vector<float> max_;
  std::vector<double> offset_;  // x' = offset + x * factor (factor 0, offset 0 for constant dims)
  std::vector<double> factor_;
};

/// The training rows a classifier with `scaling` learns from: with
/// unit_range, `scaler` is fitted on X and the scaled rows are kept in
/// `storage` (the result refers to it); with none, `scaler` is reset and X
/// itself is returned. @throws as FeatureScaler::fit.
RowsRef scale_for_training(FeatureScaling scaling, const RowsRef& X, FeatureScaler& scaler, RowMatrixXf& storage);
/// The query such a classifier scores: x itself with none; with unit_range,
/// x scaled into `buffer` (resized to scaler.dimension()), returned.
const float* scale_query(FeatureScaling scaling, const FeatureScaler& scaler, const float* x, std::vector<float>& buffer);

}  // namespace centrist::classifiers

BOOST_CLASS_VERSION(centrist::classifiers::FeatureScaler, 0)
