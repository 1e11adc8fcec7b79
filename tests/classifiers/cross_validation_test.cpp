#include "classifiers/cross_validation.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "classifier_test_data.hpp"
#include "core/random.hpp"
#include "kernels/kernel_matrix.hpp"
#include "kernels/sparse_kernels.hpp"

namespace centrist::classifiers {
namespace {

std::vector<int> unbalanced_labels() {
  // 3 classes of 17, 9 and 2 samples, interleaved.
  std::vector<int> labels;
  for (int i = 0; i < 17; ++i) labels.push_back(0);
  for (int i = 0; i < 9; ++i) labels.push_back(1);
  labels.insert(labels.begin() + 5, 2);
  labels.insert(labels.begin() + 20, 2);
  return labels;
}

TEST(StratifiedFolds, DisjointCoveringAndStratified) {
  const std::vector<int> labels = unbalanced_labels();
  for (const int k : {2, 3, 5}) {
    const std::vector<int> fold = stratified_folds(labels, 3, k, 7);
    ASSERT_EQ(fold.size(), labels.size());
    std::vector<std::vector<int>> per_class(3, std::vector<int>(static_cast<std::size_t>(k), 0));
    std::vector<int> size(static_cast<std::size_t>(k), 0);
    for (std::size_t i = 0; i < labels.size(); ++i) {
      // Every sample is in exactly one fold (one value in range).
      ASSERT_GE(fold[i], 0);
      ASSERT_LT(fold[i], k);
      ++per_class[static_cast<std::size_t>(labels[i])][static_cast<std::size_t>(fold[i])];
      ++size[static_cast<std::size_t>(fold[i])];
    }
    for (const auto& counts : per_class) {
      const auto [lo, hi] = std::minmax_element(counts.begin(), counts.end());
      EXPECT_LE(*hi - *lo, 1) << "class spread over the folds, k = " << k;
    }
    const auto [lo, hi] = std::minmax_element(size.begin(), size.end());
    EXPECT_LE(*hi - *lo, 1) << "fold sizes, k = " << k;
    // Each fold's complement holds every class (2 samples of class 2 fall in different folds).
    for (int f = 0; f < k; ++f) {
      std::set<int> train_classes;
      for (std::size_t i = 0; i < labels.size(); ++i)
        if (fold[i] != f) train_classes.insert(labels[i]);
      EXPECT_EQ(train_classes.size(), 3u);
    }
  }
}

TEST(StratifiedFolds, DeterministicFromTheSeed) {
  const std::vector<int> labels = unbalanced_labels();
  EXPECT_EQ(stratified_folds(labels, 3, 5, 11), stratified_folds(labels, 3, 5, 11));
  EXPECT_NE(stratified_folds(labels, 3, 5, 11), stratified_folds(labels, 3, 5, 12));
}

TEST(StratifiedFolds, RejectsBadInput) {
  EXPECT_THROW(stratified_folds({0, 0, 1, 1}, 2, 1, 0), std::invalid_argument);
  EXPECT_THROW(stratified_folds({0, 0, 1}, 2, 2, 0), std::invalid_argument) << "class 1 has one sample";
  EXPECT_THROW(stratified_folds({0, 0, 1, 1}, 3, 2, 0), std::invalid_argument) << "class 2 has none";
  EXPECT_THROW(stratified_folds({0, 0, 3, 1}, 2, 2, 0), std::invalid_argument) << "label out of range";
}

TEST(CrossValidation, DefaultGrids) {
  const std::vector<double> hik = default_C_grid(ClassifierKind::hik_svm);
  ASSERT_EQ(hik.size(), 11u);
  EXPECT_EQ(hik.front(), 0.25);
  EXPECT_EQ(hik.back(), 256.0);
  const std::vector<double> rbf = default_C_grid(ClassifierKind::kernel_svm);
  EXPECT_NE(std::find(rbf.begin(), rbf.end(), 8.0), rbf.end()) << "the paper's C";
  const std::vector<double> lin = default_C_grid(ClassifierKind::linear_svm);
  EXPECT_NE(std::find(lin.begin(), lin.end(), 0x1p-5), lin.end()) << "the paper's C";
  EXPECT_THROW(default_C_grid(ClassifierKind::nearest_neighbor), std::invalid_argument);
}

// A blob inside a ring, both centred at 0: equal class means. With a wide RBF
// kernel and a tiny C every alpha sits at its bound and the machine is a
// kernel-mean classifier, which cannot tell the classes apart well; a large C
// separates them exactly.
SyntheticData ring_and_blob(int per_class, std::uint64_t seed) {
  SyntheticData d;
  d.X.resize(2 * per_class, 2);
  core::Rng rng(seed);
  for (int i = 0; i < 2 * per_class; ++i) {
    const bool ring = i >= per_class;
    const double angle = 2 * M_PI * rng.uniform();
    const double radius = ring ? 1.6 + 0.4 * rng.uniform() : 0.8 * rng.uniform();
    d.X(i, 0) = static_cast<float>(radius * std::cos(angle));
    d.X(i, 1) = static_cast<float>(radius * std::sin(angle));
    d.labels.push_back(ring ? 1 : 0);
  }
  return d;
}

TEST(CrossValidation, TinyCUnderfitsAndAutoPicksALargerOne) {
  const SyntheticData d = ring_and_blob(40, 5);
  KernelSvmParams p;
  p.kernel.gamma = 0.05;
  CvParams cv;
  cv.C_grid = {0x1p10, 0x1p-10, 0x1p-6, 0x1p-2, 0x1p2, 0x1p6};  // sorted by cross_validate
  cv.gamma_factors = {1.0};
  const CvResult r = cross_validate(p, d.X, d.labels, 2, cv);
  ASSERT_EQ(r.points.size(), 6u);
  EXPECT_EQ(r.folds, 5);
  for (std::size_t i = 0; i < r.points.size(); ++i) {
    EXPECT_EQ(r.points[i].C, std::ldexp(1.0, -10 + 4 * static_cast<int>(i))) << "C ascending";
    EXPECT_EQ(r.points[i].gamma, 0.05);
  }
  EXPECT_LT(r.points[0].mean_per_class_accuracy, 0.8) << "tiny C underfits (chance 0.5)";
  // C = 2^6 and 2^10 both separate the classes: the tie goes to the smaller.
  EXPECT_EQ(r.points[4].mean_per_class_accuracy, 1.0);
  EXPECT_EQ(r.points[5].mean_per_class_accuracy, 1.0);
  EXPECT_EQ(r.best, 4u);
  const auto& chosen = std::get<KernelSvmParams>(r.chosen);
  EXPECT_EQ(chosen.C, 0x1p6);
  EXPECT_EQ(chosen.kernel.gamma, 0.05);
  // The tie rule in general: no earlier point reaches the best, no later one exceeds it.
  for (std::size_t i = 0; i < r.points.size(); ++i) {
    if (i < r.best) {
      EXPECT_LT(r.points[i].mean_per_class_accuracy, r.best_point().mean_per_class_accuracy);
    }
    EXPECT_LE(r.points[i].mean_per_class_accuracy, r.best_point().mean_per_class_accuracy);
  }
}

TEST(CrossValidation, HikSvmOnBagOfWords) {
  SyntheticData train, test;
  test::small_bow(train, test);
  CvParams cv;
  cv.C_grid = {0x1p-12, 1.0, 16.0};
  const CvResult r = cross_validate(default_params(ClassifierKind::hik_svm), train.X, train.labels, 5, cv);
  ASSERT_EQ(r.points.size(), 3u);
  for (const CvPoint& p : r.points) {
    EXPECT_EQ(p.gamma, 0.0);
    EXPECT_GT(p.mean_per_class_accuracy, 0.5) << "chance is 0.2";
    EXPECT_GE(p.overall_accuracy, 0.5);
  }
  EXPECT_EQ(std::get<HikSvmParams>(r.chosen).C, r.best_point().C);
}

TEST(CrossValidation, SameResultWithOneAndTwoThreads) {
  SyntheticData train, test;
  test::small_bow(train, test);
  const auto run = [&](int threads, const ClassifierParams& params) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
    CvParams cv;
    cv.seed = 3;
    cv.C_grid = {0x1p-4, 1.0, 16.0};
    return cross_validate(params, train.X, train.labels, 5, cv);
  };
  for (const ClassifierKind kind : {ClassifierKind::hik_svm, ClassifierKind::kernel_svm, ClassifierKind::linear_svm}) {
    const CvResult one = run(1, default_params(kind));
    const CvResult two = run(2, default_params(kind));
    EXPECT_EQ(one.points, two.points) << to_string(kind);
    EXPECT_EQ(one.best, two.best) << to_string(kind);
    EXPECT_EQ(one.chosen, two.chosen) << to_string(kind);
  }
}

TEST(CrossValidation, RbfSearchesGammaAroundTheGivenOne) {
  SyntheticData train, test;
  test::small_blobs(train, test);
  KernelSvmParams p;
  p.kernel.gamma = 0.05;
  CvParams cv;
  cv.C_grid = {1.0, 8.0};
  const CvResult r = cross_validate(p, train.X, train.labels, 4, cv);
  ASSERT_EQ(r.points.size(), 6u);
  const std::vector<double> factors = default_gamma_factors();
  for (std::size_t c = 0; c < 2; ++c) {
    for (std::size_t g = 0; g < 3; ++g) {
      EXPECT_EQ(r.points[c * 3 + g].C, cv.C_grid[c]);
      EXPECT_DOUBLE_EQ(r.points[c * 3 + g].gamma, 0.05 * factors[g]);
    }
  }
  const auto& chosen = std::get<KernelSvmParams>(r.chosen);
  EXPECT_EQ(chosen.C, r.best_point().C);
  EXPECT_EQ(chosen.kernel.gamma, r.best_point().gamma);
  EXPECT_GT(r.best_point().mean_per_class_accuracy, 0.5) << "chance is 0.25";
}

TEST(CrossValidation, RejectsWhatItCannotDo) {
  SyntheticData train, test;
  test::small_blobs(train, test);
  EXPECT_THROW(cross_validate(default_params(ClassifierKind::nearest_neighbor), train.X, train.labels, 4),
               std::invalid_argument);
  CvParams bad;
  bad.C_grid = {1.0, -2.0};
  EXPECT_THROW(cross_validate(default_params(ClassifierKind::linear_svm), train.X, train.labels, 4, bad), std::invalid_argument);
  std::vector<int> short_labels(train.labels.begin(), train.labels.end() - 1);
  EXPECT_THROW(cross_validate(default_params(ClassifierKind::linear_svm), train.X, short_labels, 4), std::invalid_argument);
  HikSvmParams tiny_budget;
  tiny_budget.cache_mb = 1e-3;
  EXPECT_THROW(cross_validate(tiny_budget, train.X.cwiseAbs(), train.labels, 4), std::invalid_argument);
}

// Fold 0 of a 5-fold split: training and held-out row indices.
void fold_zero(const std::vector<int>& labels, int classes, std::vector<int>& train, std::vector<int>& held) {
  const std::vector<int> fold = stratified_folds(labels, classes, 5, 1);
  for (std::size_t i = 0; i < fold.size(); ++i) (fold[i] == 0 ? held : train).push_back(static_cast<int>(i));
}

kernels::RowMatrixXf pick(const kernels::RowMatrixXf& X, const std::vector<int>& rows) {
  kernels::RowMatrixXf out(static_cast<Eigen::Index>(rows.size()), X.cols());
  for (std::size_t r = 0; r < rows.size(); ++r) out.row(static_cast<Eigen::Index>(r)) = X.row(rows[r]);
  return out;
}

std::vector<int> pick(const std::vector<int>& labels, const std::vector<int>& rows) {
  std::vector<int> out;
  for (int r : rows) out.push_back(labels[static_cast<std::size_t>(r)]);
  return out;
}

TEST(CrossValidation, KernelReuseGivesTheDecisionsOfTrainingFromScratch) {
  SyntheticData train, test;
  test::small_bow(train, test);
  std::vector<int> tr, held;
  fold_zero(train.labels, 5, tr, held);
  for (const MulticlassStrategy strategy : {MulticlassStrategy::one_vs_rest, MulticlassStrategy::one_vs_one}) {
    HikSvmParams p;
    p.C = 0.5;
    p.multiclass.strategy = strategy;
    const HikSvm scratch = train_hik_svm(pick(train.X, tr), pick(train.labels, tr), 5, p);
    const kernels::RowMatrixXf gram = kernels::sparse_gram_matrix(kernels::KernelKind::hik, kernels::SparseRows::from_dense(train.X));
    const DualModel dual = train_dual_on_subset(gram, tr, train.labels, 5, p.C, p.solver, p.multiclass);
    ASSERT_EQ(dual.tasks, scratch.tasks());
    EXPECT_EQ(static_cast<Eigen::Index>(dual.support.size()), scratch.support_vectors().rows());
    const kernels::RowMatrixXd D = dual_decisions(gram, dual, held);
    std::vector<double> expected(dual.tasks.size());
    for (std::size_t r = 0; r < held.size(); ++r) {
      scratch.decisions(train.X.row(held[r]).data(), expected.data());
      for (std::size_t t = 0; t < expected.size(); ++t) {
        ASSERT_NEAR(D(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(t)), expected[t], 1e-4 * (1.0 + std::abs(expected[t])))
            << to_string(strategy) << " sample " << held[r] << " task " << t;
      }
    }
  }
}

TEST(CrossValidation, RbfKernelReuseGivesTheDecisionsOfTrainingFromScratch) {
  SyntheticData train, test;
  test::small_blobs(train, test);
  // cross_validate scales once over the whole set; compare on features already scaled.
  const kernels::RowMatrixXf Xs = FeatureScaler::fit(train.X).transform(train.X);
  std::vector<int> tr, held;
  fold_zero(train.labels, 4, tr, held);
  KernelSvmParams p;
  p.kernel.gamma = 0.1;
  p.scaling = FeatureScaling::none;
  KernelSvm scratch(p);
  scratch.train(pick(Xs, tr), pick(train.labels, tr), 4);
  const kernels::RowMatrixXf gram = kernels::gram_matrix(p.kernel, Xs);
  const DualModel dual = train_dual_on_subset(gram, tr, train.labels, 4, p.C, p.solver, p.multiclass);
  const kernels::RowMatrixXd D = dual_decisions(gram, dual, held);
  std::vector<double> expected(dual.tasks.size());
  for (std::size_t r = 0; r < held.size(); ++r) {
    scratch.decisions(Xs.row(held[r]).data(), expected.data());
    for (std::size_t t = 0; t < expected.size(); ++t) {
      ASSERT_NEAR(D(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(t)), expected[t], 1e-6 * (1.0 + std::abs(expected[t])));
    }
  }
}

TEST(CrossValidation, SubsetTrainingRejectsBadIndices) {
  const kernels::RowMatrixXf gram = kernels::RowMatrixXf::Identity(4, 4);
  const std::vector<int> labels{0, 0, 1, 1};
  EXPECT_THROW(train_dual_on_subset(gram, {0, 2, 1}, labels, 2, 1.0, {}, {}), std::invalid_argument) << "not ascending";
  EXPECT_THROW(train_dual_on_subset(gram, {0, 2, 4}, labels, 2, 1.0, {}, {}), std::invalid_argument) << "out of range";
  EXPECT_THROW(train_dual_on_subset(gram, {0, 2}, {0, 1}, 2, 1.0, {}, {}), std::invalid_argument) << "labels of the subset only";
  const DualModel dual = train_dual_on_subset(gram, {0, 2}, labels, 2, 1.0, {}, {});
  EXPECT_THROW(dual_decisions(gram, dual, {5}), std::invalid_argument);
}

}  // namespace
}  // namespace centrist::classifiers
