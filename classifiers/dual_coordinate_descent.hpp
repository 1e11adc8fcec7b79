// Dual coordinate descent for L2-regularised linear SVMs (Hsieh, Chang,
// Lin, Keerthi & Sundararajan, ICML 2008; LIBLINEAR's solve_l2r_l1l2_svc
// with its shrinking), over any way of reading the samples: the dense rows
// of LinearSvm (linear_svm.hpp) and the feature-mapped sparse rows of
// HikLinearSvm (hik_linear_svm.hpp) share this one loop. Also the pieces
// both use around it: one binary problem per task, solved in parallel.
//
//   DenseDcdRows rows(X, subset);
//   LinearDcdResult r = dual_coordinate_descent(rows, y, C, DcdSettings{...}, seed);
//   std::vector<LinearDcdResult> all = solve_binary_tasks(tasks, labels, C, weights, progress, solve);
//
// Problem (labels y_i = +-1, a constant feature B appended to every sample
// as LIBLINEAR's -B): min_w 1/2 |w|^2 + sum_i C_i xi_i (hinge, xi = max(0,
// 1 - y w.x); squared hinge: xi^2). One coordinate of the dual at a time,
// in a random order per epoch (core::Rng(seed)), until the projected-
// gradient gap is below the tolerance. Cost: O(nnz) per epoch (the rows'
// dot and add); memory: the weights (dimension + 1 doubles) and O(n).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <vector>

#include "classifiers/multiclass.hpp"
#include "core/progress.hpp"
#include "core/random.hpp"
#include "kernels/matrix.hpp"

namespace centrist::classifiers {

/// One binary problem's solution.
struct LinearDcdResult {
  std::vector<double> w;      ///< dimension weights, then the bias weight (when bias > 0)
  std::vector<double> alpha;  ///< dual variables
  int epochs = 0;
  bool converged = false;
};

struct DcdSettings {
  bool hinge = true;       ///< hinge (L1) loss; false: squared hinge
  double tolerance = 0.1;  ///< on the projected-gradient gap
  int max_epochs = 1000;
  double bias = 1.0;       ///< the constant feature B; <= 0: none
};

/// The samples of one task: `subset` (indices into the training rows), their
/// labels +1 / -1 and their bounds C_i.
struct BinaryProblem {
  std::vector<int> subset;
  std::vector<std::int8_t> y;
  std::vector<double> C;
};

/// The problem of task `task`: every sample (one-vs-rest) or those of its two
/// classes, with C_i = C * class_weight[label_i].
BinaryProblem binary_problem(const BinaryTask& task, const std::vector<int>& labels, double C,
                             const std::vector<double>& class_weight);

/// Solves every task in parallel (TBB, one task per thread at a time, each
/// serial: results do not depend on the threads): solve(t, problem) for the
/// problem of tasks[t]. Progress: one step per task.
std::vector<LinearDcdResult> solve_binary_tasks(
    const std::vector<BinaryTask>& tasks, const std::vector<int>& labels, double C,
    const std::vector<double>& class_weight, ProgressTask& progress,
    const std::function<LinearDcdResult(std::size_t task, const BinaryProblem& problem)>& solve);

/// Dense float rows `subset` of X.
class DenseDcdRows {
 public:
  DenseDcdRows(const kernels::RowsRef& X, const std::vector<int>& subset) : X_(X), subset_(subset) {}
  std::size_t size() const noexcept { return subset_.size(); }
  std::size_t dimension() const noexcept { return static_cast<std::size_t>(X_.cols()); }
  void load(std::size_t i) noexcept { row_ = X_.row(subset_[i]).data(); }
  double dot(const double* w) const noexcept {
    double s = 0.0;
    for (std::size_t j = 0, d = dimension(); j < d; ++j) s += w[j] * static_cast<double>(row_[j]);
    return s;
  }
  void add(double delta, double* w) const noexcept {
    for (std::size_t j = 0, d = dimension(); j < d; ++j) w[j] += delta * static_cast<double>(row_[j]);
  }
  double squared_norm() const noexcept {
    double s = 0.0;
    for (std::size_t j = 0, d = dimension(); j < d; ++j) s += static_cast<double>(row_[j]) * row_[j];
    return s;
  }

