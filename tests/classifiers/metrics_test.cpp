#include "classifiers/metrics.hpp"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

namespace centrist::classifiers {
namespace {

TEST(Metrics, ConfusionMatrixAndAccuracies) {
  // Class 0: 4 samples, 3 right; class 1: 1 sample, right; class 2: 5, 2 right.
  const std::vector<int> truth{0, 0, 0, 0, 1, 2, 2, 2, 2, 2};
  const std::vector<int> pred{0, 0, 0, 2, 1, 2, 2, 0, 1, 1};
  const ConfusionMatrix cm(truth, pred, 3);
  EXPECT_EQ(cm.count(0, 0), 3);
  EXPECT_EQ(cm.count(0, 2), 1);
  EXPECT_EQ(cm.count(2, 1), 2);
  EXPECT_EQ(cm.total(), 10);
  const Eigen::VectorXd a = cm.per_class_accuracy();
  EXPECT_DOUBLE_EQ(a(0), 0.75);
  EXPECT_DOUBLE_EQ(a(1), 1.0);
  EXPECT_DOUBLE_EQ(a(2), 0.4);
  // SPEC 5: mean of the row-normalised diagonal, not overall accuracy.
  EXPECT_DOUBLE_EQ(cm.mean_per_class_accuracy(), (0.75 + 1.0 + 0.4) / 3.0);
  EXPECT_DOUBLE_EQ(cm.overall_accuracy(), 0.6);
  EXPECT_DOUBLE_EQ(cm.row_normalized()(2, 1), 0.4);
  EXPECT_DOUBLE_EQ(cm.row_normalized().row(0).sum(), 1.0);
}

TEST(Metrics, ClassesWithoutSamplesAreLeftOutAndMatricesAdd) {
  ConfusionMatrix cm(3);
  cm.add(0, 0);
  cm.add(2, 0);
  EXPECT_TRUE(std::isnan(cm.per_class_accuracy()(1)));
  EXPECT_DOUBLE_EQ(cm.mean_per_class_accuracy(), 0.5);
  ConfusionMatrix other(3);
  other.add(1, 1);
  cm += other;
  EXPECT_DOUBLE_EQ(cm.mean_per_class_accuracy(), 2.0 / 3.0);
  EXPECT_THROW(cm.add(3, 0), std::invalid_argument);
  EXPECT_THROW(ConfusionMatrix({0, 1}, {0}, 2), std::invalid_argument);
  EXPECT_THROW(cm += ConfusionMatrix(2), std::invalid_argument);
  EXPECT_TRUE(std::isnan(ConfusionMatrix(2).overall_accuracy()));
}

TEST(Metrics, MeanAndSampleStandardDeviation) {
  const MeanStd s = mean_std({0.8, 0.9, 0.7});
  EXPECT_DOUBLE_EQ(s.mean, 0.8);
  EXPECT_NEAR(s.stddev, 0.1, 1e-12);
  EXPECT_EQ(mean_std({0.5}).stddev, 0.0);
  EXPECT_THROW(mean_std({}), std::invalid_argument);
}

}  // namespace
}  // namespace centrist::classifiers
