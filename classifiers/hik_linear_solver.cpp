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

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "core/random.hpp"
#include "kernels/isa_kernels.hpp"

namespace centrist::classifiers {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
using Lanes = std::array<double, kLanes>;
// Working weights in float: the solver is bound by the memory it streams
// (kLanes weights per mapped output per visit); products and sums are in
// double (kernels/isa_kernels.hpp: lanes_dot, lanes_add).
using Weight = float;
static_assert(kLanes == kernels::detail::kLinearLanes, "the solver's lanes are the kernels' lanes");

// The working weights, kLanes per mapped dimension, aligned to cache lines.
class AlignedWeights {
 public:
  explicit AlignedWeights(std::size_t rows)
      : data_(static_cast<Weight*>(std::aligned_alloc(64, rows * kLanes * sizeof(Weight)))), size_(rows * kLanes) {
    if (data_ == nullptr) throw std::bad_alloc();
    std::fill(data_.get(), data_.get() + size_, Weight{0});
  }
  Weight* data() noexcept { return data_.get(); }
  std::vector<double> copy() const { return {data_.get(), data_.get() + size_}; }  // widened

 private:
  struct Free {
    void operator()(Weight* p) const noexcept { std::free(p); }
  };
  std::unique_ptr<Weight, Free> data_;
  std::size_t size_;
};
static_assert(64 % (kLanes * sizeof(Weight)) == 0);

// Per-lane state of the solve (LIBLINEAR's bookkeeping, one copy per lane).
struct JointState {
  std::size_t lanes = 0;
  std::vector<double> alpha, QD;    // sample-major, kLanes per sample
  std::vector<std::uint8_t> active;  // per sample: bit t = active in lane t
  std::array<std::size_t, kLanes> members{}, active_count{};
  Lanes PGmax_old{}, PGmin_old{}, PGmax_new{}, PGmin_new{};
  Lanes bias{};  // the weight of the bias feature, per lane
  std::uint8_t running = 0;  // lanes not converged
};

class JointSolver {
 public:
  JointSolver(const MappedRowCache& rows, const std::vector<LaneProblem>& problems, const DcdSettings& settings)
      : rows_(rows), problems_(problems), settings_(settings), B_(settings.bias > 0.0 ? settings.bias : 0.0),
        D_(rows.map().output_dimension()), l_(rows.rows().rows()) {}

  JointDcdResult solve(std::uint64_t seed);

 private:
  void load(std::size_t i) { rows_.get(i, buffer_, index_, values_, n_); }
  double squared_norm() const noexcept {
    double s = 0.0;
    for (std::size_t k = 0; k < n_; ++k) s += static_cast<double>(values_[k]) * values_[k];
    return s;
  }
  void initialise(JointDcdResult& r);
  void visit(std::size_t i, std::uint8_t lanes, Weight* W);
  void end_epoch(JointDcdResult& r);

  const MappedRowCache& rows_;
  const std::vector<LaneProblem>& problems_;
  const DcdSettings settings_;
  const double B_;
  const std::size_t D_;
  const std::size_t l_;
  JointState st_;
  // The current row's outputs (in the cache or in buffer_).
  MappedRow buffer_;
  const std::uint32_t* index_ = nullptr;
  const float* values_ = nullptr;
  std::size_t n_ = 0;
};

void JointSolver::initialise(JointDcdResult& r) {
  const std::size_t l = l_;
  st_.lanes = problems_.size();
  st_.alpha.assign(l * kLanes, 0.0);
  st_.QD.assign(l * kLanes, 0.0);
  st_.active.assign(l, 0);
  r.epochs.assign(st_.lanes, 0);
  r.converged.assign(st_.lanes, false);
  for (std::size_t i = 0; i < l; ++i) {
    load(i);
    const double sq = squared_norm();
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

void JointSolver::visit(std::size_t i, std::uint8_t lanes, Weight* W) {
  load(i);
  double g[kLanes];
  kernels::detail::isa_kernels().lanes_dot(index_, values_, n_, W, g);
  double delta[kLanes] = {};
  bool changed = false;
  const double* bias = st_.bias.data();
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
  kernels::detail::isa_kernels().lanes_add(index_, values_, n_, delta, W);
  double* b = st_.bias.data();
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
      for (std::size_t i = 0; i < l_; ++i) {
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
  AlignedWeights W(D_);
  std::vector<std::size_t> order(l_);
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
  r.weights.insert(r.weights.end(), st_.bias.begin(), st_.bias.end());
  return r;
}

}  // namespace

MappedRowCache::MappedRowCache(const kernels::SparseRows& S, const HikFeatureMap& map, std::size_t budget_bytes)
    : S_(S), map_(map) {
  if (map.input_dimension() != S.cols()) throw std::invalid_argument("MappedRowCache: the map is of another dimension");
  // Pass 1: the number of outputs of every row; pass 2 fills the rows that fit.
  std::vector<std::size_t> outputs(S.rows());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, S.rows()), [&](const tbb::blocked_range<std::size_t>& r) {
    MappedRow row;
    for (std::size_t i = r.begin(); i < r.end(); ++i) {
      map.map_row(S.row_indices(i), S.row_values(i), S.row_nnz(i), row);
      outputs[i] = row.index.size();
    }
  });
  constexpr std::size_t kBytes = sizeof(std::uint32_t) + sizeof(float);
  std::size_t total = 0;
  for (std::size_t i = 0; i < S.rows() && (total + outputs[i]) * kBytes <= budget_bytes; ++i) {
    total += outputs[i];
    start_.push_back(total);
  }
  index_.resize(total);
  values_.resize(total);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, cached_rows()), [&](const tbb::blocked_range<std::size_t>& r) {
    MappedRow row;
    for (std::size_t i = r.begin(); i < r.end(); ++i) {
      map.map_row(S.row_indices(i), S.row_values(i), S.row_nnz(i), row);
      std::copy(row.index.begin(), row.index.end(), index_.begin() + static_cast<std::ptrdiff_t>(start_[i]));
      std::copy(row.values.begin(), row.values.end(), values_.begin() + static_cast<std::ptrdiff_t>(start_[i]));
    }
  });
}

void MappedRowCache::get(std::size_t i, MappedRow& buffer, const std::uint32_t*& index, const float*& values,
                         std::size_t& n) const {
  if (i < cached_rows()) {
    index = index_.data() + start_[i];
    values = values_.data() + start_[i];
    n = start_[i + 1] - start_[i];
    return;
  }
  map_.map_row(S_.row_indices(i), S_.row_values(i), S_.row_nnz(i), buffer);
  index = buffer.index.data();
  values = buffer.values.data();
  n = buffer.index.size();
}

JointDcdResult solve_joint_dcd(const MappedRowCache& rows, const std::vector<LaneProblem>& problems,
                               const DcdSettings& settings, std::uint64_t seed) {
  const std::size_t l = rows.rows().rows();
  if (problems.size() > kLanes) {
    throw std::invalid_argument("solve_joint_dcd: " + std::to_string(problems.size()) + " problems, at most " +
                                std::to_string(kLanes));
  }
  for (const LaneProblem& p : problems) {
    if (p.y.size() != l || p.C.size() != l) {
      throw std::invalid_argument("solve_joint_dcd: labels or bounds of another size than the samples");
    }
  }
  return JointSolver(rows, problems, settings).solve(seed);
}

}  // namespace centrist::classifiers
