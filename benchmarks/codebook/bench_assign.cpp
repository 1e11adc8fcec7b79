// bench_assign: nearest-codeword assignment of dense CENTRIST patches of
// 15-scene (the default preprocessing: sqrt, 128), Google Benchmark. Items = patches.
//
//   BM_Exact/<kernel>/K/threads      Codebook::assign of preprocessed patches, exact (sparse,
//                                    vectorised over codewords)
//   BM_ExactRaw/<kernel>/K/threads   Codebook::assign of raw DenseDescriptors (50 images), as
//                                    encoding calls it: preprocessing + variance test + exact
//   BM_Flann/<kernel>/K/threads      Codebook::assign with AssignMethod::flann; counter
//                                    "agreement" = share of patches given the exact word
//   BM_BruteForce/K                  dense float loop over K x 256 per patch (1 thread)
//   BM_EigenGemm/K                   ||c||^2 - 2 X C^T with an Eigen GEMM, then arg-min (1 thread)
//
// Codebooks: K = 200 trained by codebook::kmeans on 20,000 patches; larger K
// (1000, 4000, Euclidean) made of random patches (the speed of assignment
// does not depend on how the centres were found).
#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <vector>

#include <Eigen/Core>
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include "benchmarks/tools/gbench_main.hpp"
#include "bench_data.hpp"
#include "codebook/codebook.hpp"
#include "codebook/kmeans.hpp"
#include "benchmarks/tools/comparison.hpp"
#include "core/dense_grid.hpp"
#include "core/image.hpp"
#include "core/random.hpp"

using namespace centrist;
using codebook::kPatchDims;

namespace {

const codebook::PatchSet& patches() {
  static const codebook::PatchSet p = bench::scene15_patches(60000);
  return p;
}

const codebook::Codebook& get_codebook(codebook::CodebookKernel kernel, int k) {
  static std::map<std::pair<int, int>, std::unique_ptr<codebook::Codebook>> cache;
  auto& slot = cache[{static_cast<int>(kernel), k}];
  if (!slot) {
    const auto& p = patches();
    if (k == 200) {
      codebook::PatchSet train;
      for (std::size_t i = 0; i < std::min<std::size_t>(20000, p.size()); ++i) train.push_back(p.bins(i), p.values(i), p.nnz(i));
      codebook::KMeansParams kp;
      kp.k = k;
      kp.kernel = kernel;
      kp.max_iterations = 15;
      slot = std::make_unique<codebook::Codebook>(codebook::kmeans(train, kp, codebook::PatchParams{}).codebook);
    } else {
      // Centres on the grid k-means would use for these patches: the largest
      // F with max row sum x max value x 2^F < 2^24 (exact float sums).
      int frac_bits = 0;
      while (frac_bits < 16 && std::ldexp(static_cast<double>(p.max_row_sum()) * p.max_value(), frac_bits + 1) < 16777216.0)
        ++frac_bits;
      core::Rng rng(k);
      std::vector<std::int32_t> q(static_cast<std::size_t>(k) * kPatchDims, 0);
      std::vector<std::uint16_t> row(kPatchDims);
      for (int j = 0; j < k; ++j) {
        p.dense_row(rng.below(p.size()), row.data());
        for (int d = 0; d < kPatchDims; ++d) q[static_cast<std::size_t>(j) * kPatchDims + static_cast<std::size_t>(d)] = row[static_cast<std::size_t>(d)] << frac_bits;
      }
      slot = std::make_unique<codebook::Codebook>(codebook::Codebook::euclidean(codebook::PatchParams{}, q, k, frac_bits));
    }
  }
  return *slot;
}

codebook::PatchSet batch(std::size_t n) {
  const auto& p = patches();
  codebook::PatchSet out;
  for (std::size_t i = p.size() - std::min(n, p.size()); i < p.size(); ++i) out.push_back(p.bins(i), p.values(i), p.nnz(i));
  return out;
}

template <codebook::CodebookKernel Kernel>
void BM_Exact(benchmark::State& state) {
  if (patches().empty()) {
    state.SkipWithError("15-scene not found");
    return;
  }
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(state.range(1)));
  const auto& cb = get_codebook(Kernel, static_cast<int>(state.range(0)));
  const codebook::PatchSet data = batch(50000);
  std::vector<int> words;
  for (auto _ : state) {
    cb.assign(data, words);
    benchmark::DoNotOptimize(words.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * data.size()));
  state.counters["nnz"] = static_cast<double>(data.total_nnz()) / static_cast<double>(data.size());
}

template <codebook::CodebookKernel Kernel>
void BM_Flann(benchmark::State& state) {
  if (patches().empty()) {
    state.SkipWithError("15-scene not found");
    return;
  }
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(state.range(1)));
  const auto& cb = get_codebook(Kernel, static_cast<int>(state.range(0)));
  const codebook::PatchSet data = batch(50000);
  std::vector<int> exact, words;
  cb.assign(data, exact);
  codebook::AssignOptions o;
  o.method = codebook::AssignMethod::flann;
  o.checks = static_cast<int>(state.range(2));
  cb.assign(data, words, o);  // builds the index outside the timing
  for (auto _ : state) {
    cb.assign(data, words, o);
    benchmark::DoNotOptimize(words.data());
  }
  std::size_t same = 0;
  for (std::size_t i = 0; i < words.size(); ++i) same += words[i] == exact[i];
  state.counters["agreement"] = static_cast<double>(same) / static_cast<double>(words.size());
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * data.size()));
}

