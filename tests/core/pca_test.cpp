#include "core/pca.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include "core/model_file.hpp"
#include "core/random.hpp"

namespace centrist::core {
namespace {

// Orthonormal, zero-mean directions of R^d: Gram-Schmidt on random vectors
// after removing their mean.
Eigen::MatrixXd zero_mean_directions(int d, int k, std::uint64_t seed) {
  Rng rng(seed);
  Eigen::MatrixXd v(d, k);
  for (int j = 0; j < k; ++j) {
    Eigen::VectorXd x(d);
    for (int i = 0; i < d; ++i) x(i) = rng.uniform() - 0.5;
    x.array() -= x.mean();
    for (int p = 0; p < j; ++p) x -= v.col(p).dot(x) * v.col(p);
    v.col(j) = x.normalized();
  }
  return v;
}

// Second moment (full matrix) of n samples sum_j a_j sigma_j u_j with a_j uniform in [-1, 1].
Eigen::MatrixXd moments_of(const Eigen::MatrixXd& u, const std::vector<double>& sigma, int n, std::uint64_t seed) {
  Rng rng(seed);
  Eigen::MatrixXd a(u.cols(), n);
  for (int i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < u.cols(); ++j) a(j, i) = (2.0 * rng.uniform() - 1.0) * sigma[static_cast<std::size_t>(j)];
  const Eigen::MatrixXd x = u * a;  // one sample per column
  return x * x.transpose();
}

void expect_orthonormal_zero_mean(const PcaBasis& pca, double tol) {
  const Eigen::MatrixXd b = pca.basis().cast<double>();
  const Eigen::MatrixXd gram = b * b.transpose();
  EXPECT_LT((gram - Eigen::MatrixXd::Identity(b.rows(), b.rows())).cwiseAbs().maxCoeff(), tol);
  EXPECT_LT(b.rowwise().sum().cwiseAbs().maxCoeff(), tol * std::sqrt(static_cast<double>(b.cols())));
}

TEST(PcaBasis, RecoversAKnownZeroMeanSubspace) {
  const int d = 30;
  const Eigen::MatrixXd u = zero_mean_directions(d, 3, 11);
  const Eigen::MatrixXd s = moments_of(u, {3.0, 2.0, 1.0}, 2000, 5);
  const PcaBasis pca = PcaBasis::fit(s, 3);
  ASSERT_EQ(pca.components(), 3);
  ASSERT_EQ(pca.dimension(), d);
  // Same eigenvalues as a plain eigensolver on S (1 is in its null space).
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> plain(s);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(pca.eigenvalues()(k), plain.eigenvalues()(d - 1 - k), 1e-9 * s.trace());
  EXPECT_GT(pca.eigenvalues()(0), pca.eigenvalues()(1));
  EXPECT_GT(pca.eigenvalues()(1), pca.eigenvalues()(2));
  EXPECT_NEAR(pca.total_energy(), s.trace(), 1e-9 * s.trace());
  EXPECT_NEAR(pca.eigenvalues().sum() / pca.total_energy(), 1.0, 1e-9);  // rank 3: all energy kept
  // The basis spans the generating subspace: each row lies in span(u).
  const Eigen::MatrixXd b = pca.basis().cast<double>();
  const Eigen::MatrixXd residual = b - (b * u) * u.transpose();
  EXPECT_LT(residual.cwiseAbs().maxCoeff(), 1e-5);
  expect_orthonormal_zero_mean(pca, 1e-6);
}

TEST(PcaBasis, OrthonormalAndZeroMeanEvenWhenTheDataSpanFewerDirections) {
  // Rank 2 data, 10 components asked: 8 come from the null space, where an
  // unconstrained solver may return vectors mixing in the constant vector.
  const int d = 254;
  const Eigen::MatrixXd s = moments_of(zero_mean_directions(d, 2, 3), {1.0, 0.5}, 50, 9);
  const PcaBasis pca = PcaBasis::fit(s, 10);
  expect_orthonormal_zero_mean(pca, 1e-6);
  EXPECT_NEAR(pca.eigenvalues()(2), 0.0, 1e-9 * s.trace());
}

TEST(PcaBasis, ProjectingABasisVectorGivesAUnitCoordinate) {
  const int d = 254;
  const Eigen::MatrixXd s = moments_of(zero_mean_directions(d, 50, 21), std::vector<double>(50, 1.0), 400, 4);
  const PcaBasis pca = PcaBasis::fit(s, 40);
  std::vector<float> coords(40);
  for (int k = 0; k < 40; ++k) {
    pca.project(pca.basis().row(k).data(), coords.data());
    for (int j = 0; j < 40; ++j) EXPECT_NEAR(coords[static_cast<std::size_t>(j)], j == k ? 1.0f : 0.0f, 1e-5f) << k << "," << j;
  }
}

TEST(PcaBasis, SignConventionAndDescendingOrder) {
  const Eigen::MatrixXd s = moments_of(zero_mean_directions(40, 6, 8), {6, 5, 4, 3, 2, 1}, 300, 2);
  const PcaBasis pca = PcaBasis::fit(s, 6);
  for (int k = 0; k < 6; ++k) {
    Eigen::Index largest = 0;
    pca.basis().row(k).cwiseAbs().maxCoeff(&largest);
    EXPECT_GT(pca.basis()(k, largest), 0.0f);
    if (k > 0) {
      EXPECT_GE(pca.eigenvalues()(k - 1), pca.eigenvalues()(k));
    }
  }
}

TEST(PcaBasis, ReadsOnlyTheLowerTriangle) {
  const Eigen::MatrixXd full = moments_of(zero_mean_directions(20, 4, 1), {4, 3, 2, 1}, 100, 3);
  Eigen::MatrixXd lower = full.triangularView<Eigen::Lower>();
  const PcaBasis a = PcaBasis::fit(full, 4);
  const PcaBasis b = PcaBasis::fit(lower, 4);
  EXPECT_EQ(a.basis(), b.basis());
  EXPECT_EQ(a.eigenvalues(), b.eigenvalues());
}

TEST(PcaBasis, RejectsBadArguments) {
  const Eigen::MatrixXd s = Eigen::MatrixXd::Identity(10, 10);
  EXPECT_THROW(PcaBasis::fit(s, 0), std::invalid_argument);
  EXPECT_THROW(PcaBasis::fit(s, 10), std::invalid_argument);  // at most d - 1 zero-mean directions
  EXPECT_THROW(PcaBasis::fit(Eigen::MatrixXd::Identity(10, 9), 3), std::invalid_argument);
  EXPECT_THROW(PcaBasis::fit(Eigen::MatrixXd::Identity(1, 1), 1), std::invalid_argument);
  Eigen::MatrixXd bad = s;
  bad(3, 2) = std::nan("");
  EXPECT_THROW(PcaBasis::fit(bad, 3), std::invalid_argument);
  EXPECT_NO_THROW(PcaBasis::fit(s, 9));
}

TEST(PcaBasis, SerializationRoundTripIsByteIdentical) {
  const PcaBasis pca = PcaBasis::fit(moments_of(zero_mean_directions(30, 5, 6), {5, 4, 3, 2, 1}, 100, 7), 5);
  for (ArchiveFormat f : {ArchiveFormat::binary, ArchiveFormat::text, ArchiveFormat::xml}) {
    const std::string bytes = serialize_to_string(pca, f);
    const PcaBasis back = deserialize_from_string<PcaBasis>(bytes, f);
    EXPECT_EQ(back.basis(), pca.basis()) << to_string(f);
    EXPECT_EQ(back.eigenvalues(), pca.eigenvalues()) << to_string(f);
    EXPECT_EQ(back.total_energy(), pca.total_energy());
    EXPECT_EQ(serialize_to_string(back, f), bytes) << to_string(f);
  }
}

}  // namespace
}  // namespace centrist::core
