// bench_kmeans_compare [--patches N] [--k K] [--iterations T] [--lloyd-iterations L] [--json FILE]
//
// k-means on N dense CENTRIST patches of 15-scene (default 200,000 x 256,
// K = 200, the default sqrt/128 preprocessing, as codebook training sees them) from the
// same k-means++ seeds, T iterations each (default 20): ours (codebook::kmeans,
// exact integer Lloyd with group bounds) on 1 and 2 threads, cv::kmeans
// (KMEANS_USE_INITIAL_LABELS: the labels of the seeds), VLFeat vl_kmeans
// Elkan and Lloyd (L iterations, default 3: it is slow), all peers on one
// thread. Prints a Markdown table of seconds per iteration, the objective
// (mean squared distance per patch, every method's final centres evaluated
// the same way) and the ratios; --json writes the comparison rows.
//
// cv::kmeans starts from the labels of the seeds, i.e. one half-step ahead
// of the others; its objective after T iterations is therefore compared with
// ours after T iterations as well (a slight advantage to OpenCV).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include <time.h>

#include <opencv2/core.hpp>
#include <tbb/global_control.h>

#include "bench_data.hpp"
#include "benchmarks/tools/comparison.hpp"
#include "codebook/codebook.hpp"
#include "codebook/kmeans.hpp"
#include "core/clock.hpp"

#ifdef CENTRIST_HAVE_VLFEAT
extern "C" {
#include <vl/generic.h>
#include <vl/kmeans.h>
}
#endif

using namespace centrist;
using codebook::kPatchDims;

