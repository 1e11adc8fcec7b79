#include "classifiers/hik_linear_solver.hpp"

#include <algorithm>
#include <array>
#include <cstdlib>
#include <memory>
#include <new>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

#include "core/random.hpp"
#include "core/simd.hpp"

namespace centrist::classifiers {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
using Lanes = std::array<double, kLanes>;

// g[t] = sum over the row's outputs of value * W[index][t], in four
// interleaved partial sums (output k into sum k % 4, added up in a fixed
// order at the end): the sums are the same on every instruction set, and
// four independent chains hide the latency of the additions.
CENTRIST_MULTIVERSION
void lanes_dot(const std::uint32_t* index, const float* values, std::size_t n, const double* W, double* g) {
  double acc[4][kLanes] = {};
  std::size_t k = 0;
  for (; k + 4 <= n; k += 4) {
    for (std::size_t u = 0; u < 4; ++u) {
      const double v = values[k + u];
      const double* w = W + static_cast<std::size_t>(index[k + u]) * kLanes;
      for (std::size_t t = 0; t < kLanes; ++t) acc[u][t] += v * w[t];
    }
  }
  for (std::size_t u = 0; k < n; ++k, ++u) {
    const double v = values[k];
    const double* w = W + static_cast<std::size_t>(index[k]) * kLanes;
    for (std::size_t t = 0; t < kLanes; ++t) acc[u][t] += v * w[t];
  }
  for (std::size_t t = 0; t < kLanes; ++t) g[t] = (acc[0][t] + acc[1][t]) + (acc[2][t] + acc[3][t]);
}

// W[index][t] += delta[t] * value for every output of the row (delta 0:
// the lane is unchanged).
CENTRIST_MULTIVERSION
void lanes_add(const std::uint32_t* index, const float* values, std::size_t n, const double* delta, double* W) {
  for (std::size_t k = 0; k < n; ++k) {
    const double v = values[k];
    double* w = W + static_cast<std::size_t>(index[k]) * kLanes;
    for (std::size_t t = 0; t < kLanes; ++t) w[t] += delta[t] * v;
  }
}

// The working weights, one cache line (kLanes doubles) per mapped dimension.
class AlignedWeights {
 public:
  explicit AlignedWeights(std::size_t rows)
      : data_(static_cast<double*>(std::aligned_alloc(64, rows * kLanes * sizeof(double)))), size_(rows * kLanes) {
    if (data_ == nullptr) throw std::bad_alloc();
    std::fill(data_.get(), data_.get() + size_, 0.0);
  }
  double* data() noexcept { return data_.get(); }
  std::vector<double> copy() const { return {data_.get(), data_.get() + size_}; }

 private:
  struct Free {
    void operator()(double* p) const noexcept { std::free(p); }
  };
  std::unique_ptr<double, Free> data_;
  std::size_t size_;
};
static_assert(kLanes * sizeof(double) == 64);

// Per-lane state of the solve (LIBLINEAR's bookkeeping, one copy per lane).
struct JointState {
  std::size_t lanes = 0;
  std::vector<double> alpha, QD;    // sample-major, kLanes per sample
  std::vector<std::uint8_t> active;  // per sample: bit t = active in lane t
  std::array<std::size_t, kLanes> members{}, active_count{};
  Lanes PGmax_old{}, PGmin_old{}, PGmax_new{}, PGmin_new{};
  std::uint8_t running = 0;  // lanes not converged
};

class JointSolver {
 public:
  JointSolver(const kernels::SparseRows& S, const HikFeatureMap& map, const std::vector<LaneProblem>& problems,
              const DcdSettings& settings)
      : S_(S), map_(map), problems_(problems), settings_(settings), B_(settings.bias > 0.0 ? settings.bias : 0.0),
        D_(map.output_dimension()) {}

  JointDcdResult solve(std::uint64_t seed);

 private:
  void map_row(std::size_t i) { map_.map_row(S_.row_indices(i), S_.row_values(i), S_.row_nnz(i), row_); }
  void initialise(JointDcdResult& r);
  void visit(std::size_t i, std::uint8_t lanes, double* W);
  void end_epoch(JointDcdResult& r);

