#include "classifiers/hik_svm.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <memory>
#include <optional>

#include <tbb/info.h>

#include "core/enum_names.hpp"
#include "core/memory.hpp"
#include "kernels/kernel_functions.hpp"
#include "kernels/kernel_matrix.hpp"
#include "kernels/sparse_kernels.hpp"

namespace centrist::classifiers {

CENTRIST_ENUM_NAMES(HikEvaluation, hik_evaluation_from_string, "HIK evaluation",
                    {HikEvaluation::exact, "exact"}, {HikEvaluation::table, "table"},
                    {HikEvaluation::direct, "direct"})

struct HikSvm::Tables {
  std::atomic<std::size_t> row_queries{0};
  std::once_flag direct_built;
  HikPostings postings;
  std::once_flag built;
  kernels::HikSumEvaluator exact;
  kernels::HikSumTable table;
};

void HikSvmParams::validate() const {
  if (!(std::isfinite(C) && C > 0.0)) throw std::invalid_argument("HikSvmParams: C must be finite and > 0, got " + std::to_string(C));
  if (!(std::isfinite(cache_mb) && cache_mb > 0.0)) throw std::invalid_argument("HikSvmParams: cache_mb must be finite and > 0");
  if (table_knots < 2) throw std::invalid_argument("HikSvmParams: table_knots must be >= 2, got " + std::to_string(table_knots));
  solver.validate();
  multiclass.validate();
}

HikSvm train_hik_svm(const RowsRef& X, const std::vector<int>& labels, int num_classes, const HikSvmParams& params,
                     Progress& progress) {
  HikSvm svm(params);
  svm.train(X, labels, num_classes, progress);
  return svm;
}

void HikSvm::set_evaluation(HikEvaluation evaluation, int table_knots) {
  HikSvmParams p = params_;
  p.evaluation = evaluation;
  p.table_knots = table_knots;
  p.validate();
  params_ = p;
  tables_ = std::make_shared<Tables>();  // the table depends on the knots
}

void HikSvm::do_train(const RowsRef& X, const std::vector<int>& labels, int num_classes, Progress& progress) {
  params_.validate();
  const kernels::SparseRows S = kernels::SparseRows::from_dense(X);
  const std::size_t n = S.rows();
  const bool sparse = kernels::sparse_kernel_applies(kernels::KernelKind::hik, S);
  const double budget = params_.cache_mb * 1024.0 * 1024.0;

  kernels::RowMatrixXf gram;
  std::optional<KernelSource> source;
  kernels::SparseKernelIndex index;
  if (static_cast<double>(n) * static_cast<double>(n) * sizeof(float) <= budget) {
    core::require_memory("HikSvm: HIK kernel matrix", n, n, sizeof(float));
    ProgressTask task(progress, "HIK kernel matrix", 0);
    gram = sparse ? kernels::sparse_gram_matrix(kernels::KernelKind::hik, S)
                  : kernels::gram_matrix({kernels::KernelKind::hik}, X, kernels::GramMethod::dense);
    source.emplace(gram);
  } else {
    // Rows on demand, computed exactly as the Gram matrix would hold them.
    std::vector<float> diagonal(n);
    KernelSource::RowFunction row;
    if (sparse) {
      index = kernels::SparseKernelIndex(kernels::KernelKind::hik, S);
      for (std::size_t i = 0; i < n; ++i) diagonal[i] = index.value(S.row_indices(i), S.row_values(i), S.row_nnz(i), i);
      row = [&S, &index, n](std::size_t i, const std::vector<int>& subset, float* out) {
        if (subset.size() == n) {
          index.row(S.row_indices(i), S.row_values(i), S.row_nnz(i), out);
          return;
        }
        std::vector<float> full(n);
        index.row(S.row_indices(i), S.row_values(i), S.row_nnz(i), full.data());
        for (std::size_t t = 0; t < subset.size(); ++t) out[t] = full[static_cast<std::size_t>(subset[t])];
      };
    } else {
      for (std::size_t i = 0; i < n; ++i) {
        const float* xi = X.row(static_cast<Eigen::Index>(i)).data();
        diagonal[i] = kernels::hik(xi, xi, static_cast<std::size_t>(X.cols()));
      }
      row = [&X](std::size_t i, const std::vector<int>& subset, float* out) {
        const float* xi = X.row(static_cast<Eigen::Index>(i)).data();
        for (std::size_t t = 0; t < subset.size(); ++t) {
          out[t] = kernels::hik(xi, X.row(subset[t]).data(), static_cast<std::size_t>(X.cols()));
        }
      };
    }
    const auto workers = static_cast<double>(std::max(1, tbb::info::default_concurrency()));
    source.emplace(n, std::move(row), std::move(diagonal), static_cast<std::size_t>(budget / workers));
  }
  DualModel dual = train_dual(*source, labels, num_classes, params_.C, params_.solver, params_.multiclass, progress);
  tasks_ = std::move(dual.tasks);
  support_ = S.select_rows(dual.support);
  coef_ = std::move(dual.coef);
  bias_ = std::move(dual.bias);
  stats_ = std::move(dual.stats);
  num_classes_ = num_classes;  // rebuild() checks the shape
  dimension_ = static_cast<int>(X.cols());
  rebuild();
}

void HikSvm::rebuild() {
  const auto bad = [](const std::string& what) { throw std::runtime_error(std::string(kName) + " archive: " + what); };
  check_tasks(params_.multiclass.strategy, kName);
  if (support_.cols() != static_cast<std::size_t>(dimension_)) bad("support vectors of another dimension");
  if (static_cast<std::size_t>(coef_.rows()) != support_.rows() || static_cast<std::size_t>(coef_.cols()) != tasks_.size()) {
    bad("coefficient matrix of the wrong shape");
  }
  if (static_cast<std::size_t>(bias_.size()) != tasks_.size()) bad("bias of the wrong size");
  params_.validate();
  tables_ = std::make_shared<Tables>();
}

const HikPostings& HikSvm::postings() const {
  std::call_once(tables_->direct_built, [this] { tables_->postings = HikPostings(support_); });
  return tables_->postings;
}

bool HikSvm::kernel_rows_from_support(std::size_t queries) const {
  // A plain load once the model has served its first queries: batch
  // prediction on many threads then shares the counter's line read-only.
  std::atomic<std::size_t>& served = tables_->row_queries;
  if (served.load(std::memory_order_relaxed) >= kRowQueries) return false;
  return served.fetch_add(queries, std::memory_order_relaxed) + queries <= kRowQueries;
}

const HikSvm::Tables& HikSvm::tables() const {
  std::call_once(tables_->built, [this] {
    if (support_.rows() == 0) return;
    tables_->exact = kernels::HikSumEvaluator(support_, coef_);
    if (params_.evaluation == HikEvaluation::table) tables_->table = kernels::HikSumTable(tables_->exact, params_.table_knots);
  });
  return *tables_;
}

const kernels::HikSumEvaluator& HikSvm::evaluator() const {
  require_trained("HikSvm::evaluator");
  return tables().exact;
}

void HikSvm::decisions_from_kernel(const float* k, double* out) const noexcept {
  const std::size_t T = tasks_.size();
  for (std::size_t t = 0; t < T; ++t) out[t] = 0.0;
  for (std::size_t j = 0; j < support_.rows(); ++j) {
    const double* c = coef_.row(static_cast<Eigen::Index>(j)).data();
    const double kj = k[j];
    for (std::size_t t = 0; t < T; ++t) out[t] += c[t] * kj;
  }
  for (std::size_t t = 0; t < T; ++t) out[t] += bias_(static_cast<Eigen::Index>(t));
}

void HikSvm::compute_decisions(const float* x, double* out) const {
  const std::size_t T = tasks_.size();
  if (support_.rows() == 0) {
    std::fill(out, out + T, 0.0);
    for (std::size_t t = 0; t < T; ++t) out[t] += bias_(static_cast<Eigen::Index>(t));
    return;
  }
  if (params_.evaluation == HikEvaluation::direct) {
    if (std::any_of(x, x + dimension_, [](float v) { return v < 0.0f; })) return naive_decisions(x, out);
    std::vector<float> k(support_.rows());
    if (kernel_rows_from_support(1)) {
      hik_kernel_row(support_, x, k.data());
    } else {
      postings().kernel_row(x, k.data());
    }
    return decisions_from_kernel(k.data(), out);
  }
  if (params_.evaluation == HikEvaluation::table) {
    tables().table.evaluate(x, out);
  } else {
    tables().exact.evaluate(x, out);
  }
  for (std::size_t t = 0; t < T; ++t) out[t] += bias_(static_cast<Eigen::Index>(t));
}

void HikSvm::naive_decisions(const float* x, double* out) const {
  require_trained("HikSvm::naive_decisions");
  const std::size_t T = tasks_.size();
  const auto d = static_cast<std::size_t>(dimension_);
  std::vector<float> sv(d);
  for (std::size_t t = 0; t < T; ++t) out[t] = bias_(static_cast<Eigen::Index>(t));
  for (std::size_t s = 0; s < support_.rows(); ++s) {
    support_.row_to_dense(s, sv.data());
    const double k = kernels::hik(sv.data(), x, d);
    for (std::size_t t = 0; t < T; ++t) out[t] += coef_(static_cast<Eigen::Index>(s), static_cast<Eigen::Index>(t)) * k;
  }
}

void HikSvm::do_scores_block(const RowsRef& X, Eigen::Index begin, Eigen::Index end, float* out) const {
  const bool negative = (X.middleRows(begin, end - begin).array() < 0.0f).any();
  if (params_.evaluation != HikEvaluation::direct || support_.rows() == 0 || negative) {
    return Classifier::do_scores_block(X, begin, end, out);
  }
  const std::size_t n = support_.rows();
  std::vector<double> decision(tasks_.size());
  if (kernel_rows_from_support(static_cast<std::size_t>(end - begin))) {
    std::vector<float> k(n);
    for (Eigen::Index r = begin; r < end; ++r) {
      hik_kernel_row(support_, X.row(r).data(), k.data());
      decisions_from_kernel(k.data(), decision.data());
      scores_from_decisions(decision.data(), out + (r - begin) * num_classes_);
    }
    return;
  }
  const HikPostings& index = postings();
  std::vector<float> k(n * HikPostings::kBlock);
  for (Eigen::Index b0 = begin; b0 < end; b0 += HikPostings::kBlock) {
    const Eigen::Index b1 = std::min(end, b0 + HikPostings::kBlock);
    index.kernel_block(X, b0, b1, k.data());
    for (Eigen::Index r = b0; r < b1; ++r) {
      decisions_from_kernel(k.data() + static_cast<std::size_t>(r - b0) * n, decision.data());
      scores_from_decisions(decision.data(), out + (r - begin) * num_classes_);
    }
  }
}

std::size_t HikSvm::prediction_memory_bytes() const noexcept {
  if (!tables_) return 0;
  return tables_->postings.memory_bytes() + tables_->exact.memory_bytes() + tables_->table.memory_bytes();
}

}  // namespace centrist::classifiers