namespace {

using core::seconds_since;

// CPU time of the process (all threads): on a shared machine the fairer
// measure of single-threaded work than the wall clock.
double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

struct Timer {
  std::chrono::steady_clock::time_point wall = std::chrono::steady_clock::now();
  double cpu = cpu_seconds();
};

// The objective of float centres, the same way for every method: each patch
// to its nearest centre (exact search on the centres rounded to 1/256, the
// objective itself with the float centres, in double).
double evaluate(const codebook::PatchSet& data, const std::vector<float>& centres, int k) {
  std::vector<std::int32_t> q(centres.size());
  for (std::size_t i = 0; i < q.size(); ++i) q[i] = static_cast<std::int32_t>(std::lround(std::max(0.0f, centres[i]) * 256.0f));
  const codebook::Codebook cb = codebook::Codebook::euclidean(codebook::PatchParams{}, q, k, 8);
  std::vector<int> words;
  cb.assign(data, words);
  double sum = 0;
  std::vector<std::uint16_t> x(kPatchDims);
  for (std::size_t i = 0; i < data.size(); ++i) {
    data.dense_row(i, x.data());
    const float* c = centres.data() + static_cast<std::size_t>(words[i]) * kPatchDims;
    for (int d = 0; d < kPatchDims; ++d) {
      const double diff = x[static_cast<std::size_t>(d)] - static_cast<double>(c[d]);
      sum += diff * diff;
    }
  }
  return sum / static_cast<double>(data.size());
}

struct Run {
  std::string name;
  int threads = 1;
  int iterations = 0;
  double seconds = 0;  // wall
  double cpu = 0;      // CPU, all threads
  double objective = 0;
  double per_iteration() const { return seconds / iterations; }
  double cpu_per_iteration() const { return cpu / iterations; }
  void stop(const Timer& t) {
    seconds = seconds_since(t.wall);
    cpu = cpu_seconds() - t.cpu;
  }
};

Run run_ours(const codebook::PatchSet& data, int k, int iterations, const std::vector<std::size_t>& seeds, int threads,
             bool accelerated) {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
  codebook::KMeansParams p;
  p.k = k;
  p.max_iterations = iterations;
  p.tolerance = 0.0;
  p.accelerated = accelerated;
  const Timer t0;
  const codebook::KMeansResult r = codebook::kmeans(data, p, codebook::PatchParams{}, no_progress(), seeds);
  Run run;
  run.stop(t0);
  run.name = accelerated ? "ours (codebook::kmeans)" : "ours, plain Lloyd (no bounds)";
  run.threads = threads;
  run.iterations = r.iterations();
  run.objective = evaluate(data, r.codebook.centres(), k);
  return run;
}

struct Options {
  std::size_t patches = 200000;
  int k = 200, iterations = 20, lloyd_iterations = 3;
};

// Returns false (after a message) on an unknown option.
bool parse_options(const std::vector<std::string>& rest, Options& o) {
  for (std::size_t i = 0; i + 1 < rest.size(); i += 2) {
    const std::string& a = rest[i];
    const long v = std::atol(rest[i + 1].c_str());
    if (a == "--patches") o.patches = static_cast<std::size_t>(v);
    else if (a == "--k") o.k = static_cast<int>(v);
    else if (a == "--iterations") o.iterations = static_cast<int>(v);
    else if (a == "--lloyd-iterations") o.lloyd_iterations = static_cast<int>(v);
    else {
      std::fprintf(stderr, "bench_kmeans_compare: unknown option %s\n", a.c_str());
      return false;
    }
  }
  return true;
}

// cv::kmeans on one thread from the seeds' labels.
Run run_opencv(const codebook::PatchSet& data, std::vector<float>& dense, const std::vector<float>& init, int k,
               int iterations) {
  cv::setNumThreads(1);
  std::vector<std::int32_t> q(init.size());
  for (std::size_t i = 0; i < q.size(); ++i) q[i] = static_cast<std::int32_t>(init[i]);
  std::vector<int> labels;
  codebook::Codebook::euclidean(codebook::PatchParams{}, q, k, 0).assign(data, labels);
  cv::Mat samples(static_cast<int>(data.size()), kPatchDims, CV_32F, dense.data());
  cv::Mat best_labels(static_cast<int>(data.size()), 1, CV_32S, labels.data());
  cv::Mat centres;
  const Timer t0;
  cv::kmeans(samples, k, best_labels, cv::TermCriteria(cv::TermCriteria::COUNT, iterations, 0.0), 1,
             cv::KMEANS_USE_INITIAL_LABELS, centres);
  Run run{"cv::kmeans (OpenCV " CV_VERSION ")", 1, iterations, 0, 0, 0};
  run.stop(t0);
  run.objective = evaluate(data, std::vector<float>(centres.begin<float>(), centres.end<float>()), k);
  cv::setNumThreads(-1);
  return run;
}

#ifdef CENTRIST_HAVE_VLFEAT
// vl_kmeans (Elkan or Lloyd) on one thread from the seeds.
Run run_vlfeat(const codebook::PatchSet& data, const std::vector<float>& dense, const std::vector<float>& init, int k,
               VlKMeansAlgorithm algorithm, const char* name, int iterations) {
  vl_set_num_threads(1);
  VlKMeans* km = vl_kmeans_new(VL_TYPE_FLOAT, VlDistanceL2);
  vl_kmeans_set_algorithm(km, algorithm);
  vl_kmeans_set_max_num_iterations(km, static_cast<vl_size>(iterations));
  vl_kmeans_set_min_energy_variation(km, 0.0);
  vl_kmeans_set_centers(km, init.data(), kPatchDims, static_cast<vl_size>(k));
  const Timer t0;
  vl_kmeans_refine_centers(km, dense.data(), data.size());
  Run run{name, 1, iterations, 0, 0, 0};
  run.stop(t0);
  const auto* c = static_cast<const float*>(vl_kmeans_get_centers(km));
  run.objective = evaluate(data, std::vector<float>(c, c + init.size()), k);
  vl_kmeans_delete(km);
  return run;
}
#endif

void print_runs(const std::vector<Run>& runs, int iterations) {
  const Run& ours = runs[0];
  std::printf("| implementation | threads | iterations | CPU s / iteration | wall s / iteration | objective | objective vs ours | CPU time / ours |\n");
  std::printf("|---|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const Run& r : runs) {
    std::printf("| %s | %d | %d | %.4f | %.4f | %.4f | %+.3f%% | %.2fx |\n", r.name.c_str(), r.threads, r.iterations,
                r.cpu_per_iteration(), r.per_iteration(), r.objective, 100.0 * (r.objective / ours.objective - 1.0),
                r.cpu_per_iteration() / ours.cpu_per_iteration());
  }
  std::printf("\nObjectives after %d iterations from the same seeds (Lloyd rows: after their own iteration count).\n"
              "Single-threaded rows compare CPU time (the machine may be shared); the 2-thread row, wall time.\n",
              iterations);
}

// Rows: ours against each peer (runs[3..]), 2 threads against 1, bounds against plain Lloyd.
std::vector<bench::ComparisonRow> comparison_rows(const std::vector<Run>& runs, std::size_t n, int k) {
  std::vector<bench::ComparisonRow> rows;
  const Run& ours = runs[0];
  const std::string size = std::to_string(n) + " x 256, K=" + std::to_string(k);
  for (std::size_t i = 3; i < runs.size(); ++i)
    rows.push_back({"k-means iteration (CPU), " + size + ", 1 thread", ours.cpu_per_iteration(), runs[i].name,
                    runs[i].cpu_per_iteration()});
  rows.push_back({"k-means iteration (wall), " + size + ", 2 threads", runs[1].per_iteration(), "ours, 1 thread",
                  ours.per_iteration()});
  rows.push_back({"k-means iteration (CPU), " + size + ", group bounds", ours.cpu_per_iteration(), "ours, plain Lloyd",
                  runs[2].cpu_per_iteration()});
  return rows;
}

}  // namespace

