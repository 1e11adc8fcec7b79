#include "classifiers/feature_scaler.hpp"

#include <stdexcept>

#include <gtest/gtest.h>

namespace centrist::classifiers {
namespace {

TEST(FeatureScaler, MapsTheTrainingRangeToMinusOneOneLikeSvmScale) {
  RowMatrixXf X(3, 3);
  X << 0, 5, 2,  //
      10, 5, 4,  //
      5, 5, 3;
  const FeatureScaler s = FeatureScaler::fit(X);
  EXPECT_EQ(s.minimum(), (std::vector<float>{0, 5, 2}));
  EXPECT_EQ(s.maximum(), (std::vector<float>{10, 5, 4}));
  const RowMatrixXf Y = s.transform(X);
  RowMatrixXf expect(3, 3);
  expect << -1, 0, -1,  //
      1, 0, 1,          //
      0, 0, 0;          // constant column -> 0 (svm-scale drops it)
  EXPECT_TRUE(Y.isApprox(expect, 1e-6f)) << Y;
  // Outside the training range: not clipped.
  const float x[3] = {20, 7, 1};
  float out[3];
  s.transform(x, out);
  EXPECT_FLOAT_EQ(out[0], 3.0f);
  EXPECT_FLOAT_EQ(out[1], 0.0f);
  EXPECT_FLOAT_EQ(out[2], -2.0f);
  // Another range.
  const FeatureScaler u = FeatureScaler::fit(X, 0.0f, 1.0f);
  EXPECT_NEAR(u.transform(X)(2, 0), 0.5f, 1e-6f);
}

TEST(FeatureScaler, RejectsBadInput) {
  EXPECT_THROW(FeatureScaler::fit(RowMatrixXf(0, 3)), std::invalid_argument);
  EXPECT_THROW(FeatureScaler::fit(RowMatrixXf::Ones(2, 2), 1.0f, 1.0f), std::invalid_argument);
  const FeatureScaler unfitted;
  EXPECT_THROW(unfitted.transform(RowMatrixXf::Ones(2, 2)), std::logic_error);
  EXPECT_THROW(FeatureScaler::fit(RowMatrixXf::Ones(2, 2)).transform(RowMatrixXf::Ones(2, 3)), std::invalid_argument);
  EXPECT_EQ(feature_scaling_from_string("unit-range"), FeatureScaling::unit_range);
  EXPECT_THROW(feature_scaling_from_string("zscore"), std::invalid_argument);
}

}  // namespace
}  // namespace centrist::classifiers
