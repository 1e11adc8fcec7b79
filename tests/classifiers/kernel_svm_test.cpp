#include "classifiers/kernel_svm.hpp"

#include <stdexcept>

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "classifier_test_data.hpp"
#include "classifiers/metrics.hpp"
#include "kernels/kernel_functions.hpp"

namespace centrist::classifiers {
namespace {

TEST(KernelSvm, DefaultsAreThePapersRbfSettings) {
  const KernelSvmParams p;
  EXPECT_EQ(p.kernel.kind, kernels::KernelKind::rbf);
  EXPECT_EQ(p.kernel.gamma, 1.0 / 128.0);
  EXPECT_EQ(p.C, 8.0);
  EXPECT_EQ(p.scaling, FeatureScaling::unit_range);
  EXPECT_EQ(p.multiclass.strategy, MulticlassStrategy::one_vs_rest);
}

TEST(KernelSvm, LearnsBlobsAndDecisionsAreTheSumOverSupportVectors) {
  SyntheticData train, test;
  test::small_blobs(train, test);
  KernelSvm svm;
  svm.train(train.X, train.labels, 4);
  const double acc = ConfusionMatrix(test.labels, svm.predict_all(test.X), 4).mean_per_class_accuracy();
  EXPECT_GT(acc, 0.8);
  // Recompute one decision by hand: scale, kernel against each support vector.
  const float* x = test.X.row(0).data();
  std::vector<float> xs(12);
  svm.scaler().transform(x, xs.data());
  std::vector<double> d(4);
  svm.decisions(x, d.data());
  for (std::size_t t = 0; t < 4; ++t) {
    double f = svm.bias()(static_cast<Eigen::Index>(t));
    for (Eigen::Index s = 0; s < svm.support_vectors().rows(); ++s) {
      f += svm.coefficients()(s, static_cast<Eigen::Index>(t)) *
           kernels::rbf(xs.data(), svm.support_vectors().row(s).data(), 12, 1.0 / 128.0);
    }
    EXPECT_NEAR(d[t], f, 1e-9 * (1 + std::abs(f)));
  }
  // Scaled support vectors lie in [-1, 1].
  EXPECT_LE(svm.support_vectors().cwiseAbs().maxCoeff(), 1.0f + 1e-6f);
}

TEST(KernelSvm, EveryKernelTrainsAndRowCacheMatchesTheWholeMatrix) {
  SyntheticData train, test;
  test::small_bow(train, test);
  for (kernels::KernelKind kind : {kernels::KernelKind::linear, kernels::KernelKind::hik, kernels::KernelKind::chi2,
                                   kernels::KernelKind::rbf}) {
    KernelSvmParams p;
    p.kernel = {kind, 0.02};
    p.scaling = FeatureScaling::none;
    p.C = 1.0;
    KernelSvm whole(p);
    whole.train(train.X, train.labels, 5);
    EXPECT_GT(ConfusionMatrix(test.labels, whole.predict_all(test.X), 5).mean_per_class_accuracy(), 0.5)
        << kernels::to_string(kind);
    if (kind == kernels::KernelKind::rbf) {
      p.cache_mb = 1e-3;
      KernelSvm cached(p);
      cached.train(train.X, train.labels, 5);
      EXPECT_EQ(whole.coefficients(), cached.coefficients());
    }
  }
}

TEST(KernelSvm, ResultsDoNotDependOnTheNumberOfThreads) {
  SyntheticData train, test;
  test::small_blobs(train, test);
  const auto run = [&](int threads) {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
    KernelSvm svm;
    svm.train(train.X, train.labels, 4);
    return svm.score_all(test.X);
  };
  EXPECT_EQ(run(1), run(2));
}

// score_all scores blocks of rows over tiles of support vectors; it must
// give exactly what scores() gives row by row (votes, one-vs-rest decisions
// and probabilities; scaled and unscaled features).
TEST(KernelSvm, BatchScoresEqualRowScores) {
  SyntheticData train, test;
  // Overlapping blobs, 160 training samples: over 64 support vectors (several tiles).
  split_per_class(synthetic_blobs(4, 60, 12, 0.5, 5), 4, 40, train, test);
  RowMatrixXf queries(3 * test.X.rows(), test.X.cols());
  queries << test.X, 0.5f * test.X, train.X.topRows(test.X.rows());
  ASSERT_GT(queries.rows(), 2 * Classifier::kScoreBlock);
  for (int variant = 0; variant < 4; ++variant) {
    KernelSvmParams p;
    p.multiclass.strategy = variant == 0 ? MulticlassStrategy::one_vs_rest : MulticlassStrategy::one_vs_one;
    p.probability = variant == 2;
    if (variant == 3) {
      p.scaling = FeatureScaling::none;
      p.kernel = {kernels::KernelKind::hik};
    }
    KernelSvm svm(p);
    svm.train(train.X, train.labels, 4);
    ASSERT_GT(svm.support_vectors().rows(), 64);  // more than one tile of support vectors
    const RowMatrixXf all = svm.score_all(queries);
    for (Eigen::Index i = 0; i < queries.rows(); ++i) {
      ASSERT_EQ(Eigen::VectorXf(all.row(i).transpose()), svm.scores(queries.row(i).data()))
          << "variant " << variant << ", row " << i;
    }
  }
}

TEST(KernelSvm, RejectsBadParameters) {
  KernelSvmParams p;
  p.kernel.gamma = 0;
  EXPECT_THROW(KernelSvm{p}, std::invalid_argument);
  p = {};
  p.C = -1;
  EXPECT_THROW(p.validate(), std::invalid_argument);
  KernelSvm svm;
  EXPECT_THROW(svm.score_all(RowMatrixXf::Ones(2, 2)), std::logic_error);
}

}  // namespace
}  // namespace centrist::classifiers
