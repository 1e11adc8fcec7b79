// `centrist bench`: each stage of the pipeline measured on the user's own
// images and machine (tools/bench_stages.hpp), reported as a table, JSON
// (bench.json) and a stacked bar chart (bench.png).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <tbb/info.h>

#include "core/atomic_file.hpp"
#include "core/clock.hpp"
#include "core/dataset.hpp"
#include "core/errors.hpp"
#include "tools/bench_chart.hpp"
#include "tools/bench_report.hpp"
#include "classifiers/pipeline/stage_bench.hpp"
#include "tools/cli_common.hpp"
#include "tools/commands.hpp"
#include "tools/terminal_progress.hpp"

namespace centrist::tools {
using namespace centrist::pipeline;
namespace fs = std::filesystem;
namespace {

std::string default_threads() {
  const int n = tbb::info::default_concurrency();
  return n > 1 ? "1," + std::to_string(n) : "1";
}

std::string all_stages() {
  std::string list;
  for (const BenchStage s : all_bench_stages()) list += (list.empty() ? "" : ",") + to_string(s);
  return list;
}

// Defaults come from BenchParams (set once there).
struct BenchOptions {
  std::string data;
  std::string stages = all_stages();
  std::string threads = default_threads();
  int repeat = BenchParams{}.repeat;
  int warmup = BenchParams{}.warmup;
  std::size_t images = BenchParams{}.images;
  int words = BenchParams{}.words;
  std::string kernel = BenchParams{}.hik_codebook ? "hik" : "euclidean";
  double sample = BenchParams{}.sample;
  std::uint64_t seed = BenchParams{}.seed;
  std::string format = "table";
  std::string out;
  std::string model;
  bool quiet = false;
};

// Options checked before any work; a mistake is a usage error (exit 2).
BenchParams to_params(const BenchOptions& o) {
  try {
    BenchParams p;
    p.stages = parse_bench_stages(o.stages);
    p.threads = parse_thread_counts(o.threads);
    p.repeat = o.repeat;
    p.warmup = o.warmup;
    p.images = o.images;
    p.words = o.words;
    if (o.kernel != "hik" && o.kernel != "euclidean")
      throw std::invalid_argument("--kernel must be hik or euclidean, got '" + o.kernel + "'");
    p.hik_codebook = o.kernel == "hik";
    p.sample = o.sample;
    p.seed = o.seed;
    p.model = o.model;
    if (o.format != "table" && o.format != "json")
      throw std::invalid_argument("--format must be table or json, got '" + o.format + "'");
    p.validate();
    return p;
  } catch (const std::invalid_argument& e) {
    throw CLI::ValidationError(e.what(), 2);
  }
}

// The command with every setting spelled out, so that a report says how to
// reproduce it.
std::string command_line(const BenchOptions& o, const BenchParams& p, const fs::path& root) {
  std::ostringstream s;
  s << "centrist bench --data " << root.string() << " --stages ";
  for (std::size_t i = 0; i < p.stages.size(); ++i) s << (i ? "," : "") << to_string(p.stages[i]);
  s << " --threads ";
  for (std::size_t i = 0; i < p.threads.size(); ++i) s << (i ? "," : "") << p.threads[i];
  s << " --repeat " << p.repeat << " --warmup " << p.warmup << " --images " << p.images << " --words " << p.words
    << " --kernel " << o.kernel << " --sample " << p.sample << " --seed " << p.seed;
  if (!o.model.empty()) s << " --model " << o.model;
  if (!o.out.empty()) s << " --out " << o.out;
  return s.str();
}

void load_average(double out[3]) {
  if (getloadavg(out, 3) != 3) out[0] = out[1] = out[2] = 0.0;
}

void run_bench_command(const BenchOptions& o) {
  const BenchParams params = to_params(o);
  const auto start = std::chrono::steady_clock::now();
  BenchContext context;
  context.hardware_threads = tbb::info::default_concurrency();
  load_average(context.load_before);
  TerminalProgress progress(o.quiet);

  const fs::path root = resolve_data_dir(o.data);
  const core::Dataset data = core::scan_dataset(root);
  if (!o.out.empty()) {
    // Fail before the long work when the output folder cannot be made.
    std::error_code ec;
    fs::create_directories(o.out, ec);
    if (ec) throw InputError(o.out, "cannot create output folder (" + ec.message() + ")");
  }
  const BenchSample sample = load_bench_sample(data, params, progress);
  for (const std::string& s : sample.skipped) progress.note("skipped " + s);
  const BenchResult result = run_bench(sample, params, progress);

  load_average(context.load_after);
  context.command = command_line(o, params, root);
  context.total_seconds = core::seconds_since(start);
  const nlohmann::json json = bench_json(result, sample, params, context);
  if (o.format == "json") {
    std::printf("%s\n", json.dump(2).c_str());
  } else {
    std::printf("\n%s", bench_table(result, sample, params, context).c_str());
  }
  if (!o.out.empty()) {
    const fs::path out(o.out);
    std::vector<unsigned char> png;
    const std::string title = "centrist bench: " + std::to_string(sample.files.size()) + " images of " +
                              root.filename().string() + ", median of " + std::to_string(params.repeat) +
                              (params.repeat == 1 ? " run" : " runs");
    if (!cv::imencode(".png", draw_bench_chart(result, params, title), png))
      throw std::runtime_error("bench: PNG encoding of the chart failed");
    core::write_file_atomically(out / "bench.json", json.dump(2) + "\n");
    core::write_file_atomically(out / "bench.png",
                                std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
    const std::string wrote = "wrote " + (out / "bench.json").string() + " and " + (out / "bench.png").string();
    if (o.format == "json") progress.note(wrote);
    else std::printf("%s\n", wrote.c_str());
  }
}

}  // namespace

void add_bench_command(CLI::App& app) {
  auto o = std::make_shared<BenchOptions>();
  CLI::App* cmd = app.add_subcommand(
      "bench", "measure each pipeline stage on your images: throughput, latency, peak memory, thread scaling");
  // A later option overrides an earlier one (handy to adjust a saved command).
  cmd->option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  add_data_option(*cmd, o->data);
  cmd->add_option("--stages", o->stages,
                  "comma-separated stages: decode, describe, codebook, encode, train, predict, pact, deploy")
      ->capture_default_str();
  cmd->add_option("--threads", o->threads, "comma-separated TBB thread counts to compare")->capture_default_str();
  cmd->add_option("--repeat", o->repeat, "measured runs per stage and thread count")->capture_default_str();
  cmd->add_option("--warmup", o->warmup, "unrecorded runs per stage and thread count before them")->capture_default_str();
  cmd->add_option("--images", o->images, "images in the sample, round-robin over the classes (0: all)")
      ->capture_default_str();
  cmd->add_option("--words,-k", o->words, "codebook size")->capture_default_str();
  cmd->add_option("--kernel", o->kernel, "codebook k-means kernel: hik or euclidean")->capture_default_str();
  cmd->add_option("--sample", o->sample, "fraction of the training images' patches clustered")->capture_default_str();
  cmd->add_option("--seed", o->seed, "seed of the patch sample and k-means")->capture_default_str();
  cmd->add_option("--format", o->format, "terminal output: table or json")->capture_default_str();
  cmd->add_option("--out,-o", o->out, "folder for bench.json and bench.png (none: nothing written)");
  cmd->add_option("--model,-m", o->model,
                  "deploy: the model file to load and predict with (default: a bag-of-words model of the sample)");
  cmd->add_flag("--quiet,-q", o->quiet, "no progress output");
  cmd->callback([o] { run_bench_command(*o); });
}

}  // namespace centrist::tools
