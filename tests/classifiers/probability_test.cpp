// Probability output (LIBSVM -b 1): Platt's sigmoid fit, pairwise coupling,
// the internal cross-validation folds, and KernelSvm with probability on
// (probabilities, determinism, model files including version-0 archives).
#include "classifiers/probability.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

#include <Eigen/Dense>
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "classifier_test_data.hpp"
#include "classifiers/kernel_svm.hpp"
#include "classifiers/metrics.hpp"
#include "core/model_file.hpp"

namespace centrist::classifiers {
namespace {

// Held-out decision values of LIBSVM 3.24's internal 5-fold cross-validation
// (svm_binary_svc_probability) on a 30-sample 1-D problem (RBF gamma 0.5,
// C = 2, srand(7)), and the (probA, probB) that svm_train fitted to them.
// Computed by a throw-away program linked with libsvm-dev (the folds
// replicated from its rand() calls, each sub-model's objective checked equal
// to LIBSVM's own), not part of the project.
const std::vector<double> kLibsvmDecisions{
    -1.3288068779236104, -0.54642962290850217, -0.33716376908062162, -0.13431213721476037, 0.30476886284405003,
    -0.72587990934184377, 0.70478887302666227, 0.81859110481874386, 0.88023359117867894, 1.1188951811012333,
    -0.093158875084181997, 1.2916672387573129, 1.0649759040650282, 0.89774991866550247, -1.2251252574609126,
    -1.0660396776522409, -0.69411452496573989, -1.1184513902470896, -1.0417583560281842, -0.88423128059090339,
    -1.0280864243529313, -0.84537690304804836, -0.33882740923548527, -0.12017588650562194, -1.0599839467977445,
    -0.2692223587250237, 0.13775417516062172, 0.68372383318111285, -1.1086682380647925, 0.5532678737998532};
constexpr double kLibsvmA = -1.3151335945705942;
constexpr double kLibsvmB = -0.10054349623931744;

std::vector<int> libsvm_labels() {
  std::vector<int> y(30, -1);
  for (int i = 0; i < 14; ++i) y[static_cast<std::size_t>(i)] = 1;
  return y;
}

TEST(SigmoidTrain, MatchesLibsvmOnItsCrossValidationDecisionValues) {
  const Sigmoid s = sigmoid_train(kLibsvmDecisions, libsvm_labels());
  EXPECT_NEAR(s.A, kLibsvmA, 1e-12);
  EXPECT_NEAR(s.B, kLibsvmB, 1e-12);
}

TEST(SigmoidTrain, TwoDecisionLevelsFitTheRegularisedTargetsExactly) {
  // f = +1: 6 positives, 2 negatives; f = -1: 1 positive, 5 negatives.
  // N+ = N- = 7: targets 8/9 and 1/9. Two parameters fit two levels exactly:
  // P(+ | 1) = (6 * 8/9 + 2 * 1/9) / 8 = 25/36, P(+ | -1) = (8/9 + 5/9) / 6 = 13/54,
  // and A f + B = log((1 - P) / P).
  std::vector<double> f;
  std::vector<int> y;
  const auto add = [&](double v, int label, int count) {
    for (int i = 0; i < count; ++i) {
      f.push_back(v);
      y.push_back(label);
    }
  };
  add(1.0, 1, 6);
  add(-1.0, 1, 1);
  add(1.0, -1, 2);
  add(-1.0, -1, 5);
  const double at_plus = std::log(11.0 / 25.0);
  const double at_minus = std::log(41.0 / 13.0);
  const Sigmoid s = sigmoid_train(f, y);
  // Newton stops at a gradient below 1e-5 (LIBSVM's eps).
  EXPECT_NEAR(s.A, (at_plus - at_minus) / 2.0, 1e-5);
  EXPECT_NEAR(s.B, (at_plus + at_minus) / 2.0, 1e-5);
  EXPECT_NEAR(sigmoid_predict(1.0, s), 25.0 / 36.0, 1e-6);
  EXPECT_NEAR(sigmoid_predict(-1.0, s), 13.0 / 54.0, 1e-6);
}

TEST(SigmoidTrain, OneLabelOnlyGivesTheRegularisedPrior) {
  // All positive: the target (N+ + 1) / (N+ + 2) everywhere; constant f means A is free
  // (stays 0 with the sigma ridge), and 1 / (1 + exp(B)) reaches the target.
  const Sigmoid s = sigmoid_train(std::vector<double>(8, 0.0), std::vector<int>(8, 1));
  EXPECT_NEAR(sigmoid_predict(0.0, s), 9.0 / 10.0, 1e-6);
}

TEST(SigmoidTrain, RejectsBadInput) {
  EXPECT_THROW(sigmoid_train({}, {}), std::invalid_argument);
  EXPECT_THROW(sigmoid_train({1.0, 2.0}, {1}), std::invalid_argument);
  EXPECT_THROW(sigmoid_train({1.0, std::nan("")}, {1, -1}), std::invalid_argument);
}

TEST(SigmoidPredict, IsStableAndSymmetric) {
  EXPECT_EQ(sigmoid_predict(0.0, {0.0, 0.0}), 0.5);
  for (double f : {-1e308, -800.0, -3.0, 0.25, 40.0, 800.0, 1e308}) {
    const Sigmoid s{-1.5, 0.0};
    const double p = sigmoid_predict(f, s);
    EXPECT_TRUE(std::isfinite(p)) << f;
    EXPECT_GE(p, 0.0);
    EXPECT_LE(p, 1.0);
    EXPECT_NEAR(p + sigmoid_predict(-f, s), 1.0, 1e-15) << f;
  }
  EXPECT_EQ(sigmoid_predict(800.0, {-1.0, 0.0}), 1.0);
  EXPECT_EQ(sigmoid_predict(-800.0, {-1.0, 0.0}), 0.0);
  // No cancellation: a tiny probability keeps its relative precision.
  EXPECT_NEAR(sigmoid_predict(-40.0, {-1.0, 0.0}) / std::exp(-40.0), 1.0, 1e-12);
}

RowMatrixXd pairwise_matrix(int k, const std::vector<double>& upper) {
  RowMatrixXd R = RowMatrixXd::Zero(k, k);
  std::size_t t = 0;
  for (int i = 0; i < k; ++i)
    for (int j = i + 1; j < k; ++j) {
      R(i, j) = upper[t++];
      R(j, i) = 1.0 - R(i, j);
    }
  return R;
}

TEST(CouplePairwise, MatchesLibsvm) {
  // r_01, r_02, r_12 and LIBSVM 3.24's svm_predict_probability output for
  // them (throw-away program: a 3-class model with hand-set sigmoids).
  struct Case {
    std::vector<double> r, p;
  };
  const Case cases[] = {
      {{0.8388910560624312, 0.8498382825857429, 0.73836735548569088},
       {0.74208047532133914, 0.15765173310108166, 0.10026779157757917}},
      {{0.20587037862218846, 0.59868764188384771, 0.59568074812154781},
       {0.20469515078609862, 0.53052194972860833, 0.26478289948529254}},
      {{0.022977370846688029, 0.33924361625422794, 0.46692339573375441},
       {0.091490094914564127, 0.45742063697867491, 0.45108926810676064}},
  };
  for (const Case& c : cases) {
    const std::vector<double> p = couple_pairwise(pairwise_matrix(3, c.r));
    ASSERT_EQ(p.size(), 3u);
    for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(p[i], c.p[i], 1e-15) << i;
  }
}

TEST(CouplePairwise, ApproachesTheExactOptimumOfMethodTwo) {
  // Method 2 minimises p^T Q p subject to sum p = 1: p = Q^-1 e / (e^T Q^-1 e).
  const RowMatrixXd R = pairwise_matrix(3, {0.6, 0.7, 0.55});
  Eigen::Matrix3d Q = Eigen::Matrix3d::Zero();
  for (int t = 0; t < 3; ++t)
    for (int j = 0; j < 3; ++j)
      if (j != t) {
        Q(t, t) += R(j, t) * R(j, t);
        Q(t, j) = -R(j, t) * R(t, j);
      }
  const Eigen::Vector3d x = Q.ldlt().solve(Eigen::Vector3d::Ones());
  const Eigen::Vector3d exact = x / x.sum();
  const std::vector<double> p = couple_pairwise(R);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(p[static_cast<std::size_t>(i)], exact(i), 2e-3) << i;
  // Hand check of the ordering: class 0 beats both others.
  EXPECT_GT(p[0], p[1]);
  EXPECT_GT(p[1], p[2]);
}

TEST(CouplePairwise, ConsistentPairwiseProbabilitiesRecoverP) {
  for (const std::vector<double>& truth : {std::vector<double>{0.5, 0.3, 0.2}, std::vector<double>{0.1, 0.4, 0.15, 0.05, 0.3},
                                           std::vector<double>{0.25, 0.25, 0.25, 0.25}}) {
    const int k = static_cast<int>(truth.size());
    RowMatrixXd R = RowMatrixXd::Zero(k, k);
    for (int i = 0; i < k; ++i)
      for (int j = 0; j < k; ++j)
        if (i != j) R(i, j) = truth[static_cast<std::size_t>(i)] / (truth[static_cast<std::size_t>(i)] + truth[static_cast<std::size_t>(j)]);
    const std::vector<double> p = couple_pairwise(R);
    for (int i = 0; i < k; ++i) EXPECT_NEAR(p[static_cast<std::size_t>(i)], truth[static_cast<std::size_t>(i)], 1e-3) << k << " " << i;
    EXPECT_NEAR(std::accumulate(p.begin(), p.end(), 0.0), 1.0, 1e-15);
  }
}

TEST(CouplePairwise, SumsToOneAndRejectsBadInput) {
  EXPECT_EQ(couple_pairwise(RowMatrixXd::Zero(1, 1)), std::vector<double>{1.0});
  // Extreme (clipped) pairwise values.
  const std::vector<double> p = couple_pairwise(pairwise_matrix(4, {1e-7, 1 - 1e-7, 0.5, 1e-7, 1 - 1e-7, 0.3}));
  double sum = 0;
  for (double v : p) {
    EXPECT_GE(v, 0.0);
    sum += v;
  }
  EXPECT_NEAR(sum, 1.0, 1e-15);
  EXPECT_THROW(couple_pairwise(RowMatrixXd::Zero(2, 3)), std::invalid_argument);
  EXPECT_THROW(couple_pairwise(RowMatrixXd::Zero(0, 0)), std::invalid_argument);
  EXPECT_THROW(couple_pairwise(pairwise_matrix(3, {0.5, 1.0, 0.5})), std::invalid_argument);
}

TEST(ProbabilityFolds, AreLibsvmsContiguousBlocksOfASeededPermutation) {
  for (std::size_t n : {std::size_t{3}, std::size_t{10}, std::size_t{37}}) {
    const std::vector<int> fold = probability_folds(n, 5, 11);
    ASSERT_EQ(fold.size(), n);
    std::vector<std::size_t> count(5, 0);
    for (int f : fold) ++count[static_cast<std::size_t>(f)];
    for (std::size_t f = 0; f < 5; ++f) EXPECT_EQ(count[f], (f + 1) * n / 5 - f * n / 5) << n << " fold " << f;
    EXPECT_EQ(probability_folds(n, 5, 11), fold);
  }
  EXPECT_NE(probability_folds(37, 5, 11), probability_folds(37, 5, 12));
  EXPECT_THROW(probability_folds(10, 1, 0), std::invalid_argument);
}

KernelSvmParams probability_params() {
  KernelSvmParams p;
  p.kernel.gamma = 0.05;
  p.multiclass.strategy = MulticlassStrategy::one_vs_one;
  p.probability = true;
  return p;
}

TEST(KernelSvmProbability, ScoresAreCoupledProbabilitiesThatSumToOne) {
  SyntheticData train, test;
  test::small_blobs(train, test, 1.0);
  KernelSvm svm(probability_params());
  svm.train(train.X, train.labels, 4);
  ASSERT_EQ(svm.sigmoids().size(), 6u);
  for (const Sigmoid& s : svm.sigmoids()) EXPECT_LT(s.A, 0.0) << "larger decision values mean the first class";
  for (Eigen::Index i = 0; i < test.X.rows(); ++i) {
    const float* x = test.X.row(i).data();
    std::vector<double> p(4), d(6);
    svm.probabilities(x, p.data());
    EXPECT_NEAR(std::accumulate(p.begin(), p.end(), 0.0), 1.0, 1e-12);
    // By hand: clipped sigmoids of the decision values, coupled.
    svm.decisions(x, d.data());
    RowMatrixXd R = RowMatrixXd::Zero(4, 4);
    for (std::size_t t = 0; t < 6; ++t) {
      const double r = std::clamp(sigmoid_predict(d[t], svm.sigmoids()[t]), 1e-7, 1 - 1e-7);
      R(svm.tasks()[t].positive, svm.tasks()[t].negative) = r;
      R(svm.tasks()[t].negative, svm.tasks()[t].positive) = 1 - r;
    }
    EXPECT_EQ(couple_pairwise(R), p);
    const Eigen::VectorXf s = svm.scores(x);
    for (int c = 0; c < 4; ++c) EXPECT_EQ(s(c), static_cast<float>(p[static_cast<std::size_t>(c)]));
    EXPECT_EQ(svm.predict(x), static_cast<int>(std::max_element(p.begin(), p.end()) - p.begin()));
  }
  // The decision values are those of the model without probability output.
  KernelSvmParams votes = probability_params();
  votes.probability = false;
  KernelSvm plain(votes);
  plain.train(train.X, train.labels, 4);
  const double acc = ConfusionMatrix(test.labels, svm.predict_all(test.X), 4).mean_per_class_accuracy();
  EXPECT_GT(acc, 0.7);  // 0.78 here, votes 0.75
  EXPECT_EQ(plain.coefficients(), svm.coefficients());
  EXPECT_TRUE(plain.sigmoids().empty());
  EXPECT_THROW(plain.probabilities(test.X.row(0).data(), std::vector<double>(4).data()), std::logic_error);
}

TEST(KernelSvmProbability, TwoClassesGiveTheSigmoidAndItsComplement) {
  SyntheticData train, test;
  test::small_blobs(train, test, 1.0);
  std::vector<int> y;
  for (int l : train.labels) y.push_back(l < 2 ? 0 : 1);
  KernelSvm svm(probability_params());
  svm.train(train.X, y, 2);
  ASSERT_EQ(svm.sigmoids().size(), 1u);
  const float* x = test.X.row(3).data();
  double d = 0;
  svm.decisions(x, &d);
  std::vector<double> p(2);
  svm.probabilities(x, p.data());
  EXPECT_EQ(p[0], std::clamp(sigmoid_predict(d, svm.sigmoids()[0]), 1e-7, 1 - 1e-7));
  EXPECT_EQ(p[1], 1.0 - p[0]);
}

TEST(KernelSvmProbability, ResultsDoNotDependOnThreadsAndTheRowCacheGivesTheSame) {
  SyntheticData train, test;
  test::small_bow(train, test);
  const auto run = [&](int threads, double cache_mb, std::uint64_t seed) {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
    KernelSvmParams p = probability_params();
    p.kernel.gamma = 1e-3;
    p.cache_mb = cache_mb;
    p.probability_seed = seed;
    KernelSvm svm(p);
    svm.train(train.X, train.labels, 5);
    return std::make_pair(svm.sigmoids(), svm.score_all(test.X));
  };
  const auto one = run(1, 1024, 0);
  EXPECT_EQ(one, run(2, 1024, 0));
  EXPECT_EQ(one, run(2, 1e-3, 0)) << "rows on demand";
  EXPECT_NE(one.first, run(2, 1024, 1).first) << "another fold seed, other folds";
}

TEST(KernelSvmProbability, OneVsRestIsRejected) {
  KernelSvmParams p = probability_params();
  p.multiclass.strategy = MulticlassStrategy::one_vs_rest;
  try {
    p.validate();
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("one-vs-one"), std::string::npos) << e.what();
  }
  EXPECT_THROW(KernelSvm{p}, std::invalid_argument);
}

TEST(KernelSvmProbability, ModelRoundTripsToIdenticalBytesAndPredictions) {
  SyntheticData train, test;
  test::small_blobs(train, test, 1.0);
  KernelSvm svm(probability_params());
  svm.train(train.X, train.labels, 4);
  const RowMatrixXf before = svm.score_all(test.X);
  for (core::ArchiveFormat f : {core::ArchiveFormat::binary, core::ArchiveFormat::text, core::ArchiveFormat::xml}) {
    const std::string bytes = core::serialize_to_string(svm, f);
    const auto loaded = core::deserialize_from_string<KernelSvm>(bytes, f);
    EXPECT_TRUE(loaded.params().probability);
    EXPECT_EQ(loaded.sigmoids(), svm.sigmoids());
    EXPECT_EQ(loaded.score_all(test.X), before);
    EXPECT_EQ(loaded.predict_all(test.X), svm.predict_all(test.X));
    EXPECT_EQ(core::serialize_to_string(loaded, f), bytes);
  }
  // A probability model whose sigmoids are missing is refused.
  std::string xml = core::serialize_to_string(svm, core::ArchiveFormat::xml);
  const std::size_t at = xml.find("<sigmoid_A>");
  ASSERT_NE(at, std::string::npos);
  xml.replace(xml.find("<count>6</count>", at), 16, "<count>5</count>");
  EXPECT_ANY_THROW(core::deserialize_from_string<KernelSvm>(xml, core::ArchiveFormat::xml));
}

// A text archive written by the code before probability output (KernelSvm and
// KernelSvmParams version 0): RBF gamma 0.5, C = 2, unit-range scaling,
// one-vs-one, 3 classes in 2-D, with the decision values that code gave for
// four samples (throw-away program built from commit c2ccf75^).
constexpr const char* kVersion0Archive =
    "22 serialization::archive 18 0 0 0 0 0 0 3 rbf 5.00000000000000000e-01 2.00000000000000000e+00 10 unit-range 0 0 "
    "1.00000000000000002e-03 10000000 1 0 0 10 one-vs-one 0 0 0 1.02400000000000000e+03 3 2 0 0 -1.000000000e+00 "
    "1.000000000e+00 2 0 0.000000000e+00 0.000000000e+00 2 0 4.000000000e+00 4.500000000e+00 0 0 3 0 0 0 0 1 0 2 1 2 0 "
    "0 6 2 -7.500000000e-01 -3.333333433e-01 -5.000000000e-01 -7.777777910e-01 5.000000000e-01 -1.000000000e+00 "
    "7.500000000e-01 -5.555555820e-01 -2.500000000e-01 7.777777910e-01 0.000000000e+00 5.555555820e-01 0 0 6 3 "
    "8.35806553832592197e-02 2.00000000000000000e+00 0.00000000000000000e+00 2.00000000000000000e+00 "
    "0.00000000000000000e+00 0.00000000000000000e+00 -2.00000000000000000e+00 0.00000000000000000e+00 "
    "0.00000000000000000e+00 -8.35806553832592197e-02 0.00000000000000000e+00 1.68681318570833083e+00 "
    "0.00000000000000000e+00 -4.03303238161597133e-01 0.00000000000000000e+00 0.00000000000000000e+00 "
    "-1.59669676183840292e+00 -1.68681318570833083e+00 0 0 3 1 -8.00628960132598877e-02 -3.89197766780852022e-02 "
    "-0.00000000000000000e+00 0 0 3 0 0 0 2 1 -2.37172504782312688e+00 0.00000000000000000e+00 4 2 4 1 "
    "-2.04280503985842365e+00 0.00000000000000000e+00 3 1 3 1 -1.68681318570833061e+00 1.66533453693773481e-16 2 0\n";

TEST(KernelSvmProbability, Version0ArchivesLoadWithProbabilityOff) {
  const auto svm = core::deserialize_from_string<KernelSvm>(kVersion0Archive, core::ArchiveFormat::text);
  EXPECT_FALSE(svm.params().probability);
  EXPECT_TRUE(svm.sigmoids().empty());
  EXPECT_EQ(svm.num_classes(), 3);
  EXPECT_EQ(svm.params().multiclass.strategy, MulticlassStrategy::one_vs_one);
  const float q[4][2] = {{0.5f, 0.5f}, {3.0f, 1.0f}, {2.0f, 4.0f}, {2.0f, 2.0f}};
  const double expected[4][3] = {{1.0143164757567491, 1.1713519560407628, 0.01081368359182322},
                                 {-0.75217372113689307, -0.030808130399698083, 0.83194939082667774},
                                 {0.090957534917613631, -1.1732373029120844, -1.1222151652979226},
                                 {0.14866056063007849, -0.10791678360605204, -0.19716568360147524}};
  const int predicted[4] = {0, 1, 2, 2};
  for (int i = 0; i < 4; ++i) {
    double d[3];
    svm.decisions(q[i], d);
    for (int t = 0; t < 3; ++t) EXPECT_EQ(d[t], expected[i][t]) << i << " " << t;
    EXPECT_EQ(svm.predict(q[i]), predicted[i]);
  }
  // Saved again, it is a version-1 archive that loads to the same model.
  const std::string v1 = core::serialize_to_string(svm, core::ArchiveFormat::text);
  const auto again = core::deserialize_from_string<KernelSvm>(v1, core::ArchiveFormat::text);
  EXPECT_EQ(core::serialize_to_string(again, core::ArchiveFormat::text), v1);
}

}  // namespace
}  // namespace centrist::classifiers
