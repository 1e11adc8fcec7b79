// The reports of `centrist bench`: statistics over repetitions and images,
// the terminal table and the JSON document (bench.json).
//
//   const BenchResult r = run_bench(sample, params, progress);
//   std::fputs(bench_table(r, sample, params).c_str(), stdout);
//   write(bench_json(r, sample, params, context).dump(2));
//
// Per stage and thread count: wall time of a run (min / median / max over
// the repetitions), throughput from the median run (images/s, and patches/s
// for describe, codebook and encode), latency per image (median and 95th
// percentile, nearest rank, over all images of all repetitions), peak
// resident memory, and the speed-up of the median run against the smallest
// thread count. Cost: sorting the latencies, O(R n log n).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "classifiers/pipeline/stage_bench.hpp"

namespace centrist::tools {

struct Spread {
  double min = 0.0;
  double median = 0.0;  ///< mean of the two middle values for an even count
  double max = 0.0;
};

/// @throws std::invalid_argument for no value.
Spread spread_of(std::vector<double> values);

/// Nearest-rank percentile: the smallest value with at least q of the
/// values at or below it (q in (0, 1]). @throws std::invalid_argument for
/// no value or q outside (0, 1].
double percentile(std::vector<double> values, double q);

/// Speed-up of `run` against the stage's run with the fewest threads
/// (ratio of median wall times).
double speedup(const pipeline::StageResult& stage, const pipeline::StageRun& run);

/// What the reports say about the run beyond the measurements.
struct BenchContext {
  std::string command;        ///< the command line, as typed
  double total_seconds = 0.0; ///< the whole command
  double load_before[3] = {0, 0, 0};  ///< load averages (1, 5, 15 min) at the start
  double load_after[3] = {0, 0, 0};   ///< ... and at the end
  int hardware_threads = 0;   ///< tbb::info::default_concurrency()
};

/// The aligned table printed on the terminal (one row per stage and thread
/// count, a header saying what was run and how memory was measured).
std::string bench_table(const pipeline::BenchResult& result, const pipeline::BenchSample& sample, const pipeline::BenchParams& params,
                        const BenchContext& context);

/// Every requested stage with every measurement (see docs in the file comment).
nlohmann::json bench_json(const pipeline::BenchResult& result, const pipeline::BenchSample& sample, const pipeline::BenchParams& params,
                          const BenchContext& context);

}  // namespace centrist::tools
