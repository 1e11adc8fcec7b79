// The memory-based classifier choice of `--classifier auto` and the error of
// an exact kernel SVM whose Gram matrix exceeds the memory limit.
#include "classifiers/classifier_choice.hpp"

#include <string>

#include <gtest/gtest.h>

#include "core/errors.hpp"

namespace centrist::classifiers {
namespace {

KernelSvmParams pact_like() {
  KernelSvmParams p;
  p.multiclass.strategy = MulticlassStrategy::one_vs_one;
  p.probability = true;
  return p;
}

TEST(ClassifierChoice, GramMatrixBytes) {
  EXPECT_EQ(gram_matrix_bytes(3000), 36'000'000u);
  EXPECT_EQ(gram_matrix_bytes(60000), 14'400'000'000u);
  EXPECT_EQ(gram_matrix_bytes(0), 0u);
  EXPECT_TRUE(needs_gram_matrix(HikSvmParams{}));
  EXPECT_TRUE(needs_gram_matrix(KernelSvmParams{}));
  EXPECT_FALSE(needs_gram_matrix(LinearSvmParams{}));
  EXPECT_FALSE(needs_gram_matrix(HikLinearSvmParams{}));
  EXPECT_FALSE(needs_gram_matrix(NearestNeighborParams{}));
}

TEST(ClassifierChoice, KeepsTheExactSvmWhenItsGramMatrixFits) {
  // 3000 samples: 36 MB; the budget holds exactly that.
  const ClassifierChoice c = choose_classifier(HikSvmParams{}, 3000, 6200, 36'000'000u);
  EXPECT_TRUE(c.exact);
  EXPECT_EQ(kind_of(c.params), ClassifierKind::hik_svm);
  EXPECT_EQ(c.gram_bytes, 36'000'000u);
  EXPECT_NE(c.reason.find("within the memory limit"), std::string::npos) << c.reason;
}

TEST(ClassifierChoice, FallsBackToTheLinearTimeCounterpart) {
  HikSvmParams one_vs_one;
  one_vs_one.multiclass.strategy = MulticlassStrategy::one_vs_one;
  one_vs_one.multiclass.class_weights = {1, 2};
  ClassifierChoice c = choose_classifier(one_vs_one, 3000, 6200, 35'999'999u);
  EXPECT_FALSE(c.exact);
  ASSERT_EQ(kind_of(c.params), ClassifierKind::hik_linear);
  HikLinearSvmParams expected;
  expected.multiclass = one_vs_one.multiclass;
  EXPECT_EQ(std::get<HikLinearSvmParams>(c.params), expected) << "its defaults, the exact SVM's multi-class scheme";
  EXPECT_NE(c.reason.find("hik-linear instead of hik-svm"), std::string::npos) << c.reason;
  EXPECT_NE(c.reason.find("3000 training samples"), std::string::npos) << c.reason;

  // PACT's RBF SVM: the linear SVM, one-vs-one as the exact one.
  c = choose_classifier(pact_like(), 60000, 1302, 6ull << 30);
  ASSERT_EQ(kind_of(c.params), ClassifierKind::linear_svm);
  EXPECT_EQ(std::get<LinearSvmParams>(c.params).multiclass.strategy, MulticlassStrategy::one_vs_one);
  EXPECT_EQ(std::get<LinearSvmParams>(c.params).C, LinearSvmParams{}.C);

  // A kernel SVM with the intersection kernel: hik-linear.
  KernelSvmParams hik_kernel;
  hik_kernel.kernel.kind = kernels::KernelKind::hik;
  EXPECT_EQ(kind_of(choose_classifier(hik_kernel, 60000, 6200, 1u << 20).params), ClassifierKind::hik_linear);

  // Classifiers without a Gram matrix are kept whatever the budget.
  for (const ClassifierParams& p : {ClassifierParams(LinearSvmParams{}), ClassifierParams(HikLinearSvmParams{}),
                                    ClassifierParams(NearestNeighborParams{})}) {
    const ClassifierChoice k = choose_classifier(p, 1'000'000, 6200, 1);
    EXPECT_TRUE(k.exact);
    EXPECT_EQ(kind_of(k.params), kind_of(p));
    EXPECT_EQ(kind_of(linear_time_counterpart(p)), kind_of(p));
  }
}

TEST(ClassifierChoice, AnExactSvmBeyondTheLimitIsAClearError) {
  EXPECT_NO_THROW(require_gram_fits(HikSvmParams{}, 3000, 36'000'000u));
  EXPECT_NO_THROW(require_gram_fits(HikLinearSvmParams{}, 1'000'000, 1));
  try {
    require_gram_fits(HikSvmParams{}, 60000, 6ull << 30);
    FAIL() << "no error";
  } catch (const ResourceError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("the Gram matrix of 60000 training samples needs 13.41 GiB, more than the memory limit of 6.00 GiB"),
              std::string::npos)
        << m;
    EXPECT_NE(m.find("use --classifier hik-linear"), std::string::npos) << m;
    EXPECT_EQ(e.bytes_needed(), 14'400'000'000u);
    EXPECT_EQ(e.bytes_available(), 6ull << 30);
  }
  try {
    require_gram_fits(pact_like(), 60000, 6ull << 30);
    FAIL() << "no error";
  } catch (const ResourceError& e) {
    EXPECT_NE(std::string(e.what()).find("use --classifier linear-svm"), std::string::npos) << e.what();
  }
}

TEST(ClassifierChoice, ClassifierForMemory) {
  EXPECT_EQ(kind_of(classifier_for_memory(HikSvmParams{}, true, 60000, 6200, 1u << 30)), ClassifierKind::hik_linear);
  EXPECT_EQ(kind_of(classifier_for_memory(HikSvmParams{}, true, 100, 6200, 1u << 30)), ClassifierKind::hik_svm);
  EXPECT_THROW(classifier_for_memory(HikSvmParams{}, false, 60000, 6200, 1u << 30), ResourceError);
  EXPECT_EQ(kind_of(classifier_for_memory(HikSvmParams{}, false, 100, 6200, 1u << 30)), ClassifierKind::hik_svm);
  // 0: the memory the process can still get (a 100-sample Gram matrix fits).
  EXPECT_EQ(kind_of(classifier_for_memory(HikSvmParams{}, true, 100, 6200, 0)), ClassifierKind::hik_svm);
}

}  // namespace
}  // namespace centrist::classifiers
