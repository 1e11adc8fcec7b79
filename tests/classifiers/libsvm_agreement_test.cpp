// Our SMO solver against LIBSVM (libsvm-dev) on the same precomputed kernel
// and C: decision values and predictions agree within the tolerance; so do
// the probability output (-b 1: LIBSVM's coupling given our sigmoids) and
// the held-out decision values its sigmoids are fitted to (on our folds).
#include <cstdlib>

#include <gtest/gtest.h>

#include "classifier_test_data.hpp"
#include "classifiers/hik_svm.hpp"
#include "classifiers/kernel_svm.hpp"
#include "classifiers/probability.hpp"
#include "classifiers/smo_solver.hpp"
#include "kernels/kernel_matrix.hpp"

#if CENTRIST_HAVE_LIBSVM
#if __has_include(<libsvm/svm.h>)
#include <libsvm/svm.h>
#else
#include <svm.h>
#endif
#endif

namespace centrist::classifiers {
namespace {

#if CENTRIST_HAVE_LIBSVM

// LIBSVM's precomputed-kernel input: node 0 holds the 1-based sample serial
// number, nodes 1..n the kernel values, then the terminator.
struct PrecomputedProblem {
  std::vector<std::vector<svm_node>> rows;
  std::vector<svm_node*> x;
  std::vector<double> y;
  svm_problem problem{};

