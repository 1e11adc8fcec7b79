#include "classifiers/linear_svm.hpp"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "classifier_test_data.hpp"
#include "classifiers/metrics.hpp"

namespace centrist::classifiers {
namespace {

TEST(LinearSvm, DefaultsAreThePapers) {
  const LinearSvmParams p;
  EXPECT_EQ(p.C, 1.0 / 32.0);
  EXPECT_EQ(p.loss, LinearLoss::hinge);
  EXPECT_EQ(p.scaling, FeatureScaling::unit_range);
}

// The dual coordinate descent's optimality conditions, checked from scratch:
// G_i = y_i w.x_i - 1 + D_ii a_i, projected onto the box, within tolerance.
void expect_dcd_kkt(const RowMatrixXf& X, const std::vector<std::int8_t>& y, double C, const LinearSvmParams& p,
                    const LinearDcdResult& r, double tolerance) {
  const auto d = static_cast<std::size_t>(X.cols());
  const bool hinge = p.loss == LinearLoss::hinge;
  double pg_max = -INFINITY, pg_min = INFINITY;
  std::vector<double> w(d + 1, 0.0);
  for (Eigen::Index i = 0; i < X.rows(); ++i) {
    const double a = r.alpha[static_cast<std::size_t>(i)];
    const double yi = y[static_cast<std::size_t>(i)];
    for (std::size_t j = 0; j < d; ++j) w[j] += a * yi * X(i, static_cast<Eigen::Index>(j));
    w[d] += a * yi * p.bias;
  }
  for (std::size_t j = 0; j <= d; ++j) EXPECT_NEAR(w[j], r.w[j], 1e-6) << "w = sum alpha y x";
  for (Eigen::Index i = 0; i < X.rows(); ++i) {
    const double a = r.alpha[static_cast<std::size_t>(i)];
    const double yi = y[static_cast<std::size_t>(i)];
    double f = w[d] * p.bias;
    for (std::size_t j = 0; j < d; ++j) f += w[j] * X(i, static_cast<Eigen::Index>(j));
    const double G = yi * f - 1.0 + (hinge ? 0.0 : 0.5 / C) * a;
    double pg = G;
    if (a == 0.0) pg = std::min(G, 0.0);
    if (hinge && a == C) pg = std::max(G, 0.0);
    EXPECT_GE(a, 0.0);
    if (hinge) {
      EXPECT_LE(a, C);
    }
    pg_max = std::max(pg_max, pg);
    pg_min = std::min(pg_min, pg);
  }
  EXPECT_LE(pg_max - pg_min, tolerance + 1e-9);
}

TEST(LinearSvm, DualCoordinateDescentReachesItsOptimalityConditions) {
  SyntheticData train, test;
  test::small_blobs(train, test, 0.7);
  std::vector<int> subset;
  std::vector<std::int8_t> y;
  for (std::size_t i = 0; i < train.labels.size(); ++i) {
    subset.push_back(static_cast<int>(i));
    y.push_back(train.labels[i] % 2 == 0 ? 1 : -1);
  }
  for (LinearLoss loss : {LinearLoss::hinge, LinearLoss::squared_hinge}) {
    for (double C : {0.03, 1.0}) {
      LinearSvmParams p;
      p.loss = loss;
      p.tolerance = 1e-4;
      p.max_epochs = 100000;
      const LinearDcdResult r = solve_linear_dcd(train.X, subset, y, std::vector<double>(y.size(), C), p, 9);
      EXPECT_TRUE(r.converged);
      expect_dcd_kkt(train.X, y, C, p, r, 1e-4);
    }
  }
}

TEST(LinearSvm, SeparatesSeparableBlobsAndPredictsByTheWeights) {
  SyntheticData train, test;
  test::small_blobs(train, test, 4.0);
  LinearSvmParams p;
  p.C = 1.0;
  LinearSvm svm(p);
  svm.train(train.X, train.labels, 4);
  EXPECT_EQ(ConfusionMatrix(train.labels, svm.predict_all(train.X), 4).overall_accuracy(), 1.0);
  EXPECT_GT(ConfusionMatrix(test.labels, svm.predict_all(test.X), 4).mean_per_class_accuracy(), 0.9);
  EXPECT_EQ(svm.weights().rows(), 4);
  EXPECT_EQ(svm.weights().cols(), 13);
  // Decision = w . scaled(x) + bias term.
  std::vector<float> xs(12);
  svm.scaler().transform(test.X.row(3).data(), xs.data());
  std::vector<double> d(4);
  svm.decisions(test.X.row(3).data(), d.data());
  double f = svm.weights()(2, 12);
  for (int j = 0; j < 12; ++j) f += svm.weights()(2, j) * xs[static_cast<std::size_t>(j)];
  EXPECT_NEAR(d[2], f, 1e-12);
}

TEST(LinearSvm, PaperDefaultsLearnAndResultsDoNotDependOnThreads) {
  SyntheticData train, test;
  test::small_blobs(train, test);
  const auto run = [&](int threads, MulticlassStrategy s) {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
    LinearSvmParams p;
    p.multiclass.strategy = s;
    LinearSvm svm(p);
    svm.train(train.X, train.labels, 4);
    EXPECT_GT(ConfusionMatrix(test.labels, svm.predict_all(test.X), 4).mean_per_class_accuracy(), 0.7);
    return svm.score_all(test.X);
  };
  EXPECT_EQ(run(1, MulticlassStrategy::one_vs_rest), run(2, MulticlassStrategy::one_vs_rest));
  EXPECT_EQ(run(1, MulticlassStrategy::one_vs_one), run(2, MulticlassStrategy::one_vs_one));
}

TEST(LinearSvm, RejectsBadParameters) {
  LinearSvmParams p;
  p.max_epochs = 0;
  EXPECT_THROW(LinearSvm{p}, std::invalid_argument);
  EXPECT_EQ(linear_loss_from_string("squared-hinge"), LinearLoss::squared_hinge);
  EXPECT_THROW(linear_loss_from_string("log"), std::invalid_argument);
}

}  // namespace
}  // namespace centrist::classifiers
