// Shared convention of the side-by-side comparison programs (benchmarks/README.md):
// every program prints a Markdown table to stdout and, given `--json FILE`,
// writes its rows as a JSON array
//
//   [{"stage": "...", "ours_s": 1.2e-4, "peer": "...", "peer_s": 3.4e-4, "ratio": 0.35,
//     "isa": "avx2", "cpu": "AMD EPYC"}, ...]
//
// (ratio = ours_s / peer_s: below 1 means ours is faster; isa: the
// instruction-set level our code ran at, core/isa.hpp, set with
// CENTRIST_ISA; cpu: /proc/cpuinfo's model name). benchmarks/run_all.sh
// collects the files of every program into benchmarks/results/latest.md and a
// chart (bench_report).
//
//   ComparisonArgs args = parse_comparison_args(argc, argv);   // strips --json FILE
//   print_machine(std::cout);                                  // CPU model and level
//   std::vector<ComparisonRow> rows;
//   rows.push_back({"k-means 10k x 256, k=200", ours, "cv::kmeans", theirs});
//   print_markdown(std::cout, rows);
//   if (args.json) write_json(*args.json, rows);
//
// Timing helper: min_seconds(f, reps) runs f reps times and keeps the fastest
// run (the machine is shared and noisy: the minimum is the most repeatable
// figure; measure ours and the peer alternately, in the same run).
#pragma once

#include <chrono>
#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

namespace centrist::bench {

struct ComparisonRow {
  std::string stage;   ///< what is measured, with its size (e.g. "dense CENTRIST, 293x220")
  double ours_s = 0;   ///< seconds taken by our implementation
  std::string peer;    ///< the peer implementation (e.g. "cv::kmeans", "LIBSVM 3.25")
  double peer_s = 0;   ///< seconds taken by the peer on the same input
  std::string isa = {};  ///< instruction-set level ours ran at (write_json fills it in when empty)
  std::string cpu = {};  ///< CPU model (likewise)
  /// ours_s / peer_s (below 1: ours is faster); 0 when peer_s is not positive.
  double ratio() const noexcept { return peer_s > 0 ? ours_s / peer_s : 0.0; }
};

/// "CPU: <model>; instruction set: <level> (...)", what every program prints first.
std::string machine_description();

/// Prints machine_description() as a Markdown line (and a blank line).
void print_machine(std::ostream& out);

struct ComparisonArgs {
  std::optional<std::filesystem::path> json;  ///< --json FILE
  std::vector<std::string> rest;              ///< every other argument, in order (argv[0] excluded)
};

/// Extracts `--json FILE` (or `--json=FILE`) from the command line.
/// @throws std::invalid_argument when --json has no file name.
ComparisonArgs parse_comparison_args(int argc, const char* const* argv);

/// Markdown table | stage | ours | peer | peer time | ours/peer |, times in
/// adaptive units (ns, us, ms, s).
void print_markdown(std::ostream& out, const std::vector<ComparisonRow>& rows);

/// Writes the rows as a JSON array (the format above), atomically; rows
/// without isa / cpu get this process's.
/// @throws std::runtime_error when the file cannot be written.
void write_json(const std::filesystem::path& file, const std::vector<ComparisonRow>& rows);

/// Reads a file written by write_json (extra fields are ignored).
/// @throws std::runtime_error naming the file when it is missing or malformed.
std::vector<ComparisonRow> read_json(const std::filesystem::path& file);

/// A duration in the unit that keeps 3 significant digits readable: "12.3 us".
std::string format_seconds(double seconds);

/// The 15-scene folder (CENTRIST_SCENE15 env var, else the CMake default
/// CENTRIST_BENCH_SCENE15_DIR), or nullopt when it is absent.
std::optional<std::filesystem::path> scene15_dir();

/// scene15_dir(), or, when it is absent, a line saying `program` measured
/// nothing and an empty --json file (so that run_all.sh merges no rows).
std::optional<std::filesystem::path> scene15_or_skip(const char* program, const ComparisonArgs& args);

/// `n` image files of the dataset under `root`, taken round-robin over the
/// classes (class folders and files in byte order), so that a few images
/// already cover every class. Deterministic.
std::vector<std::filesystem::path> scene15_sample(const std::filesystem::path& root, std::size_t n);


/// Seconds of the fastest of `reps` runs of f().
template <class F>
double min_seconds(F&& f, int reps) {
  double best = 1e300;
  for (int i = 0; i < reps; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    const std::chrono::duration<double> dt = std::chrono::steady_clock::now() - t0;
    if (dt.count() < best) best = dt.count();
  }
  return best;
}

}  // namespace centrist::bench