  PrecomputedProblem(const kernels::RowMatrixXf& K, const std::vector<double>& labels) : y(labels) {
    const auto n = static_cast<int>(K.rows());
    for (int i = 0; i < n; ++i) rows.push_back(kernel_nodes(K.row(i).data(), n, i + 1));
    for (auto& r : rows) x.push_back(r.data());
    problem.l = n;
    problem.y = y.data();
    problem.x = x.data();
  }
  static std::vector<svm_node> kernel_nodes(const float* k, int n, int serial) {
    std::vector<svm_node> r(static_cast<std::size_t>(n) + 2);
    r[0] = {0, static_cast<double>(serial)};
    for (int j = 0; j < n; ++j) r[static_cast<std::size_t>(j) + 1] = {j + 1, k[j]};
    r[static_cast<std::size_t>(n) + 1] = {-1, 0.0};
    return r;
  }
};

svm_parameter precomputed_params(double C, double eps) {
  svm_parameter p{};
  p.svm_type = C_SVC;
  p.kernel_type = PRECOMPUTED;
  p.C = C;
  p.eps = eps;
  p.cache_size = 100;
  p.shrinking = 1;
  p.probability = 0;
  p.nr_weight = 0;
  return p;
}

void quiet(const char*) {}

TEST(LibsvmAgreement, BinaryDecisionValuesAgree) {
  svm_set_print_string_function(&quiet);
  SyntheticData train, test;
  test::small_blobs(train, test, 1.0);
  const kernels::KernelParams rbf{kernels::KernelKind::rbf, 0.05};
  const kernels::RowMatrixXf K = kernels::gram_matrix(rbf, train.X);
  const kernels::RowMatrixXf T = kernels::kernel_matrix(rbf, test.X, train.X);
  std::vector<std::int8_t> y;
  std::vector<double> yd;
  for (int l : train.labels) {
    y.push_back(l < 2 ? 1 : -1);
    yd.push_back(l < 2 ? 1.0 : -1.0);
  }
  ASSERT_EQ(y[0], 1) << "LIBSVM's first label is then +1, as ours";
  for (double C : {0.5, 10.0}) {
    SmoParams sp;
    sp.tolerance = 1e-6;
    DenseKernelRows rows(K);
    const SmoResult ours = solve_smo(rows, y, std::vector<double>(y.size(), C), sp);

    PrecomputedProblem prob(K, yd);
    const svm_parameter param = precomputed_params(C, 1e-6);
    ASSERT_EQ(svm_check_parameter(&prob.problem, &param), nullptr);
    svm_model* model = svm_train(&prob.problem, &param);
    for (Eigen::Index t = 0; t < T.rows(); ++t) {
      double f = ours.bias;
      for (std::size_t i = 0; i < y.size(); ++i) f += ours.alpha[i] * y[i] * T(t, static_cast<Eigen::Index>(i));
      auto nodes = PrecomputedProblem::kernel_nodes(T.row(t).data(), static_cast<int>(T.cols()), 0);
      double theirs = 0;
      svm_predict_values(model, nodes.data(), &theirs);
      EXPECT_NEAR(f, theirs, 1e-4 * (1 + std::abs(theirs))) << "C " << C << " test sample " << t;
    }
    // Same multipliers: LIBSVM keeps y alpha of its support vectors.
    std::vector<int> sv(static_cast<std::size_t>(svm_get_nr_sv(model)));
    svm_get_sv_indices(model, sv.data());
    for (std::size_t k = 0; k < sv.size(); ++k) {
      const auto i = static_cast<std::size_t>(sv[k] - 1);
      EXPECT_NEAR(ours.alpha[i] * y[i], model->sv_coef[0][k], 1e-4 * C);
    }
    svm_free_and_destroy_model(&model);
  }
}

TEST(LibsvmAgreement, OneVsOneHikPredictionsAgree) {
  svm_set_print_string_function(&quiet);
  SyntheticData train, test;
  test::small_bow(train, test);
  HikSvmParams p;
  p.multiclass.strategy = MulticlassStrategy::one_vs_one;
  p.solver.tolerance = 1e-5;
  const HikSvm ours = train_hik_svm(train.X, train.labels, 5, p);
  const kernels::RowMatrixXf K = kernels::gram_matrix({kernels::KernelKind::hik}, train.X);
  const kernels::RowMatrixXf T = kernels::kernel_matrix({kernels::KernelKind::hik}, test.X, train.X);
  PrecomputedProblem prob(K, std::vector<double>(train.labels.begin(), train.labels.end()));
  const svm_parameter param = precomputed_params(p.C, 1e-5);
  svm_model* model = svm_train(&prob.problem, &param);
  int agree = 0;
  for (Eigen::Index t = 0; t < T.rows(); ++t) {
    auto nodes = PrecomputedProblem::kernel_nodes(T.row(t).data(), static_cast<int>(T.cols()), 0);
    std::vector<double> theirs(10);
    const double label = svm_predict_values(model, nodes.data(), theirs.data());
    std::vector<double> mine(10);
    ours.decisions(test.X.row(t).data(), mine.data());
    for (std::size_t k = 0; k < 10; ++k) EXPECT_NEAR(mine[k], theirs[k], 1e-3 * (1 + std::abs(theirs[k])));
    agree += static_cast<int>(label) == ours.predict(test.X.row(t).data());
  }
  EXPECT_EQ(agree, T.rows());
  svm_free_and_destroy_model(&model);
}

TEST(LibsvmAgreement, ProbabilityOutputAgrees) {
  svm_set_print_string_function(&quiet);
  SyntheticData train, test;
  test::small_blobs(train, test, 1.0);
  const kernels::KernelParams rbf{kernels::KernelKind::rbf, 0.05};
  KernelSvmParams p;
  p.kernel = rbf;
  p.scaling = FeatureScaling::none;
  p.C = 1.0;
  p.solver.tolerance = 1e-6;
  p.multiclass.strategy = MulticlassStrategy::one_vs_one;
  p.probability = true;
  KernelSvm ours(p);
  ours.train(train.X, train.labels, 4);

  const kernels::RowMatrixXf K = kernels::gram_matrix(rbf, train.X);
  const kernels::RowMatrixXf T = kernels::kernel_matrix(rbf, test.X, train.X);
  PrecomputedProblem prob(K, std::vector<double>(train.labels.begin(), train.labels.end()));
  const svm_parameter param = precomputed_params(p.C, 1e-6);
  svm_model* model = svm_train(&prob.problem, &param);
  for (int c = 0; c < 4; ++c) ASSERT_EQ(model->label[c], c) << "LIBSVM's pair order is ours";
  // LIBSVM's prediction with our sigmoids (its model frees probA / probB).
  model->param.probability = 1;
  model->probA = static_cast<double*>(std::malloc(6 * sizeof(double)));
  model->probB = static_cast<double*>(std::malloc(6 * sizeof(double)));
  for (std::size_t t = 0; t < 6; ++t) {
    model->probA[t] = ours.sigmoids()[t].A;
    model->probB[t] = ours.sigmoids()[t].B;
  }
  for (Eigen::Index t = 0; t < T.rows(); ++t) {
    auto nodes = PrecomputedProblem::kernel_nodes(T.row(t).data(), static_cast<int>(T.cols()), 0);
    std::vector<double> theirs(4), mine(4);
    const double label = svm_predict_probability(model, nodes.data(), theirs.data());
    ours.probabilities(test.X.row(t).data(), mine.data());
    for (std::size_t c = 0; c < 4; ++c) EXPECT_NEAR(mine[c], theirs[c], 1e-5) << "test sample " << t;
    EXPECT_EQ(static_cast<int>(label), ours.predict(test.X.row(t).data())) << "test sample " << t;
  }
  svm_free_and_destroy_model(&model);

  // The sigmoid of pair (0, 1) from held-out decision values: ours, and
  // LIBSVM's sub-models trained on the same folds (as
  // svm_binary_svc_probability does with its own folds).
  std::vector<int> subset;
  std::vector<std::int8_t> y;
  for (std::size_t i = 0; i < train.labels.size(); ++i) {
    if (train.labels[i] > 1) continue;
    subset.push_back(static_cast<int>(i));
    y.push_back(train.labels[i] == 0 ? 1 : -1);
  }
  const std::vector<double> C(subset.size(), p.C);
  const Sigmoid mine = fit_task_sigmoid(KernelSource(K), subset, y, C, p.solver, 5, 42);
  const std::vector<int> fold = probability_folds(subset.size(), 5, 42);
  std::vector<double> decision(subset.size());
  for (int f = 0; f < 5; ++f) {
    std::vector<svm_node*> x;
    std::vector<double> yd;
    for (std::size_t a = 0; a < subset.size(); ++a) {
      if (fold[a] == f) continue;
      x.push_back(prob.x[static_cast<std::size_t>(subset[a])]);
      yd.push_back(y[a]);
    }
    svm_problem sub{static_cast<int>(x.size()), yd.data(), x.data()};
    const svm_parameter sp = precomputed_params(p.C, 1e-6);
    svm_model* m = svm_train(&sub, &sp);
    for (std::size_t a = 0; a < subset.size(); ++a) {
      if (fold[a] != f) continue;
      double d = 0;
      svm_predict_values(m, prob.x[static_cast<std::size_t>(subset[a])], &d);
      decision[a] = d * m->label[0];
    }
    svm_free_and_destroy_model(&m);
  }
  const Sigmoid theirs = sigmoid_train(decision, std::vector<int>(y.begin(), y.end()));
  EXPECT_NEAR(mine.A, theirs.A, 1e-4 * (1 + std::abs(theirs.A)));
  EXPECT_NEAR(mine.B, theirs.B, 1e-4 * (1 + std::abs(theirs.B)));
}

#else

TEST(LibsvmAgreement, Skipped) { GTEST_SKIP() << "LIBSVM (libsvm-dev) was not found at configure time; skipping"; }

#endif

}  // namespace
}  // namespace centrist::classifiers