  const kernels::SparseRows& S_;
  const HikFeatureMap& map_;
  const std::vector<LaneProblem>& problems_;
  const DcdSettings settings_;
  const double B_;
  const std::size_t D_;
  JointState st_;
  MappedRow row_;
};

void JointSolver::initialise(JointDcdResult& r) {
  const std::size_t l = S_.rows();
  st_.lanes = problems_.size();
  st_.alpha.assign(l * kLanes, 0.0);
  st_.QD.assign(l * kLanes, 0.0);
  st_.active.assign(l, 0);
  r.epochs.assign(st_.lanes, 0);
  r.converged.assign(st_.lanes, false);
  for (std::size_t i = 0; i < l; ++i) {
    map_row(i);
    const double sq = row_.squared_norm();
    for (std::size_t t = 0; t < st_.lanes; ++t) {
      if (problems_[t].y[i] == 0) continue;
      const double C = problems_[t].C[i];
      st_.QD[i * kLanes + t] = (settings_.hinge ? 0.0 : 0.5 / C) + sq + B_ * B_;
      st_.active[i] = static_cast<std::uint8_t>(st_.active[i] | (1u << t));
      ++st_.members[t];
    }
  }
  for (std::size_t t = 0; t < st_.lanes; ++t) {
    st_.active_count[t] = st_.members[t];
    st_.PGmax_old[t] = kInf;
    st_.PGmin_old[t] = -kInf;
    if (st_.members[t] > 0) st_.running = static_cast<std::uint8_t>(st_.running | (1u << t));
    else r.converged[t] = true;
  }
}

void JointSolver::visit(std::size_t i, std::uint8_t lanes, double* W) {
  map_row(i);
  double g[kLanes];
  lanes_dot(row_.index.data(), row_.values.data(), row_.index.size(), W, g);
  double delta[kLanes] = {};
  bool changed = false;
  const double* bias = W + D_ * kLanes;
  for (std::size_t t = 0; t < st_.lanes; ++t) {
    if (((lanes >> t) & 1u) == 0) continue;
    const double y = problems_[t].y[i];
    const double C = problems_[t].C[i];
    const double diag = settings_.hinge ? 0.0 : 0.5 / C;
    const double upper = settings_.hinge ? C : kInf;
    double& a = st_.alpha[i * kLanes + t];
    const double G = y * (g[t] + bias[t] * B_) - 1.0 + diag * a;
    double PG = 0.0;
    if (!detail::projected_gradient(G, a, upper, st_.PGmax_old[t], st_.PGmin_old[t], PG)) {
      st_.active[i] = static_cast<std::uint8_t>(st_.active[i] & ~(1u << t));
      --st_.active_count[t];
      continue;
    }
    st_.PGmax_new[t] = std::max(st_.PGmax_new[t], PG);
    st_.PGmin_new[t] = std::min(st_.PGmin_new[t], PG);
    if (std::abs(PG) > 1e-12) {
      const double old = a;
      a = std::min(std::max(a - G / st_.QD[i * kLanes + t], 0.0), upper);
      delta[t] = (a - old) * y;
      changed = true;
    }
  }
  if (!changed) return;
  lanes_add(row_.index.data(), row_.values.data(), row_.index.size(), delta, W);
  double* b = W + D_ * kLanes;
  for (std::size_t t = 0; t < kLanes; ++t) b[t] += delta[t] * B_;
}

void JointSolver::end_epoch(JointDcdResult& r) {
  for (std::size_t t = 0; t < st_.lanes; ++t) {
    if (((st_.running >> t) & 1u) == 0) continue;
    ++r.epochs[t];
    if (st_.PGmax_new[t] - st_.PGmin_new[t] <= settings_.tolerance) {
      if (st_.active_count[t] == st_.members[t]) {
        r.converged[t] = true;
        st_.running = static_cast<std::uint8_t>(st_.running & ~(1u << t));
        continue;
      }
      // Converged on the shrunk set: check again on every sample.
      for (std::size_t i = 0; i < S_.rows(); ++i) {
        if (problems_[t].y[i] != 0) st_.active[i] = static_cast<std::uint8_t>(st_.active[i] | (1u << t));
      }
      st_.active_count[t] = st_.members[t];
      st_.PGmax_old[t] = kInf;
      st_.PGmin_old[t] = -kInf;
      continue;
    }
    st_.PGmax_old[t] = st_.PGmax_new[t] <= 0.0 ? kInf : st_.PGmax_new[t];
    st_.PGmin_old[t] = st_.PGmin_new[t] >= 0.0 ? -kInf : st_.PGmin_new[t];
  }
}

JointDcdResult JointSolver::solve(std::uint64_t seed) {
  JointDcdResult r;
  initialise(r);
  AlignedWeights W(D_ + 1);
  std::vector<std::size_t> order(S_.rows());
  std::iota(order.begin(), order.end(), std::size_t{0});
  core::Rng rng(seed);
  for (int epoch = 0; st_.running != 0 && epoch < settings_.max_epochs; ++epoch) {
    for (std::size_t k = 0; k + 1 < order.size(); ++k) std::swap(order[k], order[k + rng.below(order.size() - k)]);
    st_.PGmax_new.fill(-kInf);
    st_.PGmin_new.fill(kInf);
    for (std::size_t i : order) {
      const auto lanes = static_cast<std::uint8_t>(st_.active[i] & st_.running);
      if (lanes != 0) visit(i, lanes, W.data());
    }
    end_epoch(r);
  }
  r.weights = W.copy();
  return r;
}

}  // namespace

JointDcdResult solve_joint_dcd(const kernels::SparseRows& S, const HikFeatureMap& map,
                               const std::vector<LaneProblem>& problems, const DcdSettings& settings,
                               std::uint64_t seed) {
  if (problems.size() > kLanes) {
    throw std::invalid_argument("solve_joint_dcd: " + std::to_string(problems.size()) + " problems, at most " +
                                std::to_string(kLanes));
  }
  for (const LaneProblem& p : problems) {
    if (p.y.size() != S.rows() || p.C.size() != S.rows()) {
      throw std::invalid_argument("solve_joint_dcd: labels or bounds of another size than the samples");
    }
  }
  if (map.input_dimension() != S.cols()) throw std::invalid_argument("solve_joint_dcd: the map is of another dimension");
  return JointSolver(S, map, problems, settings).solve(seed);
}

}  // namespace centrist::classifiers
