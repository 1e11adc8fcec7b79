#include "classifiers/paired_comparison.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

namespace centrist::classifiers {
namespace {

// Differences 1, 2, 3 (by hand): mean 2, sample std 1, standard error
// 1 / sqrt(3), t = 2 sqrt(3); with 2 degrees of freedom the t distribution
// has the closed form P(|T| >= t) = 1 - t / sqrt(t^2 + 2) = 1 - sqrt(12 / 14).
TEST(PairedComparison, KnownAnswerThreePairs) {
  const std::vector<double> a{11, 12, 13}, b{10, 10, 10};
  const PairedComparison r = paired_comparison(a, b);
  EXPECT_EQ(r.n, 3);
  EXPECT_DOUBLE_EQ(r.mean_difference, 2.0);
  EXPECT_DOUBLE_EQ(r.stddev, 1.0);
  EXPECT_DOUBLE_EQ(r.standard_error, 1.0 / std::sqrt(3.0));
  EXPECT_NEAR(r.t, 2.0 * std::sqrt(3.0), 1e-12);
  EXPECT_EQ(r.degrees_of_freedom, 2);
  EXPECT_NEAR(r.t_p_value, 1.0 - std::sqrt(12.0 / 14.0), 1e-12);
  EXPECT_EQ(r.wins, 3);
  EXPECT_EQ(r.losses, 0);
  EXPECT_DOUBLE_EQ(r.sign_p_value, 0.25);  // 2 * (1/2)^3
  EXPECT_FALSE(r.significant());           // p = 0.074
}

// Five splits as an experiment reports them; the reference values are
// scipy.stats.ttest_rel(a, b) = (3.757070386544202, 0.019825147225166043).
TEST(PairedComparison, MatchesScipyOnFiveSplits) {
  const std::vector<double> a{84.1, 83.5, 84.9, 83.0, 84.6}, b{82.9, 83.1, 83.2, 82.6, 83.0};
  const PairedComparison r = paired_comparison(a, b);
  EXPECT_NEAR(r.mean_difference, 1.06, 1e-12);
  EXPECT_NEAR(r.stddev, 0.6308724118234961, 1e-12);
  EXPECT_NEAR(r.t, 3.757070386544202, 1e-9);
  EXPECT_NEAR(r.t_p_value, 0.019825147225166043, 1e-12);
  EXPECT_TRUE(r.significant());
  EXPECT_DOUBLE_EQ(r.sign_p_value, 0.0625);  // 5 of 5: 2 / 32
}

TEST(StudentT, ClosedFormsForOneAndTwoDegreesOfFreedom) {
  for (double t : {0.0, 0.3, 1.0, 2.5, 12.0}) {
    // df = 1 is the Cauchy distribution.
    EXPECT_NEAR(student_t_two_sided_p(t, 1), 1.0 - 2.0 / std::numbers::pi * std::atan(t), 1e-12) << t;
    EXPECT_NEAR(student_t_two_sided_p(-t, 2), 1.0 - t / std::sqrt(t * t + 2.0), 1e-12) << t;
  }
  // scipy: 2 * t.sf(2.0, 10)
  EXPECT_NEAR(student_t_two_sided_p(2.0, 10), 0.07338803477074039, 1e-12);
  EXPECT_EQ(student_t_two_sided_p(std::numeric_limits<double>::infinity(), 4), 0.0);
  EXPECT_THROW(student_t_two_sided_p(1.0, 0), std::invalid_argument);
}

TEST(SignTest, ExactBinomialTails) {
  EXPECT_DOUBLE_EQ(sign_test_p(4, 1), 0.375);       // 2 * (1 + 5) / 32
  EXPECT_DOUBLE_EQ(sign_test_p(1, 8), 0.0390625);   // 2 * (1 + 9) / 512
  EXPECT_DOUBLE_EQ(sign_test_p(3, 3), 1.0);
  EXPECT_DOUBLE_EQ(sign_test_p(0, 0), 1.0);
  EXPECT_THROW(sign_test_p(-1, 2), std::invalid_argument);
}

TEST(PairedComparison, TiesConstantsAndErrors) {
  const std::vector<double> same{80, 81, 82};
  const PairedComparison none = paired_comparison(same, same);
  EXPECT_EQ(none.ties, 3);
  EXPECT_EQ(none.t, 0.0);
  EXPECT_EQ(none.t_p_value, 1.0);
  const std::vector<double> shifted{80.5, 81.5, 82.5};
  const PairedComparison constant = paired_comparison(shifted, same);
  EXPECT_TRUE(std::isinf(constant.t));
  EXPECT_EQ(constant.t_p_value, 0.0);
  const PairedComparison one = paired_comparison(std::vector<double>{2.0}, std::vector<double>{1.0});
  EXPECT_EQ(one.mean_difference, 1.0);
  EXPECT_FALSE(one.significant());
  EXPECT_THROW(paired_comparison(same, std::vector<double>{1.0}), std::invalid_argument);
  EXPECT_THROW(paired_comparison(std::vector<double>{NAN}, std::vector<double>{1.0}), std::invalid_argument);
}

}  // namespace
}  // namespace centrist::classifiers