int main(int argc, char** argv) {
  const bench::ComparisonArgs args = bench::parse_comparison_args(argc, argv);
  Options o;
  if (!parse_options(args.rest, o)) return 2;
  bench::print_machine(std::cout);
  const codebook::PatchSet data = bench::scene15_patches(o.patches);
  if (data.size() < static_cast<std::size_t>(o.k)) {
    std::printf("bench_kmeans_compare: 15-scene not found (set CENTRIST_SCENE15); skipping\n");
    if (args.json) bench::write_json(*args.json, {});
    return 0;
  }
  const std::size_t n = data.size();
  const int k = o.k;
  std::printf("## k-means: %zu x 256 dense CENTRIST patches of 15-scene (sqrt/128), K = %d, %d iterations\n\n", n, k,
              o.iterations);
  const std::vector<std::size_t> seeds = codebook::kmeanspp_seeds(data, k, codebook::CodebookKernel::euclidean, 1);

  // Dense float copies for the peers.
  std::vector<float> dense(n * kPatchDims, 0.0f);
  for (std::size_t i = 0; i < n; ++i)
    for (int t = 0; t < data.nnz(i); ++t) dense[i * kPatchDims + data.bins(i)[t]] = data.values(i)[t];
  std::vector<float> init(static_cast<std::size_t>(k) * kPatchDims);
  for (int j = 0; j < k; ++j)
    std::copy_n(dense.data() + seeds[static_cast<std::size_t>(j)] * kPatchDims, kPatchDims,
                init.data() + static_cast<std::size_t>(j) * kPatchDims);

  std::vector<Run> runs;
  runs.push_back(run_ours(data, k, o.iterations, seeds, 1, true));
  runs.push_back(run_ours(data, k, o.iterations, seeds, 2, true));
  runs.push_back(run_ours(data, k, std::min(o.iterations, 3), seeds, 1, false));
  runs.push_back(run_opencv(data, dense, init, k, o.iterations));
#ifdef CENTRIST_HAVE_VLFEAT
  runs.push_back(run_vlfeat(data, dense, init, k, VlKMeansElkan, "vl_kmeans Elkan (VLFeat)", o.iterations));
  runs.push_back(run_vlfeat(data, dense, init, k, VlKMeansLloyd, "vl_kmeans Lloyd (VLFeat)", o.lloyd_iterations));
#else
  std::printf("(VLFeat not found: vl_kmeans rows skipped)\n\n");
#endif
  print_runs(runs, o.iterations);
  const std::vector<bench::ComparisonRow> rows = comparison_rows(runs, n, k);
  std::printf("\n");
  bench::print_markdown(std::cout, rows);
  if (args.json) bench::write_json(*args.json, rows);
  return 0;
}
