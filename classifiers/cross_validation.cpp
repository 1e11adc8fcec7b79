#include "classifiers/cross_validation.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <variant>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "classifiers/metrics.hpp"
#include "core/random.hpp"
#include "kernels/kernel_matrix.hpp"
#include "kernels/sparse_kernels.hpp"
#include "kernels/sparse_rows.hpp"

namespace centrist::classifiers {
namespace {

// Passes only the cancellation polls of the nested trainings to the outer
// sink (their own tasks would interleave from several threads).
class PollingProgress final : public Progress {
 public:
  explicit PollingProgress(Progress& outer) : outer_(outer) {}
  void begin(std::string_view /*task*/, std::size_t /*total*/) override {}
  void advance(std::size_t /*steps*/) override { outer_.advance(0); }
  void end(std::string_view /*summary*/) override {}
  void note(std::string_view /*line*/) override {}

 private:
  Progress& outer_;
};

struct Fold {
  std::vector<int> train;     // ascending
  std::vector<int> held_out;  // ascending
};

std::vector<Fold> make_folds(const std::vector<int>& fold_of, int folds) {
  std::vector<Fold> out(static_cast<std::size_t>(folds));
  for (std::size_t i = 0; i < fold_of.size(); ++i) {
    for (int f = 0; f < folds; ++f) {
      auto& fold = out[static_cast<std::size_t>(f)];
      (fold_of[i] == f ? fold.held_out : fold.train).push_back(static_cast<int>(i));
    }
  }
  return out;
}

std::vector<double> sorted_unique(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}

int predict_from(const std::vector<BinaryTask>& tasks, const double* decision, int num_classes, std::vector<float>& scores) {
  combine_decisions(tasks, decision, num_classes, scores.data());
  return arg_max(scores.data(), num_classes);
}

RowMatrixXf rows_of(const RowsRef& X, const std::vector<int>& rows) {
  RowMatrixXf out(static_cast<Eigen::Index>(rows.size()), X.cols());
  for (std::size_t r = 0; r < rows.size(); ++r) out.row(static_cast<Eigen::Index>(r)) = X.row(rows[r]);
  return out;
}

std::vector<int> labels_of(const std::vector<int>& labels, const std::vector<int>& rows) {
  std::vector<int> out;
  out.reserve(rows.size());
  for (int r : rows) out.push_back(labels[static_cast<std::size_t>(r)]);
  return out;
}

// The jobs of one gamma: every (C, fold) pair, in parallel. predicted[c][i]
// is sample i's out-of-fold prediction with Cs[c].
struct GridRun {
  const std::vector<Fold>& folds;
  const std::vector<double>& Cs;
  ProgressTask& task;
  Progress& poll;

  template <class Job>
  std::vector<std::vector<int>> run(std::size_t n, Job&& job) const {
    const std::size_t k = folds.size();
    std::vector<std::vector<int>> predicted(Cs.size(), std::vector<int>(n, -1));
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, Cs.size() * k, 1), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t j = r.begin(); j < r.end(); ++j) {
        const std::size_t c = j / k;
        const Fold& fold = folds[j % k];
        if (!fold.held_out.empty()) job(fold, Cs[c], predicted[c]);
        task.advance();
      }
    });
    return predicted;
  }
};

// Out-of-fold predictions of every C on a precomputed Gram matrix.
std::vector<std::vector<int>> kernel_grid(const kernels::RowMatrixXf& gram, const std::vector<int>& labels,
                                          int num_classes, const SmoParams& smo, const MulticlassParams& multiclass,
                                          const GridRun& grid) {
  return grid.run(labels.size(), [&](const Fold& fold, double C, std::vector<int>& predicted) {
    const DualModel dual = train_dual_on_subset(gram, fold.train, labels, num_classes, C, smo, multiclass, grid.poll);
    const kernels::RowMatrixXd D = dual_decisions(gram, dual, fold.held_out);
    std::vector<float> scores(static_cast<std::size_t>(num_classes));
    for (std::size_t r = 0; r < fold.held_out.size(); ++r) {
      predicted[static_cast<std::size_t>(fold.held_out[r])] =
          predict_from(dual.tasks, D.row(static_cast<Eigen::Index>(r)).data(), num_classes, scores);
    }
  });
}

ClassifierParams with_C(ClassifierParams params, double C) {
  std::visit(
      [C](auto& p) {
        if constexpr (requires { p.C; }) p.C = C;
      },
      params);
  return params;
}

