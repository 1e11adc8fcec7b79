#include "classifiers/hik_svm.hpp"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "classifier_test_data.hpp"
#include "classifiers/metrics.hpp"
#include "core/model_file.hpp"

namespace centrist::classifiers {
namespace {

double accuracy(const Classifier& c, const SyntheticData& test) {
  return ConfusionMatrix(test.labels, c.predict_all(test.X), c.num_classes()).mean_per_class_accuracy();
}

// The small bag-of-words problem with L1-normalised rows, as the pyramid
// histograms are.
struct NormalisedBow {
  SyntheticData train, test;
  kernels::RowMatrixXf train_x, test_x;
  NormalisedBow() {
    test::small_bow(train, test);
    train_x = test::l1_normalised(train.X);
    test_x = test::l1_normalised(test.X);
  }
};

TEST(HikSvm, LearnsBagOfWordsClasses) {
  SyntheticData train, test;
  test::small_bow(train, test);
  const HikSvm svm = train_hik_svm(train.X, train.labels, 5);
  EXPECT_TRUE(svm.trained());
  EXPECT_EQ(svm.num_classes(), 5);
  EXPECT_EQ(svm.dimension(), 24 * 31);
  EXPECT_EQ(svm.tasks().size(), 5u);
  for (const SmoStats& s : svm.solver_stats()) EXPECT_TRUE(s.converged);
  EXPECT_GT(accuracy(svm, test), 0.6) << "chance is 0.2";
  EXPECT_EQ(accuracy(svm, train), 1.0) << "separable training set";
}

TEST(HikSvm, FastExactDecisionsEqualTheNaiveSum) {
  SyntheticData train, test;
  test::small_bow(train, test);
  for (const bool normalise : {false, true}) {
    const kernels::RowMatrixXf Xtr = normalise ? test::l1_normalised(train.X) : train.X;
    const kernels::RowMatrixXf Xte = normalise ? test::l1_normalised(test.X) : test.X;
    HikSvmParams p;
    p.C = normalise ? 100.0 : 1.0;
    const HikSvm svm = train_hik_svm(Xtr, train.labels, 5, p);
    std::vector<double> fast(5), naive(5);
    for (Eigen::Index i = 0; i < Xte.rows(); ++i) {
      svm.decisions(Xte.row(i).data(), fast.data());
      svm.naive_decisions(Xte.row(i).data(), naive.data());
      double scale = 1;
      for (double v : naive) scale = std::max(scale, std::abs(v));
      for (std::size_t t = 0; t < 5; ++t) ASSERT_NEAR(fast[t], naive[t], 1e-5 * scale) << "sample " << i;
      const auto arg = [](const std::vector<double>& v) { return std::max_element(v.begin(), v.end()) - v.begin(); };
      EXPECT_EQ(arg(fast), arg(naive));
    }
  }
}

TEST(HikSvm, EveryEvaluationGivesTheNaiveSum) {
  const NormalisedBow data;
  const kernels::RowMatrixXf& Xtr = data.train_x;
  const kernels::RowMatrixXf& Xte = data.test_x;
  const SyntheticData& train = data.train;
  HikSvmParams p;
  p.C = 100.0;
  for (const HikEvaluation e : {HikEvaluation::direct, HikEvaluation::exact}) {
    p.evaluation = e;
    const HikSvm svm = train_hik_svm(Xtr, train.labels, 5, p);
    std::vector<double> fast(5), naive(5);
    for (Eigen::Index i = 0; i < Xte.rows(); ++i) {
      svm.decisions(Xte.row(i).data(), fast.data());
      svm.naive_decisions(Xte.row(i).data(), naive.data());
      for (std::size_t t = 0; t < 5; ++t) ASSERT_NEAR(fast[t], naive[t], 1e-5 * (1.0 + std::abs(naive[t]))) << to_string(e);
    }
  }
}

TEST(HikSvm, DirectScoresOfABlockAreThoseOfEachQueryAlone) {
  const NormalisedBow data;
  const kernels::RowMatrixXf& Xtr = data.train_x;
  const kernels::RowMatrixXf& Xte = data.test_x;
  const SyntheticData& train = data.train;
  HikSvmParams p;
  p.C = 100.0;
  const HikSvm svm = train_hik_svm(Xtr, train.labels, 5, p);
  ASSERT_EQ(svm.params().evaluation, HikEvaluation::direct);
  const kernels::RowMatrixXf all = svm.score_all(Xte);  // blocks of 16 queries
  for (Eigen::Index i = 0; i < Xte.rows(); ++i) {
    const Eigen::VectorXf one = svm.scores(Xte.row(i).data());
    for (int c = 0; c < 5; ++c) ASSERT_EQ(all(i, c), one(c)) << "row " << i;  // the same bits
  }
  // The inverted index is all it holds: no Maji-Berg tables were built.
  const std::size_t direct_bytes = svm.prediction_memory_bytes();
  EXPECT_GT(direct_bytes, 0u);  // the index, built by the predictions above
  const std::size_t sv_bytes = svm.support_vectors().nnz() * 8;
  EXPECT_LE(direct_bytes, sv_bytes + 8 * (static_cast<std::size_t>(Xte.cols()) + 1));
  (void)svm.evaluator();  // built on demand
  EXPECT_GT(svm.prediction_memory_bytes(), direct_bytes);
}

TEST(HikSvm, AFreshModelsFirstQueriesReadTheSupportVectorsWithTheIndexBits) {
  const NormalisedBow data;
  HikSvmParams p;
  p.C = 100.0;
  const HikSvm trained = train_hik_svm(data.train_x, data.train.labels, 5, p);
  // The two kernel-row paths on their own: the same bits for every query.
  const HikPostings index(trained.support_vectors());
  std::vector<float> by_rows(index.vectors()), by_index(index.vectors());
  for (Eigen::Index i = 0; i < data.test_x.rows(); ++i) {
    hik_kernel_row(trained.support_vectors(), data.test_x.row(i).data(), by_rows.data());
    index.kernel_row(data.test_x.row(i).data(), by_index.data());
    ASSERT_EQ(by_rows, by_index) << "query " << i;
  }
  // A loaded model answers its first queries without building the index
  // (a one-image prediction), then builds it; the scores do not change.
  const HikSvm loaded =
      core::deserialize_from_string<HikSvm>(core::serialize_to_string(trained, core::ArchiveFormat::binary),
                                            core::ArchiveFormat::binary);
  const std::size_t nothing_built = loaded.prediction_memory_bytes();
  const Eigen::VectorXf first = loaded.scores(data.test_x.row(0).data());
  EXPECT_EQ(loaded.prediction_memory_bytes(), nothing_built) << "one query built the inverted index";
  const kernels::RowMatrixXf all = loaded.score_all(data.test_x);
  EXPECT_GT(loaded.prediction_memory_bytes(), nothing_built) << "a batch should use the index";
  EXPECT_EQ(all, trained.score_all(data.test_x));
  for (int c = 0; c < 5; ++c) EXPECT_EQ(first(c), all(0, c));
}

TEST(HikSvm, NegativeQueriesTakeTheNaivePath) {
  SyntheticData train, test;
  test::small_bow(train, test);
  const HikSvm svm = train_hik_svm(train.X, train.labels, 5);
  kernels::RowMatrixXf q = test.X.topRows(3);
  q(1, 7) = -0.5f;
  std::vector<double> fast(5), naive(5);
  svm.decisions(q.row(1).data(), fast.data());
  svm.naive_decisions(q.row(1).data(), naive.data());
  EXPECT_EQ(fast, naive);
  const kernels::RowMatrixXf block = svm.score_all(q);
  for (Eigen::Index i = 0; i < 3; ++i) {
    const Eigen::VectorXf one = svm.scores(q.row(i).data());
    for (int c = 0; c < 5; ++c) EXPECT_EQ(block(i, c), one(c));
  }
}

TEST(HikSvm, TableEvaluationStaysWithinItsBoundAndPredictsAlike) {
  const NormalisedBow data;
  const kernels::RowMatrixXf& Xtr = data.train_x;
  const kernels::RowMatrixXf& Xte = data.test_x;
  const SyntheticData& train = data.train;
  HikSvmParams p;
  p.C = 100.0;
  HikSvm exact = train_hik_svm(Xtr, train.labels, 5, p);
  HikSvm table = exact;
  table.set_evaluation(HikEvaluation::table, 64);
  const kernels::HikSumTable check(exact.evaluator(), 64);
  std::vector<double> a(5), b(5), bound(5);
  int same = 0;
  for (Eigen::Index i = 0; i < Xte.rows(); ++i) {
    exact.decisions(Xte.row(i).data(), a.data());
    table.decisions(Xte.row(i).data(), b.data());
    check.error_bound(Xte.row(i).data(), bound.data());
    for (std::size_t t = 0; t < 5; ++t) EXPECT_LE(std::abs(a[t] - b[t]), bound[t] + 1e-9);
    same += exact.predict(Xte.row(i).data()) == table.predict(Xte.row(i).data());
  }
  EXPECT_GE(same, Xte.rows() - 2);
  EXPECT_GT(table.prediction_memory_bytes(), exact.prediction_memory_bytes());
}

TEST(HikSvm, OnDemandKernelRowsGiveTheSameModel) {
  SyntheticData train, test;
  test::small_bow(train, test);
  const HikSvm whole = train_hik_svm(train.X, train.labels, 5);
  HikSvmParams p;
  p.cache_mb = 1e-3;  // the 100 x 100 matrix (40 kB) does not fit: rows on demand
  const HikSvm rows = train_hik_svm(train.X, train.labels, 5, p);
  EXPECT_EQ(whole.coefficients(), rows.coefficients());
  EXPECT_EQ(whole.bias(), rows.bias());
  EXPECT_EQ(whole.score_all(test.X), rows.score_all(test.X));
}

TEST(HikSvm, OneVsOneAndClassWeights) {
  SyntheticData train, test;
  test::small_bow(train, test);
  HikSvmParams p;
  p.multiclass.strategy = MulticlassStrategy::one_vs_one;
  const HikSvm ovo = train_hik_svm(train.X, train.labels, 5, p);
  EXPECT_EQ(ovo.tasks().size(), 10u);
  EXPECT_GT(accuracy(ovo, test), 0.6);
  // Votes: every test sample casts 10 votes.
  const RowMatrixXf votes = ovo.score_all(test.X);
  for (Eigen::Index i = 0; i < votes.rows(); ++i) EXPECT_EQ(votes.row(i).sum(), 10.0f);
  // A heavy weight on class 0 with a small C moves decisions towards class 0.
  HikSvmParams w;
  w.C = 0.002;
  const HikSvm plain = train_hik_svm(train.X, train.labels, 5, w);
  w.multiclass.class_weights = {50, 1, 1, 1, 1};
  const HikSvm weighted = train_hik_svm(train.X, train.labels, 5, w);
  const auto count0 = [&](const HikSvm& s) {
    const auto pred = s.predict_all(test.X);
    return std::count(pred.begin(), pred.end(), 0);
  };
  EXPECT_GT(count0(weighted), count0(plain));
}

TEST(HikSvm, ResultsDoNotDependOnTheNumberOfThreads) {
  SyntheticData train, test;
  test::small_bow(train, test);
  const auto run = [&](int threads, MulticlassStrategy strategy) {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
    HikSvmParams p;
    p.multiclass.strategy = strategy;
    return train_hik_svm(train.X, train.labels, 5, p).score_all(test.X);
  };
  for (MulticlassStrategy s : {MulticlassStrategy::one_vs_rest, MulticlassStrategy::one_vs_one}) {
    EXPECT_EQ(run(1, s), run(2, s));
  }
}

TEST(HikSvm, RejectsBadParametersAndInput) {
  HikSvmParams p;
  p.C = 0;
  EXPECT_THROW(HikSvm{p}, std::invalid_argument);
  p = {};
  p.table_knots = 1;
  EXPECT_THROW(p.validate(), std::invalid_argument);
  HikSvm svm;
  float x[3] = {1, 2, 3};
  float out[2];
  EXPECT_THROW(svm.scores(x, out), std::logic_error);
  const RowMatrixXf X = RowMatrixXf::Ones(4, 3);
  EXPECT_THROW(svm.train(X, {0, 1, 1}, 2), std::invalid_argument);        // sizes
  EXPECT_THROW(svm.train(X, {0, 1, 1, 2}, 2), std::invalid_argument);     // label range
  EXPECT_THROW(svm.train(X, {0, 0, 0, 0}, 2), std::invalid_argument);     // class 1 missing
  RowMatrixXf bad = X;
  bad(1, 1) = NAN;
  EXPECT_THROW(svm.train(bad, {0, 1, 0, 1}, 2), std::invalid_argument);  // non-finite
  EXPECT_EQ(hik_evaluation_from_string("table"), HikEvaluation::table);
  EXPECT_THROW(hik_evaluation_from_string("fast"), std::invalid_argument);
}

}  // namespace
}  // namespace centrist::classifiers
