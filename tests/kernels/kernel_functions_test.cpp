#include "kernels/kernel_functions.hpp"

#include <cmath>
#include <numeric>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "kernel_test_data.hpp"

namespace centrist::kernels {
namespace {

TEST(KernelFunctions, HandComputedValues) {
  const std::vector<float> x{1, 0, 3, 2.5f, 0};
  const std::vector<float> y{2, 4, 1, 2.5f, 0};
  // min: 1 + 0 + 1 + 2.5 + 0
  EXPECT_EQ(hik(x.data(), y.data(), x.size()), 4.5f);
  // dot: 2 + 0 + 3 + 6.25
  EXPECT_EQ(dot(x.data(), y.data(), x.size()), 11.25f);
  // squared distance: 1 + 16 + 4 + 0 + 0
  EXPECT_EQ(squared_distance(x.data(), y.data(), x.size()), 21.0f);
  // L1 distance: 1 + 4 + 2 + 0 + 0
  EXPECT_EQ(l1_distance(x.data(), y.data(), x.size()), 7.0f);
  EXPECT_FLOAT_EQ(rbf(x.data(), y.data(), x.size(), 0.1), static_cast<float>(std::exp(-2.1)));
  // chi2: 2*1*2/3 + 0 + 2*3*1/4 + 2*2.5*2.5/5 + (0 + 0 -> 0)
  EXPECT_FLOAT_EQ(chi2(x.data(), y.data(), x.size()), 4.0f / 3.0f + 1.5f + 2.5f);
}

TEST(KernelFunctions, LongVectorsUseEveryLaneAndTheTail) {
  // 16 lanes: lengths around multiples of 16 exercise main loop and tail.
  for (std::size_t n : {1u, 15u, 16u, 17u, 31u, 33u, 100u, 6200u}) {
    std::vector<float> a(n), b(n);
    double expect_min = 0, expect_dot = 0;
    for (std::size_t i = 0; i < n; ++i) {
      a[i] = static_cast<float>(i % 7);
      b[i] = static_cast<float>((i * 3) % 5);
      expect_min += std::min(a[i], b[i]);
      expect_dot += a[i] * b[i];
    }
    EXPECT_EQ(hik(a.data(), b.data(), n), static_cast<float>(expect_min)) << n;
    EXPECT_EQ(dot(a.data(), b.data(), n), static_cast<float>(expect_dot)) << n;
  }
}

TEST(KernelFunctions, HikOfAVectorWithItselfIsItsSum) {
  const RowMatrixXf X = test::random_rows(20, 203, 0.3, 5, /*max_count=*/9);
  for (int i = 0; i < X.rows(); ++i) {
    EXPECT_EQ(hik(X.row(i).data(), X.row(i).data(), static_cast<std::size_t>(X.cols())), X.row(i).sum());
  }
  const RowMatrixXf R = test::random_rows(5, 203, 1.0, 6);
  for (int i = 0; i < R.rows(); ++i) {
    EXPECT_NEAR(hik(R.row(i).data(), R.row(i).data(), 203), R.row(i).sum(), 1e-4);
  }
}

TEST(KernelFunctions, Chi2IsZeroWhereBothAreZeroAndEqualsValueOnSelf) {
  const std::vector<float> z(40, 0.0f);
  EXPECT_EQ(chi2(z.data(), z.data(), z.size()), 0.0f);
  std::vector<float> x(40);
  std::iota(x.begin(), x.end(), 0.0f);
  // 2 x x / (2 x) = x, and the 0 entry gives 0.
  EXPECT_FLOAT_EQ(chi2(x.data(), x.data(), x.size()), 780.0f);
}

TEST(KernelFunctions, KernelValueDispatchesAndRowMatchesPairs) {
  const RowMatrixXf X = test::random_rows(300, 1100, 0.5, 7);  // large enough to run in parallel
  const float* q = X.row(3).data();
  for (KernelKind kind : {KernelKind::linear, KernelKind::hik, KernelKind::rbf, KernelKind::chi2}) {
    const KernelParams params{kind, 0.01};
    std::vector<float> row(static_cast<std::size_t>(X.rows()));
    kernel_row(params, q, X, row.data());
    for (int j = 0; j < X.rows(); ++j) {
      ASSERT_EQ(row[static_cast<std::size_t>(j)], kernel_value(params, q, X.row(j).data(), 1100)) << to_string(kind);
    }
  }
  EXPECT_EQ(kernel_value({KernelKind::hik}, q, q, 1100), hik(q, q, 1100));
}

TEST(KernelFunctions, NamesRoundTripAndBadParamsThrow) {
  for (KernelKind kind : {KernelKind::linear, KernelKind::hik, KernelKind::rbf, KernelKind::chi2}) {
    EXPECT_EQ(kernel_kind_from_string(to_string(kind)), kind);
  }
  EXPECT_THROW(kernel_kind_from_string("poly"), std::invalid_argument);
  EXPECT_THROW((KernelParams{KernelKind::rbf, 0.0}.validate()), std::invalid_argument);
  EXPECT_THROW((KernelParams{KernelKind::rbf, NAN}.validate()), std::invalid_argument);
  EXPECT_NO_THROW((KernelParams{KernelKind::hik, 0.0}.validate()));
  const RowMatrixXf X = RowMatrixXf::Ones(2, 3);
  float out[2];
  EXPECT_THROW(kernel_row({KernelKind::rbf, -1.0}, X.row(0).data(), X, out), std::invalid_argument);
}

}  // namespace
}  // namespace centrist::kernels

namespace centrist::kernels {
namespace {

TEST(KernelFunctions, EightBitHikIsExactAcrossBlocksAndTails) {
  core::Rng rng(17);
  for (std::size_t n : {0u, 5u, 31u, 32u, 33u, 1000u, 8192u, 8193u, 20000u}) {
    std::vector<std::uint8_t> a(n);
    std::vector<std::vector<std::uint8_t>> b(4, std::vector<std::uint8_t>(n));
    for (std::size_t i = 0; i < n; ++i) {
      a[i] = static_cast<std::uint8_t>(rng.below(256));
      for (auto& v : b) v[i] = static_cast<std::uint8_t>(rng.below(256));
    }
    const std::uint8_t* bp[4] = {b[0].data(), b[1].data(), b[2].data(), b[3].data()};
    std::uint32_t out[4];
    hik_u8_x4(a.data(), bp, n, out);
    for (std::size_t r = 0; r < 4; ++r) {
      std::uint32_t expect = 0;
      for (std::size_t i = 0; i < n; ++i) expect += std::min(a[i], b[r][i]);
      EXPECT_EQ(out[r], expect) << "n " << n;
    }
    EXPECT_EQ(hik_u8(a.data(), b[2].data(), n), out[2]);
  }
}

}  // namespace
}  // namespace centrist::kernels