void BM_BruteForce(benchmark::State& state) {
  if (patches().empty()) {
    state.SkipWithError("15-scene not found");
    return;
  }
  const int k = static_cast<int>(state.range(0));
  const auto& cb = get_codebook(codebook::CodebookKernel::euclidean, k);
  const codebook::PatchSet data = batch(2000);
  std::vector<float> x(data.size() * kPatchDims, 0.0f);
  for (std::size_t i = 0; i < data.size(); ++i)
    for (int t = 0; t < data.nnz(i); ++t) x[i * kPatchDims + data.bins(i)[t]] = data.values(i)[t];
  const std::vector<float>& c = cb.centres();
  std::vector<int> words(data.size());
  for (auto _ : state) {
    for (std::size_t i = 0; i < data.size(); ++i) {
      float best = 1e30f;
      int arg = 0;
      for (int j = 0; j < k; ++j) {
        float d2 = 0;
        const float* cj = c.data() + static_cast<std::size_t>(j) * kPatchDims;
        for (int d = 0; d < kPatchDims; ++d) {
          const float diff = x[i * kPatchDims + static_cast<std::size_t>(d)] - cj[d];
          d2 += diff * diff;
        }
        if (d2 < best) {
          best = d2;
          arg = j;
        }
      }
      words[i] = arg;
    }
    benchmark::DoNotOptimize(words.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * data.size()));
}

void BM_EigenGemm(benchmark::State& state) {
  if (patches().empty()) {
    state.SkipWithError("15-scene not found");
    return;
  }
  const int k = static_cast<int>(state.range(0));
  const auto& cb = get_codebook(codebook::CodebookKernel::euclidean, k);
  const codebook::PatchSet data = batch(20000);
  using RowMajor = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  RowMajor x = RowMajor::Zero(static_cast<Eigen::Index>(data.size()), kPatchDims);
  for (std::size_t i = 0; i < data.size(); ++i)
    for (int t = 0; t < data.nnz(i); ++t) x(static_cast<Eigen::Index>(i), data.bins(i)[t]) = data.values(i)[t];
  const Eigen::Map<const RowMajor> c(cb.centres().data(), k, kPatchDims);
  const Eigen::VectorXf cc = c.rowwise().squaredNorm();
  std::vector<int> words(data.size());
  RowMajor scores;
  for (auto _ : state) {
    scores.noalias() = x * c.transpose();
    for (Eigen::Index i = 0; i < scores.rows(); ++i) {
      Eigen::Index arg = 0;
      (cc.transpose() - 2.0f * scores.row(i)).minCoeff(&arg);
      words[static_cast<std::size_t>(i)] = static_cast<int>(arg);
    }
    benchmark::DoNotOptimize(words.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * data.size()));
}

// Raw dense descriptors of 50 images: assignment as encoding does it
// (preprocessing and the variance test included).
const std::vector<core::DenseDescriptors>& raw_images() {
  static const std::vector<core::DenseDescriptors> images = [] {
    std::vector<core::DenseDescriptors> out;
    if (const auto root = bench::scene15_dir())
      for (const auto& f : bench::scene15_sample(*root, 50)) out.push_back(core::dense_centrist(core::load_gray(f)));
    return out;
  }();
  return images;
}

template <codebook::CodebookKernel Kernel>
void BM_ExactRaw(benchmark::State& state) {
  if (patches().empty() || raw_images().empty()) {
    state.SkipWithError("15-scene not found");
    return;
  }
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(state.range(1)));
  const auto& cb = get_codebook(Kernel, static_cast<int>(state.range(0)));
  std::size_t count = 0;
  for (const auto& d : raw_images()) count += d.count();
  std::vector<int> words;
  for (auto _ : state) {
    for (const auto& d : raw_images()) {
      cb.assign(d, words);
      benchmark::DoNotOptimize(words.data());
    }
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * count));
}

constexpr auto kEuclid = codebook::CodebookKernel::euclidean;
constexpr auto kHik = codebook::CodebookKernel::hik;

BENCHMARK(BM_Exact<kEuclid>)->Name("BM_Exact/euclidean")->ArgNames({"K", "threads"})
    ->Args({200, 1})->Args({200, 2})->Args({1000, 1})->Args({4000, 1})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Exact<kHik>)->Name("BM_Exact/hik")->ArgNames({"K", "threads"})
    ->Args({200, 1})->Args({200, 2})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ExactRaw<kEuclid>)->Name("BM_ExactRaw/euclidean")->ArgNames({"K", "threads"})
    ->Args({200, 1})->Args({200, 2})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ExactRaw<kHik>)->Name("BM_ExactRaw/hik")->ArgNames({"K", "threads"})
    ->Args({200, 1})->Args({200, 2})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Flann<kEuclid>)->Name("BM_Flann/euclidean")->ArgNames({"K", "threads", "checks"})
    ->Args({200, 1, 64})->Args({1000, 1, 64})->Args({4000, 1, 32})->Args({4000, 1, 64})->Args({4000, 1, 128})
    ->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Flann<kHik>)->Name("BM_Flann/hik")->ArgNames({"K", "threads", "checks"})
    ->Args({200, 1, 64})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_BruteForce)->ArgNames({"K"})->Arg(200)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_EigenGemm)->ArgNames({"K"})->Arg(200)->Arg(1000)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) { return centrist::bench::gbench_main(argc, argv); }
