// The explicit feature maps of the intersection kernel: hand-computed map
// values, the table against the closed form, the documented error bounds on
// random histograms, and the layout / sparsity the linear SVM relies on.
#include "classifiers/hik_feature_map.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "core/random.hpp"

namespace centrist::classifiers {
namespace {

HikMapParams homogeneous(int order, HikMapWindow window) {
  HikMapParams p;
  p.kind = HikMapKind::homogeneous;
  p.order = order;
  p.window = window;
  return p;
}

HikMapParams piecewise(int bins) {
  HikMapParams p;
  p.kind = HikMapKind::piecewise;
  p.bins = bins;
  return p;
}

std::vector<float> map_of(const HikFeatureMap& m, float x, std::uint32_t d = 0) {
  std::vector<float> out(m.width(), -99.0f);
  out.resize(m.map_value(d, x, out.data()));
  return out;
}

// The closed form of the header in double (VLFeat's expressions), the
// reference the table is checked against.
std::vector<double> closed_form(const HikMapParams& p, double x) {
  const double period = p.resolved_period();
  const double L = 2.0 * std::numbers::pi / period;
  const auto kappa = [&](int j) {
    const double k = (2.0 / std::numbers::pi) / (1.0 + 4.0 * j * L * j * L);
    return p.window == HikMapWindow::uniform ? k : k * (1.0 - (j % 2 == 0 ? 1.0 : -1.0) * std::exp(-period / 4.0));
  };
  const double xg = std::pow(x, p.gamma);
  std::vector<double> out{std::sqrt(L * xg * kappa(0))};
  for (int j = 1; j <= p.order; ++j) {
    const double a = std::sqrt(2.0 * L * xg * kappa(j));
    out.push_back(a * std::cos(j * L * std::log(x)));
    out.push_back(a * std::sin(j * L * std::log(x)));
  }
  return out;
}

TEST(HikMapParams, DefaultsNamesAndValidation) {
  const HikMapParams p;
  EXPECT_NO_THROW(p.validate());
  // VLFeat's default periods for the intersection kernel.
  EXPECT_NEAR(homogeneous(1, HikMapWindow::rectangular).resolved_period(), 2.0 * std::log(1.99) + 3.52, 1e-12);
  EXPECT_NEAR(homogeneous(2, HikMapWindow::uniform).resolved_period(), 2.38 * std::log(2.8) + 5.6, 1e-12);
  HikMapParams given = homogeneous(2, HikMapWindow::rectangular);
  given.period = 7.5;
  EXPECT_EQ(given.resolved_period(), 7.5);
  EXPECT_EQ(homogeneous(3, HikMapWindow::uniform).width(), 7u);
  EXPECT_EQ(piecewise(12).width(), 12u);
  for (HikMapKind k : {HikMapKind::homogeneous, HikMapKind::piecewise}) EXPECT_EQ(hik_map_kind_from_string(to_string(k)), k);
  for (HikMapWindow w : {HikMapWindow::uniform, HikMapWindow::rectangular}) {
    EXPECT_EQ(hik_map_window_from_string(to_string(w)), w);
  }
  EXPECT_THROW(hik_map_kind_from_string("chi2"), std::invalid_argument);
  EXPECT_THROW(hik_map_window_from_string("hann"), std::invalid_argument);
  HikMapParams bad;
  bad.order = 0;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
  bad = HikMapParams{};
  bad.period = -1.0;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
  bad = HikMapParams{};
  bad.gamma = 0.0;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
  bad = HikMapParams{};
  bad.bins = 0;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
  EXPECT_THROW(HikFeatureMap(piecewise(4), 10), std::invalid_argument);
  EXPECT_THROW(HikFeatureMap::piecewise(piecewise(4), {1.0f, -1.0f}), std::invalid_argument);
  EXPECT_THROW(HikFeatureMap::piecewise(homogeneous(1, HikMapWindow::uniform), {1.0f}), std::invalid_argument);
}

// Hand-computed (the header's formulas): n = 1, rectangular window, period
// 2 log 1.99 + 3.52 = 4.896269..., L = 2 pi / period = 1.283260,
// kappa_0 = (2 / pi)(1 - exp(-period / 4)) = 0.449433,
// kappa_1 = (2 / pi)(1 + exp(-period / 4)) / (1 + 4 L^2) = 0.108581:
// psi(1) = (sqrt(L kappa_0), sqrt(2 L kappa_1), 0) = (0.759434, 0.527897, 0),
// psi(2) = sqrt(2) (0.759434, 0.527897 cos(L log 2), 0.527897 sin(L log 2)).
TEST(HikFeatureMap, HomogeneousKnownValues) {
  const HikFeatureMap m(homogeneous(1, HikMapWindow::rectangular), 4);
  EXPECT_EQ(m.width(), 3u);
  EXPECT_EQ(m.output_dimension(), 12u);
  EXPECT_EQ(m.offset(3), 9u);
  const std::vector<std::vector<float>> expected = {
      {0.759433787f, 0.527896934f, 0.0f},           // x = 1
      {1.07400156f, 0.47019025f, 0.579889192f},     // x = 2
      {0.379716893f, -0.0545526013f, -0.258249505f},  // x = 0.25
      {1.3153779f, 0.146566519f, 0.902520789f},     // x = 3 (between table knots)
  };
  const float xs[] = {1.0f, 2.0f, 0.25f, 3.0f};
  for (int i = 0; i < 4; ++i) {
    const std::vector<float> v = map_of(m, xs[i]);
    ASSERT_EQ(v.size(), 3u);
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(v[static_cast<std::size_t>(j)], expected[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)], 2e-6) << xs[i] << " " << j;
  }
  // k(1, 1) = L (kappa_0 + 2 kappa_1) = 0.855415: the Fourier series of order
  // 1 smooths the kink of exp(-|l| / 2) at l = 0.
  const float one[] = {1.0f, 0.0f, 0.0f, 0.0f};
  EXPECT_NEAR(m.kernel(one, one), 0.85541485, 2e-6);
  // n = 2, uniform window: psi(1) = (0.704886, 0.537740, 0, 0.304093, 0).
  const HikFeatureMap u(homogeneous(2, HikMapWindow::uniform), 1);
  const std::vector<float> v = map_of(u, 1.0f);
  const float e[] = {0.70488574f, 0.537740357f, 0.0f, 0.304093105f, 0.0f};
  ASSERT_EQ(v.size(), 5u);
  for (std::size_t j = 0; j < 5; ++j) EXPECT_NEAR(v[j], e[j], 2e-6) << j;
}

TEST(HikFeatureMap, ZeroNegativeAndNonFiniteValues) {
  const HikFeatureMap m(homogeneous(2, HikMapWindow::rectangular), 3);
  EXPECT_TRUE(map_of(m, 0.0f).empty());
  EXPECT_TRUE(map_of(m, -0.0f).empty());
  EXPECT_TRUE(map_of(m, std::numeric_limits<float>::infinity()).empty());
  EXPECT_TRUE(map_of(m, std::numeric_limits<float>::quiet_NaN()).empty());
  EXPECT_TRUE(map_of(m, std::numeric_limits<float>::denorm_min()).empty());
  const std::vector<float> pos = map_of(m, 0.37f), neg = map_of(m, -0.37f);
  ASSERT_EQ(pos.size(), neg.size());
  for (std::size_t j = 0; j < pos.size(); ++j) EXPECT_EQ(neg[j], -pos[j]);

  const HikFeatureMap p = HikFeatureMap::piecewise(piecewise(4), {4.0f, 0.0f});
  EXPECT_TRUE(map_of(p, 0.0f).empty());
  EXPECT_TRUE(map_of(p, 1.0f, 1).empty()) << "a dimension never seen in training maps to nothing";
  EXPECT_TRUE(map_of(p, std::numeric_limits<float>::quiet_NaN()).empty());
  EXPECT_EQ(map_of(p, -2.5f), (std::vector<float>{-1.0f, -1.0f, -0.5f}));
}

TEST(HikFeatureMap, TableMatchesTheClosedFormOverEveryOctave) {
  core::Rng rng(11);
  for (const HikMapParams& p : {homogeneous(1, HikMapWindow::rectangular), homogeneous(3, HikMapWindow::uniform),
                                [] {
                                  HikMapParams q = homogeneous(2, HikMapWindow::rectangular);
                                  q.gamma = 0.5;
                                  q.period = 6.0;
                                  return q;
                                }()}) {
    const HikFeatureMap m(p, 1);
    double worst = 0.0;
    for (int i = 0; i < 20000; ++i) {
      // log-uniform over 2^-100 .. 2^100
      const auto x = static_cast<float>(std::exp2(200.0 * rng.uniform() - 100.0));
      const std::vector<float> v = map_of(m, x);
      const std::vector<double> ref = closed_form(p, x);
      ASSERT_EQ(v.size(), ref.size());
      const double scale = std::pow(static_cast<double>(x), p.gamma / 2.0);
      for (std::size_t j = 0; j < v.size(); ++j) worst = std::max(worst, std::abs(v[j] - ref[j]) / scale);
    }
    EXPECT_LT(worst, 2e-5) << to_string(p.window) << " order " << p.order;
  }
}

// |k_hat(x, y) - sum_d min(x_d, y_d)| <= sum_d sqrt(x_d y_d) (bound(l_d) + eps)
// on random L1-normalised sparse histograms (eps: table and float rounding).
TEST(HikFeatureMap, HomogeneousErrorWithinTheDocumentedBound) {
  constexpr int d = 300;
  core::Rng rng(5);
  for (const HikMapParams& p : {homogeneous(1, HikMapWindow::rectangular), homogeneous(2, HikMapWindow::rectangular),
                                homogeneous(3, HikMapWindow::uniform)}) {
    const HikFeatureMap m(p, d);
    EXPECT_GT(m.fourier_tail(), 0.0);
    for (int trial = 0; trial < 30; ++trial) {
      std::vector<float> x(d, 0.0f), y(d, 0.0f);
      for (auto* v : {&x, &y}) {
        double sum = 0.0;
        for (float& e : *v) {
          if (rng.uniform() < 0.3) e = static_cast<float>(std::pow(rng.uniform(), 3.0));
          sum += e;
        }
        for (float& e : *v) e = static_cast<float>(e / sum);
      }
      double exact = 0.0, bound = 0.0;
      for (int i = 0; i < d; ++i) {
        exact += std::min(x[i], y[i]);
        if (x[i] > 0 && y[i] > 0) {
          bound += std::sqrt(double(x[i]) * y[i]) * (m.signature_error_bound(std::log(double(y[i]) / x[i])) + 1e-5);
        }
      }
      EXPECT_LE(std::abs(m.kernel(x.data(), y.data()) - exact), bound) << "order " << p.order << " trial " << trial;
    }
  }
  // The bound tightens with the order (the Fourier tail shrinks).
  EXPECT_GT(HikFeatureMap(homogeneous(1, HikMapWindow::rectangular), 1).fourier_tail(),
            HikFeatureMap(homogeneous(3, HikMapWindow::rectangular), 1).fourier_tail());
}

TEST(HikFeatureMap, HomogeneousMapIsScaleFree) {
  // <psi(c x), psi(c y)> = c <psi(x), psi(y)> for g = 1, across octaves.
  const HikFeatureMap m(homogeneous(2, HikMapWindow::rectangular), 3);
  const float x[] = {0.3f, 0.05f, 0.0f}, y[] = {0.1f, 0.2f, 0.7f};
  const double k = m.kernel(x, y);
  for (float c : {1024.0f, 1.0f / 4096.0f}) {
    const float cx[] = {c * x[0], c * x[1], 0.0f}, cy[] = {c * y[0], c * y[1], c * y[2]};
    EXPECT_NEAR(m.kernel(cx, cy), c * k, 1e-5 * c * k) << c;
  }
}

// tops 4 and bins 4: bin width 1, outputs of 2.5 are (1, 1, 0.5).
TEST(HikFeatureMap, PiecewiseKnownValues) {
  const HikFeatureMap m = HikFeatureMap::piecewise(piecewise(4), {4.0f, 8.0f});
  EXPECT_EQ(m.output_dimension(), 8u);
  EXPECT_EQ(m.offset(1), 4u);
  EXPECT_EQ(map_of(m, 2.5f), (std::vector<float>{1.0f, 1.0f, 0.5f}));
  EXPECT_EQ(map_of(m, 2.0f), (std::vector<float>{1.0f, 1.0f}));
  EXPECT_EQ(map_of(m, 4.0f), (std::vector<float>{1.0f, 1.0f, 1.0f, 1.0f}));
  EXPECT_EQ(map_of(m, 9.0f), (std::vector<float>{1.0f, 1.0f, 1.0f, 1.0f})) << "above the training top: all bins";
  // Dimension 1: bin width 2, scale sqrt(2); 3 -> sqrt(2) (1, 0.5).
  const std::vector<float> v = map_of(m, 3.0f, 1);
  ASSERT_EQ(v.size(), 2u);
  EXPECT_FLOAT_EQ(v[0], std::sqrt(2.0f));
  EXPECT_FLOAT_EQ(v[1], 0.5f * std::sqrt(2.0f));
  // Different bins: exact; the same bin: 2 + 0.2 * 0.6 instead of 2.2.
  const float a[] = {2.5f, 0.0f}, b[] = {3.2f, 0.0f}, c[] = {2.2f, 0.0f}, e[] = {2.6f, 0.0f}, big[] = {9.0f, 0.0f};
  EXPECT_NEAR(m.kernel(a, b), 2.5, 1e-6);
  EXPECT_NEAR(m.kernel(c, e), 2.12, 1e-6);
  EXPECT_NEAR(m.kernel(a, big), 2.5, 1e-6) << "exact against a value above the top";
}

TEST(HikFeatureMap, PiecewiseFitsTopsAndStaysWithinAQuarterBin) {
  constexpr int d = 200;
  core::Rng rng(9);
  kernels::RowMatrixXf X = kernels::RowMatrixXf::Zero(40, d);
  for (Eigen::Index i = 0; i < X.rows(); ++i)
    for (int j = 0; j < d; ++j)
      if (rng.uniform() < 0.25) X(i, j) = static_cast<float>(rng.uniform() * (1 + j % 7));
  const HikFeatureMap m(piecewise(16), kernels::SparseRows::from_dense(X));
  ASSERT_EQ(m.tops().size(), static_cast<std::size_t>(d));
  for (int j = 0; j < d; ++j) EXPECT_EQ(m.tops()[static_cast<std::size_t>(j)], X.col(j).maxCoeff());
  double quarter_bins = 0.0;
  for (float t : m.tops()) quarter_bins += t / 16.0 / 4.0;
  for (Eigen::Index i = 0; i + 1 < X.rows(); ++i) {
    double exact = 0.0;
    for (int j = 0; j < d; ++j) exact += std::min(X(i, j), X(i + 1, j));
    const double k = m.kernel(X.row(i).data(), X.row(i + 1).data());
    EXPECT_LE(k, exact + 1e-4);
    EXPECT_GE(k, exact - quarter_bins - 1e-4);
  }
}

TEST(HikFeatureMap, MappedRowFollowsTheLayout) {
  const HikFeatureMap m(homogeneous(1, HikMapWindow::rectangular), 5);
  const std::uint32_t idx[] = {1, 4};
  const float val[] = {0.5f, 2.0f};
  MappedRow row;
  m.map_row(idx, val, 2, row);
  ASSERT_EQ(row.index, (std::vector<std::uint32_t>{3, 4, 5, 12, 13, 14}));
  ASSERT_EQ(row.values.size(), 6u);
  std::vector<double> w(m.output_dimension(), 0.0);
  row.add(2.0, w.data());
  double sq = 0.0;
  for (float v : row.values) sq += double(v) * v;
  EXPECT_DOUBLE_EQ(row.squared_norm(), sq);
  EXPECT_DOUBLE_EQ(row.dot(w.data()), 2.0 * sq);
  const std::vector<float> a = map_of(m, 0.5f);
  for (std::size_t j = 0; j < 3; ++j) EXPECT_DOUBLE_EQ(w[3 + j], 2.0 * a[j]);
  EXPECT_EQ(w[0], 0.0);
  // <psi(x), psi(y)> through the rows equals kernel() on the dense vectors.
  const float dense[] = {0.0f, 0.5f, 0.0f, 0.0f, 2.0f};
  EXPECT_NEAR(m.kernel(dense, dense), sq, 1e-9);
}

}  // namespace
}  // namespace centrist::classifiers
