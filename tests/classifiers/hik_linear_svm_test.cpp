// HikLinearSvm: the decision function is the linear model on the mapped
// features, it separates separable histograms, it agrees with the exact HIK
// SVM on bag-of-words data, results do not depend on the threads, bad input
// is refused, and it is cross-validated like the other SVMs.
#include "classifiers/hik_linear_svm.hpp"

#include <vector>

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "classifier_test_data.hpp"
#include "classifiers/cross_validation.hpp"
#include "classifiers/hik_svm.hpp"
#include "classifiers/metrics.hpp"
#include "core/random.hpp"

namespace centrist::classifiers {
namespace {

double accuracy(const Classifier& c, const SyntheticData& d, int classes) {
  return ConfusionMatrix(d.labels, c.predict_all(d.X), classes).mean_per_class_accuracy();
}

HikLinearSvmParams with_map(HikMapKind kind) {
  HikLinearSvmParams p;
  p.map.kind = kind;
  return p;
}

TEST(HikLinearSvm, DefaultsAndValidation) {
  const HikLinearSvmParams p;
  EXPECT_EQ(p.loss, LinearLoss::squared_hinge);
  EXPECT_EQ(p.C, 4.0);
  EXPECT_EQ(p.multiclass.strategy, MulticlassStrategy::one_vs_rest);
  EXPECT_NO_THROW(p.validate());
  EXPECT_EQ(to_string(ClassifierKind::hik_linear), "hik-linear");
  EXPECT_EQ(classifier_kind_from_string("hik-linear"), ClassifierKind::hik_linear);
  HikLinearSvmParams bad;
  bad.C = 0;
  EXPECT_THROW(HikLinearSvm{bad}, std::invalid_argument);
  bad = {};
  bad.map.order = 0;
  EXPECT_THROW(HikLinearSvm{bad}, std::invalid_argument);
  bad = {};
  bad.max_epochs = 0;
  EXPECT_THROW(HikLinearSvm{bad}, std::invalid_argument);
}

// The decision value is the bias plus the weights times the mapped values,
// computed here densely from the map and the weight matrix.
TEST(HikLinearSvm, DecisionsAreTheLinearModelOnTheMappedFeatures) {
  SyntheticData train, test;
  test::small_bow(train, test);
  for (HikMapKind kind : {HikMapKind::homogeneous, HikMapKind::piecewise}) {
    HikLinearSvm svm(with_map(kind));
    svm.train(train.X, train.labels, 5);
    const HikFeatureMap& m = svm.feature_map();
    const RowMatrixXd& W = svm.weights();
    ASSERT_EQ(static_cast<std::size_t>(W.rows()), m.output_dimension() + 1);
    ASSERT_EQ(W.cols(), 5);
    std::vector<float> psi(m.width());
    for (Eigen::Index i = 0; i < 5; ++i) {
      std::vector<double> expected(5);
      for (Eigen::Index t = 0; t < 5; ++t) expected[static_cast<std::size_t>(t)] = W(W.rows() - 1, t);
      for (Eigen::Index j = 0; j < test.X.cols(); ++j) {
        const auto dim = static_cast<std::uint32_t>(j);
        const std::size_t n = m.map_value(dim, test.X(i, j), psi.data());
        for (std::size_t k = 0; k < n; ++k)
          for (Eigen::Index t = 0; t < 5; ++t)
            expected[static_cast<std::size_t>(t)] += psi[k] * W(static_cast<Eigen::Index>(m.offset(dim) + k), t);
      }
      std::vector<double> got(5);
      svm.decisions(test.X.row(i).data(), got.data());
      for (std::size_t t = 0; t < 5; ++t) EXPECT_NEAR(got[t], expected[t], 1e-9 * (1 + std::abs(expected[t])));
      const Eigen::VectorXf s = svm.scores(test.X.row(i).data());
      for (std::size_t t = 0; t < 5; ++t) EXPECT_EQ(s(static_cast<Eigen::Index>(t)), static_cast<float>(got[t]));
    }
  }
}

// Each class fills its own block of dimensions: separable by the kernel.
TEST(HikLinearSvm, SeparatesSeparableHistograms) {
  constexpr int classes = 3, per_class = 20, block = 10;
  core::Rng rng(4);
  RowMatrixXf X = RowMatrixXf::Zero(classes * per_class, classes * block);
  std::vector<int> labels;
  for (int c = 0; c < classes; ++c) {
    for (int i = 0; i < per_class; ++i) {
      const Eigen::Index r = c * per_class + i;
      for (int j = 0; j < classes * block; ++j) {
        const bool own = j / block == c;
        if (own || rng.uniform() < 0.2) X(r, j) = static_cast<float>(rng.uniform() * (own ? 1.0 : 0.3));
      }
      labels.push_back(c);
    }
  }
  for (HikMapKind kind : {HikMapKind::homogeneous, HikMapKind::piecewise}) {
    HikLinearSvm svm(with_map(kind));
    svm.train(X, labels, classes);
    EXPECT_EQ(svm.predict_all(X), labels) << to_string(kind);
    for (int e : svm.epochs()) EXPECT_LT(e, svm.params().max_epochs);
  }
}

TEST(HikLinearSvm, AgreesWithTheExactHikSvmOnBagOfWords) {
  SyntheticData train, test;
  test::small_bow(train, test);
  const HikSvm exact = train_hik_svm(train.X, train.labels, 5);
  const double exact_acc = accuracy(exact, test, 5);
  const std::vector<int> exact_pred = exact.predict_all(test.X);
  for (HikMapKind kind : {HikMapKind::homogeneous, HikMapKind::piecewise}) {
    HikLinearSvm svm(with_map(kind));
    svm.train(train.X, train.labels, 5);
    EXPECT_GE(accuracy(svm, test, 5), exact_acc - 0.05) << to_string(kind);
    const std::vector<int> pred = svm.predict_all(test.X);
    int same = 0;
    for (std::size_t i = 0; i < pred.size(); ++i) same += pred[i] == exact_pred[i];
    EXPECT_GE(same, static_cast<int>(0.85 * static_cast<double>(pred.size()))) << to_string(kind);
  }
}

TEST(HikLinearSvm, ResultsDoNotDependOnThreads) {
  SyntheticData train, test;
  test::small_bow(train, test);
  for (HikMapKind kind : {HikMapKind::homogeneous, HikMapKind::piecewise}) {
    RowMatrixXd weights[2];
    RowMatrixXf scores[2];
    for (int threads : {1, 2}) {
      tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
      HikLinearSvm svm(with_map(kind));
      svm.train(train.X, train.labels, 5);
      weights[threads - 1] = svm.weights();
      scores[threads - 1] = svm.score_all(test.X);
    }
    EXPECT_EQ(weights[0], weights[1]) << to_string(kind);
    EXPECT_EQ(scores[0], scores[1]) << to_string(kind);
  }
}

TEST(HikLinearSvm, OneVsOneAndClassWeightsTrain) {
  SyntheticData train, test;
  test::small_bow(train, test);
  HikLinearSvmParams p;
  p.multiclass.strategy = MulticlassStrategy::one_vs_one;
  p.multiclass.class_weights = {1, 2, 1, 1, 0.5};
  HikLinearSvm svm(p);
  svm.train(train.X, train.labels, 5);
  EXPECT_EQ(svm.tasks().size(), 10u);
  EXPECT_EQ(svm.weights().cols(), 10);
  EXPECT_GT(accuracy(svm, test, 5), 0.5);
}

TEST(HikLinearSvm, RefusesNegativeFeaturesAndUntrainedUse) {
  SyntheticData train, test;
  test::small_bow(train, test);
  RowMatrixXf X = train.X;
  X(3, 7) = -0.5f;
  HikLinearSvm svm;
  try {
    svm.train(X, train.labels, 5);
    FAIL() << "trained on a negative feature";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("non-negative"), std::string::npos) << m;
    EXPECT_NE(m.find("sample 3"), std::string::npos) << m;
    EXPECT_NE(m.find("dimension 7"), std::string::npos) << m;
  }
  EXPECT_FALSE(svm.trained());
  std::vector<double> out(5);
  EXPECT_THROW(svm.decisions(train.X.row(0).data(), out.data()), std::logic_error);
  EXPECT_THROW(svm.score_all(train.X), std::logic_error);
}

TEST(HikLinearSvm, CrossValidatesItsC) {
  SyntheticData train, test;
  test::small_bow(train, test);
  CvParams cv;
  cv.folds = 3;
  cv.C_grid = {0.5, 8.0};
  const CvResult r = cross_validate(HikLinearSvmParams{}, train.X, train.labels, 5, cv);
  ASSERT_EQ(r.points.size(), 2u);
  ASSERT_TRUE(std::holds_alternative<HikLinearSvmParams>(r.chosen));
  EXPECT_EQ(std::get<HikLinearSvmParams>(r.chosen).C, r.best_point().C);
  for (const CvPoint& p : r.points) EXPECT_GT(p.mean_per_class_accuracy, 0.3);
  EXPECT_EQ(default_C_grid(ClassifierKind::hik_linear), default_C_grid(ClassifierKind::hik_svm));
}

}  // namespace
}  // namespace centrist::classifiers
