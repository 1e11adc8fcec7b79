#include "classifiers/hik_linear_svm.hpp"

#include <cmath>
#include <string>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "classifiers/hik_linear_solver.hpp"
#include "core/random.hpp"
#include "kernels/sparse_rows.hpp"

namespace centrist::classifiers {
namespace {

// The problem of `task` on all n samples (y = 0 outside its two classes).
LaneProblem lane_problem(const BinaryTask& task, const std::vector<int>& labels, double C,
                         const std::vector<double>& class_weight) {
  const BinaryProblem p = binary_problem(task, labels, C, class_weight);
  LaneProblem lane;
  lane.y.assign(labels.size(), 0);
  lane.C.assign(labels.size(), 0.0);
  for (std::size_t k = 0; k < p.subset.size(); ++k) {
    const auto i = static_cast<std::size_t>(p.subset[k]);
    lane.y[i] = p.y[k];
    lane.C[i] = p.C[k];
  }
  return lane;
}

void require_non_negative(const kernels::SparseRows& S) {
  for (std::size_t i = 0; i < S.rows(); ++i) {
    for (std::size_t e = 0; e < S.row_nnz(i); ++e) {
      if (S.row_values(i)[e] < 0.0f) {
        throw std::invalid_argument("HikLinearSvm: the intersection kernel's feature map needs non-negative features; "
                                    "sample " + std::to_string(i) + " has " + std::to_string(S.row_values(i)[e]) +
                                    " in dimension " + std::to_string(S.row_indices(i)[e]));
      }
    }
  }
}

}  // namespace

void HikLinearSvmParams::validate() const {
  if (!(std::isfinite(C) && C > 0.0)) throw std::invalid_argument("HikLinearSvmParams: C must be finite and > 0, got " + std::to_string(C));
  if (!(std::isfinite(tolerance) && tolerance > 0.0)) throw std::invalid_argument("HikLinearSvmParams: tolerance must be finite and > 0");
  if (max_epochs < 1) throw std::invalid_argument("HikLinearSvmParams: max_epochs must be >= 1");
  if (!std::isfinite(bias)) throw std::invalid_argument("HikLinearSvmParams: bias must be finite");
  if (!(std::isfinite(cache_mb) && cache_mb >= 0.0)) throw std::invalid_argument("HikLinearSvmParams: cache_mb must be finite and >= 0");
  map.validate();
  multiclass.validate();
}

DcdSettings HikLinearSvmParams::dcd() const noexcept {
  return DcdSettings{loss == LinearLoss::hinge, tolerance, max_epochs, bias};
}

void HikLinearSvm::do_train(const RowsRef& X, const std::vector<int>& labels, int num_classes, Progress& progress) {
  params_.validate();
  const kernels::SparseRows S = kernels::SparseRows::from_dense(X);
  require_non_negative(S);
  map_ = HikFeatureMap(params_.map, S);
  tops_ = map_.tops();
  const std::vector<double> weight = params_.multiclass.weights(labels, num_classes);
  tasks_ = binary_tasks(params_.multiclass.strategy, num_classes);
  const std::size_t T = tasks_.size();
  const std::size_t D = map_.output_dimension();
  ProgressTask task(progress, "training " + std::to_string(T) + " linear SVMs on the HIK feature map", T);
  // Tasks in groups of kLanes solved together (fixed groups: the result does
  // not depend on the threads), the groups in parallel.
  const std::size_t groups = (T + kLanes - 1) / kLanes;
  const MappedRowCache rows(S, map_, static_cast<std::size_t>(params_.cache_mb * 1024.0 * 1024.0));
  std::vector<JointDcdResult> results(groups);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, groups, 1), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t g = r.begin(); g < r.end(); ++g) {
      std::vector<LaneProblem> lanes;
      for (std::size_t t = g * kLanes; t < std::min(T, (g + 1) * kLanes); ++t) {
        lanes.push_back(lane_problem(tasks_[t], labels, params_.C, weight));
      }
      results[g] = solve_joint_dcd(rows, lanes, params_.dcd(), core::derive_seed(params_.seed, g));
      task.advance(lanes.size());
    }
  });
  weights_ = RowMatrixXd::Zero(static_cast<Eigen::Index>(D + 1), static_cast<Eigen::Index>(T));
  epochs_.assign(T, 0);
  const double B = params_.bias > 0.0 ? params_.bias : 0.0;
  for (std::size_t t = 0; t < T; ++t) {
    const JointDcdResult& res = results[t / kLanes];
    const std::size_t lane = t % kLanes;
    for (std::size_t k = 0; k <= D; ++k) {
      weights_(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(t)) = res.weights[k * kLanes + lane] * (k == D ? B : 1.0);
    }
    epochs_[t] = res.epochs[lane];
  }
}

void HikLinearSvm::rebuild() {
  const auto bad = [](const std::string& what) { throw std::runtime_error(std::string(kName) + " archive: " + what); };
  params_.validate();
  const auto d = static_cast<std::size_t>(dimension_);
  if (params_.map.kind == HikMapKind::piecewise) {
    if (tops_.size() != d) bad("piecewise map grid of the wrong size");
    map_ = HikFeatureMap::piecewise(params_.map, tops_);
  } else {
    if (!tops_.empty()) bad("grid tops for a homogeneous map");
    map_ = HikFeatureMap(params_.map, d);
  }
  check_tasks(params_.multiclass.strategy, kName);
  if (static_cast<std::size_t>(weights_.rows()) != map_.output_dimension() + 1 ||
      static_cast<std::size_t>(weights_.cols()) != tasks_.size()) {
    bad("weights of the wrong shape");
  }
  if (epochs_.size() != tasks_.size()) bad("epochs of the wrong size");
}

void HikLinearSvm::compute_decisions(const float* x, double* out) const {
  const std::size_t T = tasks_.size();
  const std::size_t d = map_.input_dimension();
  constexpr std::size_t kChunk = 256;
  std::uint32_t idx[kChunk];
  float val[kChunk];
  std::vector<float> psi(map_.width());
  for (std::size_t t = 0; t < T; ++t) out[t] = 0.0;
  for (std::size_t begin = 0; begin < d; begin += kChunk) {
    const std::size_t count = kernels::gather_nonzeros(x, begin, std::min(d, begin + kChunk), idx, val);
    for (std::size_t e = 0; e < count; ++e) {
      const std::uint32_t dim = idx[e];
      const std::size_t n = map_.map_value(dim, val[e], psi.data());
      const double* w = weights_.row(static_cast<Eigen::Index>(map_.offset(dim))).data();
      for (std::size_t j = 0; j < n; ++j, w += T) {
        const double v = psi[j];
        for (std::size_t t = 0; t < T; ++t) out[t] += v * w[t];
      }
    }
  }
  const double* bias = weights_.row(static_cast<Eigen::Index>(map_.output_dimension())).data();
  for (std::size_t t = 0; t < T; ++t) out[t] += bias[t];
}

}  // namespace centrist::classifiers
