// PCA without mean subtraction, restricted to zero-mean directions, as
// spatial PACT uses it (Wu & Rehg section IV-A): the eigenvectors of the
// second-moment matrix S = sum_i x_i x_i^T of samples x_i that are themselves
// zero-mean (their coordinates sum to 0), "normalised to zero mean and unit
// norm".
//
//   Eigen::MatrixXd s = Eigen::MatrixXd::Zero(254, 254);
//   for (auto& x : samples) s.selfadjointView<Eigen::Lower>().rankUpdate(x);  // lower triangle
//   PcaBasis pca = PcaBasis::fit(s, 40);
//   pca.project(x.data(), coords);          // coords[k] = <basis row k, x>
//
// What holds, and why the fit works in the zero-mean subspace: when every
// sample sums to 0, S 1 = 0, so the constant vector 1 is an eigenvector with
// eigenvalue 0 and every eigenvector with a non-zero eigenvalue is already
// orthogonal to 1, i.e. zero-mean. The paper's zero-mean normalisation is
// then a no-op up to rounding. But when the samples span fewer than
// `components` directions, the null space is degenerate and an eigensolver
// may return vectors that mix in 1; "normalising" those would break
// orthogonality. So the fit maps S into the (d-1)-dimensional complement of
// 1 with a Householder reflection H (H e_1 = 1 / sqrt(d)), solves the
// eigenproblem there (Eigen::SelfAdjointEigenSolver), and maps back: the rows
// of basis() are orthonormal AND zero-mean to float rounding, always. They are
// then explicitly re-centred and re-normalised (the paper's step).
// Order: descending eigenvalue. Sign: each row's entry of largest magnitude
// (the first one on ties) is positive, so a fit is reproducible.
//
// Cost: fit is O(d^3) (d = 254: about 25 ms, the eigensolver); project is O(components d).
// Memory: components x d floats (40 x 254 x 4 = 40 KB) plus the eigenvalues.
// Layout: basis() is components x d, row-major, one eigenvector per row.
#pragma once

#include <stdexcept>
#include <string>

#include <Eigen/Core>
#include <boost/serialization/nvp.hpp>
#include <boost/serialization/version.hpp>

#include "core/serialization.hpp"

namespace centrist::core {

using RowMatrixF = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

class PcaBasis {
 public:
  /// An empty basis (components() == 0), e.g. before loading.
  PcaBasis() = default;

  /// Fits the `components` leading zero-mean eigenvectors of `second_moment`.
  /// Only its lower triangle is read (what rankUpdate on selfadjointView<Lower> fills).
  /// @param second_moment d x d, d >= 2, sum of x x^T over zero-mean samples.
  /// @throws std::invalid_argument unless 1 <= components <= d - 1, the
  ///         matrix is square and finite.
  static PcaBasis fit(const Eigen::MatrixXd& second_moment, int components);

  int components() const noexcept { return static_cast<int>(basis_.rows()); }
  int dimension() const noexcept { return static_cast<int>(basis_.cols()); }
  bool empty() const noexcept { return basis_.size() == 0; }

  /// components x dimension, one unit-norm zero-mean eigenvector per row.
  const RowMatrixF& basis() const noexcept { return basis_; }
  /// Eigenvalues of the kept components, descending (sums of squared projections).
  const Eigen::VectorXd& eigenvalues() const noexcept { return eigenvalues_; }
  /// Trace of the second-moment matrix: eigenvalues().sum() / total_energy()
  /// is the fraction of the energy the basis keeps.
  double total_energy() const noexcept { return total_energy_; }

  /// out[k] = <basis row k, x> for k < components(); x has dimension() floats.
  void project(const float* x, float* out) const;

  template <class Archive>
  void serialize(Archive& ar, const unsigned int version);

 private:
  RowMatrixF basis_;
  Eigen::VectorXd eigenvalues_;
  double total_energy_ = 0.0;
};

template <class Archive>
void PcaBasis::serialize(Archive& ar, const unsigned int /*version*/) {
  archive_named(ar, "basis", basis_, "eigenvalues", eigenvalues_, "total_energy", total_energy_);
  if (Archive::is_loading::value && eigenvalues_.size() != basis_.rows()) {
    throw std::runtime_error("PcaBasis: " + std::to_string(eigenvalues_.size()) + " eigenvalues for " +
                             std::to_string(basis_.rows()) + " basis vectors");
  }
}

}  // namespace centrist::core

BOOST_CLASS_VERSION(centrist::core::PcaBasis, 0)
