#include "core/pca.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Eigenvalues>

namespace centrist::core {

PcaBasis PcaBasis::fit(const Eigen::MatrixXd& second_moment, int components) {
  const Eigen::Index d = second_moment.rows();
  if (d < 2 || second_moment.cols() != d) {
    throw std::invalid_argument("PcaBasis::fit: second-moment matrix must be square with d >= 2, got " +
                                std::to_string(second_moment.rows()) + "x" + std::to_string(second_moment.cols()));
  }
  if (components < 1 || components > d - 1) {
    throw std::invalid_argument("PcaBasis::fit: components must be in [1, " + std::to_string(d - 1) + "], got " +
                                std::to_string(components));
  }
  Eigen::MatrixXd s = second_moment.triangularView<Eigen::Lower>();
  s.triangularView<Eigen::StrictlyUpper>() = s.transpose();
  if (!s.allFinite()) throw std::invalid_argument("PcaBasis::fit: second-moment matrix has non-finite entries");

  // Householder reflection H = I - beta w w^T, w = e_1 - 1/sqrt(d),
  // beta = 2 / (w^T w): H e_1 = 1/sqrt(d), so columns 2..d of H are an
  // orthonormal basis of the zero-mean subspace. H S H is formed as a rank-2
  // update, O(d^2), without building H.
  Eigen::VectorXd w = Eigen::VectorXd::Constant(d, -1.0 / std::sqrt(static_cast<double>(d)));
  w(0) += 1.0;
  const double beta = 2.0 / w.squaredNorm();
  const Eigen::VectorXd p = s * w;
  const double alpha = w.dot(p);
  Eigen::MatrixXd hsh = s;
  hsh.noalias() -= beta * (w * p.transpose() + p * w.transpose());
  hsh.noalias() += (beta * beta * alpha) * (w * w.transpose());
  Eigen::MatrixXd reduced = hsh.bottomRightCorner(d - 1, d - 1);
  reduced = 0.5 * (reduced + reduced.transpose()).eval();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(reduced);
  if (solver.info() != Eigen::Success) throw std::runtime_error("PcaBasis::fit: eigensolver did not converge");
  const Eigen::VectorXd w_tail = w.tail(d - 1);

  PcaBasis pca;
  pca.basis_.resize(components, d);
  pca.eigenvalues_.resize(components);
  pca.total_energy_ = s.trace();
  for (int k = 0; k < components; ++k) {
    const Eigen::Index column = d - 2 - k;  // eigenvalues are ascending
    // v = H [0; u]
    Eigen::VectorXd v = Eigen::VectorXd::Zero(d);
    v.tail(d - 1) = solver.eigenvectors().col(column);
    v -= (beta * w_tail.dot(solver.eigenvectors().col(column))) * w;
    // The paper's normalisation: zero mean, unit norm (here a rounding-level change).
    v.array() -= v.mean();
    v /= v.norm();
    Eigen::Index largest = 0;
    for (Eigen::Index i = 1; i < d; ++i)
      if (std::abs(v(i)) > std::abs(v(largest))) largest = i;
    if (v(largest) < 0) v = -v;
    pca.basis_.row(k) = v.cast<float>().transpose();
    pca.eigenvalues_(k) = solver.eigenvalues()(column);
  }
  return pca;
}

void PcaBasis::project(const float* x, float* out) const {
  const Eigen::Map<const Eigen::VectorXf> in(x, basis_.cols());
  Eigen::Map<Eigen::VectorXf>(out, basis_.rows()).noalias() = basis_ * in;
}

}  // namespace centrist::core
