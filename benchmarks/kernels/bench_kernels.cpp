// Google Benchmark micro-benchmarks of kernels/: HIK on one pair of dense
// rows, one query against a batch (dense and sparse-aware), Gram matrices
// (dense and sparse-aware), and the weighted HIK sums of SVM prediction:
// naive over n vectors against the fast exact evaluator (sorted values +
// prefix sums) and the lookup table. Items processed and BigO fits back the
// costs stated in the headers: pair O(d), row O(n d), Gram O(n^2),
// naive sum O(n), fast sums independent of n (O(log n) at most).
//
//   bench_kernels [--benchmark_filter=Fast]
//
// Data: synthetic bag-of-words pyramids with the real shape
// (tests/support/synthetic_data.hpp: 200 words x 31 blocks = 6200 dimensions,
// integer counts, ~640 non-zeros), generated once. One thread (TBB limited
// to 1) so that the fits measure the algorithms, not the scheduling.
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include "benchmarks/tools/gbench_main.hpp"
#include "core/random.hpp"
#include "kernels/fast_hik.hpp"
#include "kernels/hik_table.hpp"
#include "kernels/kernel_functions.hpp"
#include "kernels/kernel_matrix.hpp"
#include "kernels/sparse_kernels.hpp"
#include "support/synthetic_data.hpp"

namespace {

using namespace centrist;
using kernels::RowMatrixXd;
using kernels::RowMatrixXf;

const RowMatrixXf& bow() {
  static const RowMatrixXf X = [] {
    testing::SyntheticBowParams p;
    p.per_class = 140;  // 2100 vectors
    return testing::synthetic_bow(p).X;
  }();
  return X;
}

RowMatrixXd coefficients(Eigen::Index n, Eigen::Index m) {
  core::Rng rng(11);
  RowMatrixXd A(n, m);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < m; ++j) A(i, j) = rng.uniform() * 2.0 - 1.0;
  return A;
}

void BM_HikPair(benchmark::State& state) {
  const auto d = static_cast<std::size_t>(state.range(0));
  std::vector<float> a(d), b(d);
  core::Rng rng(1);
  for (std::size_t i = 0; i < d; ++i) {
    a[i] = static_cast<float>(rng.uniform());
    b[i] = static_cast<float>(rng.uniform());
  }
  for (auto _ : state) benchmark::DoNotOptimize(kernels::hik(a.data(), b.data(), d));
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(d));
  state.SetComplexityN(state.range(0));
}
BENCHMARK(BM_HikPair)->RangeMultiplier(4)->Range(64, 16384)->Complexity(benchmark::oN);