// Out-of-fold predictions of every C for classifiers without a kernel
// matrix (linear, hik-linear): each fold's rows are copied once (one fold
// at a time, so memory stays one fold's rows whatever k is) and its C
// values train in parallel.
std::vector<std::vector<int>> row_grid(const ClassifierParams& params, const RowsRef& X, const std::vector<int>& labels,
                                       int num_classes, const GridRun& grid) {
  std::vector<std::vector<int>> predicted(grid.Cs.size(), std::vector<int>(labels.size(), -1));
  for (const Fold& fold : grid.folds) {
    if (fold.held_out.empty()) {
      grid.task.advance(grid.Cs.size());
      continue;
    }
    const RowMatrixXf train_X = rows_of(X, fold.train);
    const RowMatrixXf held_X = rows_of(X, fold.held_out);
    const std::vector<int> train_labels = labels_of(labels, fold.train);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, grid.Cs.size(), 1), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t c = r.begin(); c < r.end(); ++c) {
        const AnyClassifier model = AnyClassifier::train(with_C(params, grid.Cs[c]), train_X, train_labels, num_classes, grid.poll);
        const std::vector<int> p = model.get().predict_all(held_X);
        for (std::size_t i = 0; i < p.size(); ++i) predicted[c][static_cast<std::size_t>(fold.held_out[i])] = p[i];
        grid.task.advance();
      }
    });
  }
  return predicted;
}

void check_gram_budget(std::size_t n, double cache_mb, const char* who) {
  const double bytes = static_cast<double>(n) * static_cast<double>(n) * sizeof(float);
  if (bytes > cache_mb * 1024.0 * 1024.0) {
    throw std::invalid_argument(std::string("cross_validate: the ") + who + " Gram matrix of " + std::to_string(n) +
                                " samples needs " + std::to_string(bytes / (1024.0 * 1024.0)) +
                                " MiB, more than cache_mb = " + std::to_string(cache_mb) +
                                " (raise cache_mb or choose C by hand)");
  }
}

CvPoint score(double C, double gamma, const std::vector<int>& labels, const std::vector<int>& predicted, int num_classes) {
  const ConfusionMatrix cm(labels, predicted, num_classes);
  return CvPoint{C, gamma, cm.mean_per_class_accuracy(), cm.overall_accuracy()};
}

}  // namespace

void CvParams::validate() const {
  if (folds < 2) throw std::invalid_argument("CvParams: folds must be >= 2, got " + std::to_string(folds));
  for (double c : C_grid) {
    if (!(std::isfinite(c) && c > 0.0)) throw std::invalid_argument("CvParams: C values must be finite and > 0, got " + std::to_string(c));
  }
  for (double g : gamma_factors) {
    if (!(std::isfinite(g) && g > 0.0)) {
      throw std::invalid_argument("CvParams: gamma factors must be finite and > 0, got " + std::to_string(g));
    }
  }
}

std::vector<double> default_C_grid(ClassifierKind kind) {
  std::vector<double> grid;
  const auto powers = [&grid](int from, int to, int step) {
    for (int e = from; e <= to; e += step) grid.push_back(std::ldexp(1.0, e));
  };
  switch (kind) {
    case ClassifierKind::hik_svm:
    case ClassifierKind::hik_linear: powers(-2, 8, 1); break;
    case ClassifierKind::kernel_svm: powers(-1, 7, 2); break;
    case ClassifierKind::linear_svm: powers(-10, 4, 1); break;
    case ClassifierKind::nearest_neighbor:
      throw std::invalid_argument("default_C_grid: the nearest-neighbour classifier has no C");
  }
  return grid;
}

std::vector<double> default_gamma_factors() { return {0x1p-2, 1.0, 0x1p2}; }

