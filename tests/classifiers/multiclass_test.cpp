#include "classifiers/multiclass.hpp"

#include <stdexcept>

#include <gtest/gtest.h>

#include "classifier_test_data.hpp"
#include "kernels/kernel_matrix.hpp"

namespace centrist::classifiers {
namespace {

TEST(Multiclass, TasksInAFixedOrder) {
  const auto ovr = binary_tasks(MulticlassStrategy::one_vs_rest, 4);
  ASSERT_EQ(ovr.size(), 4u);
  EXPECT_EQ(ovr[2], (BinaryTask{2, -1}));
  const auto ovo = binary_tasks(MulticlassStrategy::one_vs_one, 4);
  ASSERT_EQ(ovo.size(), 6u);
  EXPECT_EQ(ovo[0], (BinaryTask{0, 1}));
  EXPECT_EQ(ovo[2], (BinaryTask{0, 3}));
  EXPECT_EQ(ovo[3], (BinaryTask{1, 2}));
  EXPECT_EQ(binary_tasks(MulticlassStrategy::one_vs_rest, 2), (std::vector<BinaryTask>{{0, 1}}));
  EXPECT_EQ(binary_tasks(MulticlassStrategy::one_vs_one, 2), (std::vector<BinaryTask>{{0, 1}}));
  EXPECT_THROW(binary_tasks(MulticlassStrategy::one_vs_rest, 1), std::invalid_argument);
  EXPECT_EQ(multiclass_strategy_from_string(to_string(MulticlassStrategy::one_vs_one)), MulticlassStrategy::one_vs_one);
  EXPECT_THROW(multiclass_strategy_from_string("ecoc"), std::invalid_argument);
}

TEST(Multiclass, CombineDecisions) {
  float s[4];
  const double ovr[4] = {-0.5, 0.25, -2.0, 0.1};
  combine_decisions(binary_tasks(MulticlassStrategy::one_vs_rest, 4), ovr, 4, s);
  EXPECT_EQ(s[1], 0.25f);
  EXPECT_EQ(s[2], -2.0f);
  // One-vs-one, 3 classes: (0,1) > 0 votes 0, (0,2) < 0 votes 2, (1,2) = 0 votes 2.
  const double ovo[3] = {0.3, -1.0, 0.0};
  combine_decisions(binary_tasks(MulticlassStrategy::one_vs_one, 3), ovo, 3, s);
  EXPECT_EQ(s[0], 1.0f);
  EXPECT_EQ(s[1], 0.0f);
  EXPECT_EQ(s[2], 2.0f);
  const double two[1] = {-0.75};
  combine_decisions(binary_tasks(MulticlassStrategy::one_vs_rest, 2), two, 2, s);
  EXPECT_EQ(s[0], -0.75f);
  EXPECT_EQ(s[1], 0.75f);
}

TEST(Multiclass, ClassWeights) {
  const std::vector<int> labels{0, 0, 0, 1, 2, 2};
  MulticlassParams p;
  EXPECT_EQ(p.weights(labels, 3), (std::vector<double>{1, 1, 1}));
  p.class_weights = {1, 4, 2};
  EXPECT_EQ(p.weights(labels, 3), (std::vector<double>{1, 4, 2}));
  p.balanced = true;  // n / (C n_c) = 6 / 9, 6 / 3, 6 / 6, times the weights
  const auto w = p.weights(labels, 3);
  EXPECT_DOUBLE_EQ(w[0], 6.0 / 9.0);
  EXPECT_DOUBLE_EQ(w[1], 4.0 * 2.0);
  EXPECT_DOUBLE_EQ(w[2], 2.0);
  p.class_weights = {1, 2};
  EXPECT_THROW(p.weights(labels, 3), std::invalid_argument);
  p.class_weights = {1, -2, 1};
  EXPECT_THROW(p.validate(), std::invalid_argument);
}

TEST(Multiclass, TrainDualAgreesBetweenPrecomputedAndOnDemandKernels) {
  SyntheticData train, test;
  test::small_blobs(train, test);
  const kernels::KernelParams rbf{kernels::KernelKind::rbf, 0.05};
  const kernels::RowMatrixXf K = kernels::gram_matrix(rbf, train.X);
  std::vector<float> diag(static_cast<std::size_t>(K.rows()));
  for (Eigen::Index i = 0; i < K.rows(); ++i) diag[static_cast<std::size_t>(i)] = K(i, i);
  for (MulticlassStrategy strategy : {MulticlassStrategy::one_vs_rest, MulticlassStrategy::one_vs_one}) {
    MulticlassParams mp;
    mp.strategy = strategy;
    const DualModel a = train_dual(KernelSource(K), train.labels, 4, 1.0, SmoParams{}, mp);
    const KernelSource on_demand(
        static_cast<std::size_t>(K.rows()),
        [&](std::size_t i, const std::vector<int>& subset, float* out) {
          for (std::size_t t = 0; t < subset.size(); ++t) out[t] = K(static_cast<Eigen::Index>(i), subset[t]);
        },
        diag, 3 * sizeof(float) * static_cast<std::size_t>(K.rows()));
    const DualModel b = train_dual(on_demand, train.labels, 4, 1.0, SmoParams{}, mp);
    EXPECT_EQ(a.support, b.support);
    EXPECT_EQ(a.coef, b.coef);
    EXPECT_EQ(a.bias, b.bias);
    EXPECT_EQ(a.tasks.size(), strategy == MulticlassStrategy::one_vs_rest ? 4u : 6u);
    // Coefficients are y alpha: each task's sum is 0 (y' alpha = 0).
    for (Eigen::Index t = 0; t < a.coef.cols(); ++t) EXPECT_NEAR(a.coef.col(t).sum(), 0.0, 1e-9);
  }
  EXPECT_THROW(train_dual(KernelSource(K), std::vector<int>(train.labels.size(), 0), 4, 1.0, SmoParams{}, {}),
               std::invalid_argument);
}

}  // namespace
}  // namespace centrist::classifiers