 private:
  const kernels::RowsRef& X_;
  const std::vector<int>& subset_;
  const float* row_ = nullptr;
};

namespace detail {

// The shrinking state of one solve (LIBLINEAR's PGmax / PGmin bookkeeping).
struct DcdState {
  std::vector<double> diag, upper, QD;
  std::vector<std::size_t> index;
  std::size_t active = 0;
  double PGmax_old = std::numeric_limits<double>::infinity();
  double PGmin_old = -std::numeric_limits<double>::infinity();
};

/// LIBLINEAR's projected gradient PG of a coordinate at `a` in [0, upper]
/// with gradient G; false when the coordinate is to be shrunk (at a bound,
/// with G beyond the previous epoch's extreme PGmax_old / PGmin_old).
inline bool projected_gradient(double G, double a, double upper, double PGmax_old, double PGmin_old, double& PG) noexcept {
  PG = 0.0;
  if (a == 0.0) {
    if (G > PGmax_old) return false;
    if (G < 0.0) PG = G;
  } else if (a == upper) {
    if (G < PGmin_old) return false;
    if (G > 0.0) PG = G;
  } else {
    PG = G;
  }
  return true;
}

// One epoch over the active coordinates; returns the projected-gradient gap.
template <class Rows>
double dcd_epoch(Rows& rows, const std::vector<std::int8_t>& y, double B, DcdState& st, LinearDcdResult& r,
                 core::Rng& rng) {
  const std::size_t d = rows.dimension();
  double PGmax_new = -std::numeric_limits<double>::infinity(), PGmin_new = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < st.active; ++i) std::swap(st.index[i], st.index[i + rng.below(st.active - i)]);
  for (std::size_t s = 0; s < st.active; ++s) {
    const std::size_t i = st.index[s];
    rows.load(i);
    const double yi = y[i];
    double& a = r.alpha[i];
    const double G = yi * (rows.dot(r.w.data()) + r.w[d] * B) - 1.0 + st.diag[i] * a;
    double PG = 0.0;
    if (!projected_gradient(G, a, st.upper[i], st.PGmax_old, st.PGmin_old, PG)) {
      std::swap(st.index[s], st.index[--st.active]);
      --s;
      continue;
    }
    PGmax_new = std::max(PGmax_new, PG);
    PGmin_new = std::min(PGmin_new, PG);
    if (std::abs(PG) > 1e-12) {
      const double old = a;
      a = std::min(std::max(a - G / st.QD[i], 0.0), st.upper[i]);
      const double delta = (a - old) * yi;
      rows.add(delta, r.w.data());
      r.w[d] += delta * B;
    }
  }
  st.PGmax_old = PGmax_new;
  st.PGmin_old = PGmin_new;
  return PGmax_new - PGmin_new;
}

}  // namespace detail

/// Solves one binary problem over `rows` (see the file comment); y and C
/// have rows.size() entries.
/// @tparam Rows size(), dimension(), load(i) (makes sample i current), and
///         for the current sample dot(w), add(delta, w) (w += delta x) and
///         squared_norm(); load may reuse a buffer (so Rows is not const).
template <class Rows>
LinearDcdResult dual_coordinate_descent(Rows& rows, const std::vector<std::int8_t>& y, const std::vector<double>& C,
                                        const DcdSettings& settings, std::uint64_t seed) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const std::size_t l = rows.size();
  const double B = settings.bias > 0.0 ? settings.bias : 0.0;
  LinearDcdResult r;
  r.w.assign(rows.dimension() + 1, 0.0);
  r.alpha.assign(l, 0.0);
  detail::DcdState st;
  st.diag.resize(l);
  st.upper.resize(l);
  st.QD.resize(l);
  st.index.resize(l);
  for (std::size_t i = 0; i < l; ++i) {
    st.diag[i] = settings.hinge ? 0.0 : 0.5 / C[i];
    st.upper[i] = settings.hinge ? C[i] : kInf;
    rows.load(i);
    st.QD[i] = st.diag[i] + rows.squared_norm() + B * B;
    st.index[i] = i;
  }
  st.active = l;
  core::Rng rng(seed);
  int epoch = 0;
  while (epoch < settings.max_epochs) {
    const double gap = detail::dcd_epoch(rows, y, B, st, r, rng);
    ++epoch;
    if (gap <= settings.tolerance) {
      if (st.active == l) {
        r.converged = true;
        break;
      }
      st.active = l;
      st.PGmax_old = kInf;
      st.PGmin_old = -kInf;
      continue;
    }
    if (st.PGmax_old <= 0.0) st.PGmax_old = kInf;
    if (st.PGmin_old >= 0.0) st.PGmin_old = -kInf;
  }
  r.epochs = epoch;
  return r;
}

}  // namespace centrist::classifiers