std::vector<int> stratified_folds(const std::vector<int>& labels, int num_classes, int folds, std::uint64_t seed) {
  if (folds < 2) throw std::invalid_argument("stratified_folds: folds must be >= 2, got " + std::to_string(folds));
  if (num_classes < 1) throw std::invalid_argument("stratified_folds: num_classes must be >= 1");
  std::vector<std::vector<int>> members(static_cast<std::size_t>(num_classes));
  for (std::size_t i = 0; i < labels.size(); ++i) {
    const int l = labels[i];
    if (l < 0 || l >= num_classes) {
      throw std::invalid_argument("stratified_folds: label " + std::to_string(l) + " of sample " + std::to_string(i) +
                                  " is outside [0, " + std::to_string(num_classes) + ")");
    }
    members[static_cast<std::size_t>(l)].push_back(static_cast<int>(i));
  }
  std::vector<int> fold(labels.size(), -1);
  std::size_t next = 0;
  for (std::size_t c = 0; c < members.size(); ++c) {
    std::vector<int>& m = members[c];
    if (m.size() < 2) {
      throw std::invalid_argument("stratified_folds: class " + std::to_string(c) + " has " + std::to_string(m.size()) +
                                  " sample(s); cross-validation needs at least 2 per class");
    }
    core::Rng rng(core::derive_seed(seed, c));
    rng.shuffle(m);
    for (std::size_t j = 0; j < m.size(); ++j) {
      fold[static_cast<std::size_t>(m[j])] = static_cast<int>((next + j) % static_cast<std::size_t>(folds));
    }
    next = (next + m.size()) % static_cast<std::size_t>(folds);
  }
  return fold;
}

DualModel train_dual_on_subset(const kernels::RowMatrixXf& gram, const std::vector<int>& subset,
                               const std::vector<int>& labels, int num_classes, double C, const SmoParams& smo,
                               const MulticlassParams& multiclass, Progress& progress) {
  const Eigen::Index n = gram.rows();
  if (gram.cols() != n) throw std::invalid_argument("train_dual_on_subset: the Gram matrix is not square");
  if (labels.size() != static_cast<std::size_t>(n)) {
    throw std::invalid_argument("train_dual_on_subset: " + std::to_string(labels.size()) + " labels for a Gram matrix of " +
                                std::to_string(n) + " samples");
  }
  for (std::size_t a = 0; a < subset.size(); ++a) {
    if (subset[a] < 0 || subset[a] >= n || (a > 0 && subset[a] <= subset[a - 1])) {
      throw std::invalid_argument("train_dual_on_subset: subset indices must be ascending and in [0, " +
                                  std::to_string(n) + ")");
    }
  }
  const auto m = static_cast<Eigen::Index>(subset.size());
  kernels::RowMatrixXf K(m, m);
  for (Eigen::Index a = 0; a < m; ++a) {
    const float* src = gram.row(subset[static_cast<std::size_t>(a)]).data();
    float* dst = K.row(a).data();
    for (Eigen::Index b = 0; b < m; ++b) dst[b] = src[subset[static_cast<std::size_t>(b)]];
  }
  const KernelSource source(K);
  DualModel dual = train_dual(source, labels_of(labels, subset), num_classes, C, smo, multiclass, progress);
  for (int& s : dual.support) s = subset[static_cast<std::size_t>(s)];
  return dual;
}

kernels::RowMatrixXd dual_decisions(const kernels::RowMatrixXf& gram, const DualModel& dual, const std::vector<int>& rows) {
  const Eigen::Index n = gram.rows();
  const auto bad = [n](int i) { return i < 0 || i >= n; };
  if (std::any_of(rows.begin(), rows.end(), bad) || std::any_of(dual.support.begin(), dual.support.end(), bad)) {
    throw std::invalid_argument("dual_decisions: an index is outside the Gram matrix of " + std::to_string(n) + " samples");
  }
  const auto T = static_cast<Eigen::Index>(dual.tasks.size());
  kernels::RowMatrixXd D(static_cast<Eigen::Index>(rows.size()), T);
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const float* g = gram.row(rows[r]).data();
    double* out = D.row(static_cast<Eigen::Index>(r)).data();
    for (Eigen::Index t = 0; t < T; ++t) out[t] = dual.bias(t);
    for (std::size_t s = 0; s < dual.support.size(); ++s) {
      const double k = g[dual.support[s]];
      const double* coef = dual.coef.row(static_cast<Eigen::Index>(s)).data();
      for (Eigen::Index t = 0; t < T; ++t) out[t] += coef[t] * k;
    }
  }
  return D;
}