void BM_HikRowDense(benchmark::State& state) {
  tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
  const RowMatrixXf X = bow().topRows(state.range(0));
  std::vector<float> out(static_cast<std::size_t>(X.rows()));
  const RowMatrixXf q = bow().bottomRows(1);
  for (auto _ : state) {
    kernels::kernel_row({kernels::KernelKind::hik}, q.data(), X, out.data());
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
  state.SetComplexityN(state.range(0));
}
BENCHMARK(BM_HikRowDense)->RangeMultiplier(2)->Range(64, 2048)->Complexity(benchmark::oN);

void BM_HikRowSparse(benchmark::State& state) {
  const kernels::SparseRows S = kernels::SparseRows::from_dense(bow().topRows(state.range(0)));
  const kernels::SparseKernelIndex index(kernels::KernelKind::hik, S);
  const kernels::SparseRows q = kernels::SparseRows::from_dense(bow().bottomRows(1));
  std::vector<float> out(S.rows());
  for (auto _ : state) {
    index.row(q.row_indices(0), q.row_values(0), q.row_nnz(0), out.data());
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
  state.SetComplexityN(state.range(0));
}
BENCHMARK(BM_HikRowSparse)->RangeMultiplier(2)->Range(64, 2048)->Complexity(benchmark::oN);

void BM_HikGramSparse(benchmark::State& state) {
  tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
  const kernels::SparseRows S = kernels::SparseRows::from_dense(bow().topRows(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(kernels::sparse_gram_matrix(kernels::KernelKind::hik, S).data());
  state.SetItemsProcessed(state.iterations() * state.range(0) * state.range(0));
  state.SetComplexityN(state.range(0));
}
BENCHMARK(BM_HikGramSparse)->RangeMultiplier(2)->Range(128, 2048)->Complexity(benchmark::oNSquared)->Unit(benchmark::kMillisecond);

void BM_HikGramDense(benchmark::State& state) {
  tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
  const RowMatrixXf X = bow().topRows(state.range(0));
  for (auto _ : state) {
    benchmark::DoNotOptimize(kernels::gram_matrix({kernels::KernelKind::hik}, X, kernels::GramMethod::dense).data());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0) * state.range(0));
  state.SetComplexityN(state.range(0));
}
BENCHMARK(BM_HikGramDense)->RangeMultiplier(2)->Range(128, 1024)->Complexity(benchmark::oNSquared)->Unit(benchmark::kMillisecond);

// Weighted sums of M = 15 outputs (15 one-vs-rest SVMs) over n vectors.
constexpr Eigen::Index kOutputs = 15;

void BM_HikSumNaive(benchmark::State& state) {
  const RowMatrixXf X = bow().topRows(state.range(0));
  const RowMatrixXd A = coefficients(X.rows(), kOutputs);
  const RowMatrixXf q = bow().bottomRows(1);
  std::vector<double> out(kOutputs);
  for (auto _ : state) {
    std::fill(out.begin(), out.end(), 0.0);
    for (Eigen::Index j = 0; j < X.rows(); ++j) {
      const double k = kernels::hik(X.row(j).data(), q.data(), static_cast<std::size_t>(X.cols()));
      for (Eigen::Index m = 0; m < kOutputs; ++m) out[static_cast<std::size_t>(m)] += A(j, m) * k;
    }
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations());
  state.SetComplexityN(state.range(0));
}
BENCHMARK(BM_HikSumNaive)->RangeMultiplier(2)->Range(64, 2048)->Complexity(benchmark::oN)->Unit(benchmark::kMicrosecond);

void BM_HikSumFastExact(benchmark::State& state) {
  const RowMatrixXf X = bow().topRows(state.range(0));
  const kernels::HikSumEvaluator eval(kernels::SparseRows::from_dense(X), coefficients(X.rows(), kOutputs));
  const RowMatrixXf Q = bow().bottomRows(50);
  std::vector<double> out(kOutputs);
  Eigen::Index i = 0;
  for (auto _ : state) {
    eval.evaluate(Q.row(i).data(), out.data());
    benchmark::DoNotOptimize(out.data());
    i = (i + 1) % Q.rows();
  }
  state.SetItemsProcessed(state.iterations());
  state.SetComplexityN(state.range(0));
  state.counters["table_MB"] = static_cast<double>(eval.memory_bytes()) / 1e6;
}
BENCHMARK(BM_HikSumFastExact)->RangeMultiplier(2)->Range(64, 2048)->Complexity(benchmark::oLogN)->Unit(benchmark::kMicrosecond);

void BM_HikSumTable(benchmark::State& state) {
  const RowMatrixXf X = bow().topRows(state.range(0));
  const kernels::HikSumEvaluator eval(kernels::SparseRows::from_dense(X), coefficients(X.rows(), kOutputs));
  const kernels::HikSumTable table(eval, 32);
  const RowMatrixXf Q = bow().bottomRows(50);
  std::vector<double> out(kOutputs);
  Eigen::Index i = 0;
  for (auto _ : state) {
    table.evaluate(Q.row(i).data(), out.data());
    benchmark::DoNotOptimize(out.data());
    i = (i + 1) % Q.rows();
  }
  state.SetItemsProcessed(state.iterations());
  state.SetComplexityN(state.range(0));
  state.counters["table_MB"] = static_cast<double>(table.memory_bytes()) / 1e6;
}
BENCHMARK(BM_HikSumTable)->RangeMultiplier(2)->Range(64, 2048)->Complexity(benchmark::o1)->Unit(benchmark::kMicrosecond);

}  // namespace

int main(int argc, char** argv) { return centrist::bench::gbench_main(argc, argv); }