CvResult cross_validate(const ClassifierParams& params, const RowsRef& X, const std::vector<int>& labels,
                        int num_classes, const CvParams& cv, Progress& progress) {
  cv.validate();
  classifiers::validate(params);
  const ClassifierKind kind = kind_of(params);
  if (kind == ClassifierKind::nearest_neighbor) {
    throw std::invalid_argument("cross_validate: the nearest-neighbour classifier has no C to choose");
  }
  if (num_classes < 2) throw std::invalid_argument("cross_validate: need at least 2 classes");
  if (static_cast<std::size_t>(X.rows()) != labels.size()) {
    throw std::invalid_argument("cross_validate: " + std::to_string(X.rows()) + " samples and " +
                                std::to_string(labels.size()) + " labels");
  }
  if (!X.allFinite()) throw std::invalid_argument("cross_validate: the features have a non-finite value");
  const std::vector<Fold> folds = make_folds(stratified_folds(labels, num_classes, cv.folds, cv.seed), cv.folds);
  const std::vector<double> Cs = sorted_unique(cv.C_grid.empty() ? default_C_grid(kind) : cv.C_grid);
  const auto* rbf_svm = std::get_if<KernelSvmParams>(&params);
  const bool search_gamma = rbf_svm != nullptr && rbf_svm->kernel.kind == kernels::KernelKind::rbf;
  const std::vector<double> gammas =
      search_gamma ? sorted_unique(cv.gamma_factors.empty() ? default_gamma_factors() : cv.gamma_factors)
                   : std::vector<double>{1.0};
  const std::size_t n = labels.size();

  CvResult result;
  result.folds = cv.folds;
  // points_by_gamma[g][c]
  std::vector<std::vector<CvPoint>> points_by_gamma(gammas.size());
  {
    ProgressTask task(progress, "cross-validation: " + std::to_string(cv.folds) + " folds x " +
                                    std::to_string(Cs.size() * gammas.size()) + " grid points",
                      static_cast<std::size_t>(cv.folds) * Cs.size() * gammas.size());
    PollingProgress poll(progress);
    const GridRun grid{folds, Cs, task, poll};
    const auto collect = [&](std::size_t g, double gamma, const std::vector<std::vector<int>>& predicted) {
      for (std::size_t c = 0; c < Cs.size(); ++c) points_by_gamma[g].push_back(score(Cs[c], gamma, labels, predicted[c], num_classes));
    };

    if (const auto* hik = std::get_if<HikSvmParams>(&params)) {
      check_gram_budget(n, hik->cache_mb, "HIK");
      // The matrix HikSvm trains on (hik_svm.cpp): sparse code when it applies.
      const kernels::SparseRows S = kernels::SparseRows::from_dense(X);
      const kernels::RowMatrixXf gram = kernels::sparse_kernel_applies(kernels::KernelKind::hik, S)
                                            ? kernels::sparse_gram_matrix(kernels::KernelKind::hik, S)
                                            : kernels::gram_matrix({kernels::KernelKind::hik}, X, kernels::GramMethod::dense);
      collect(0, 0.0, kernel_grid(gram, labels, num_classes, hik->solver, hik->multiclass, grid));
    } else if (const auto* svm = std::get_if<KernelSvmParams>(&params)) {
      check_gram_budget(n, svm->cache_mb, to_string(svm->kernel.kind).c_str());
      RowMatrixXf scaled;
      if (svm->scaling == FeatureScaling::unit_range) scaled = FeatureScaler::fit(X).transform(X);
      const RowsRef Xs = svm->scaling == FeatureScaling::unit_range ? RowsRef(scaled) : X;
      for (std::size_t g = 0; g < gammas.size(); ++g) {
        kernels::KernelParams kp = svm->kernel;
        if (search_gamma) kp.gamma = svm->kernel.gamma * gammas[g];
        kp.validate();
        const kernels::RowMatrixXf gram = kernels::gram_matrix(kp, Xs);  // as KernelSvm::do_train
        collect(g, search_gamma ? kp.gamma : 0.0, kernel_grid(gram, labels, num_classes, svm->solver, svm->multiclass, grid));
      }
    } else {
      collect(0, 0.0, row_grid(params, X, labels, num_classes, grid));
    }
  }

  // C ascending, then gamma ascending; the first maximum wins the ties.
  for (std::size_t c = 0; c < Cs.size(); ++c)
    for (std::size_t g = 0; g < gammas.size(); ++g) result.points.push_back(points_by_gamma[g][c]);
  for (std::size_t i = 1; i < result.points.size(); ++i) {
    if (result.points[i].mean_per_class_accuracy > result.points[result.best].mean_per_class_accuracy) result.best = i;
  }
  result.chosen = params;
  const CvPoint& best = result.best_point();
  std::visit(
      [&best](auto& p) {
        if constexpr (requires { p.C; }) p.C = best.C;
        if constexpr (std::is_same_v<std::decay_t<decltype(p)>, KernelSvmParams>) {
          if (best.gamma > 0.0) p.kernel.gamma = best.gamma;
        }
      },
      result.chosen);
  return result;
}

}  // namespace centrist::classifiers
