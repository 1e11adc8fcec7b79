// `centrist experiment`: the paper's 15-scene protocol (SPEC 5) for every
// configuration of its table, with report.json, report.md and the confusion
// matrix of the best configuration (PNG + CSV).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "classifiers/pipeline/experiment.hpp"
#include "classifiers/pipeline/memory_plan.hpp"
#include "classifiers/pipeline/selection.hpp"
#include "core/atomic_file.hpp"
#include "core/clock.hpp"
#include "core/dataset.hpp"
#include "core/random.hpp"
#include "tools/cli_common.hpp"
#include "tools/commands.hpp"
#include "tools/draw_confusion.hpp"
#include "tools/experiment_report.hpp"
#include "tools/pipeline_options.hpp"
#include "tools/terminal_progress.hpp"

namespace centrist::tools {
using namespace centrist::pipeline;
namespace fs = std::filesystem;
namespace {

struct ExperimentOptions {
  std::string data;
  std::string out = "experiment";
  std::string configs = "all";
  int splits = 5;
  std::size_t train_per_class = 100;
  std::uint64_t seed = 0;
  // Overrides of the bag-of-words defaults (for tuning studies).
  int words = 0;
  double sample = 0;
  std::string patch_norm, bow_norm, level_weights;
  int patch_scale = 0;
  double min_variance = -1;
  double bow_C = 0;
  std::string C;  // every SVM's C: a number or auto (cross-validation)
  int cv_folds = 5;
  std::string svm_probability;  // --svm-probability on|off: the kernel SVM configurations
  double kmeans_tolerance = -1;  // < 0: the library default
  bool mirror = true;            // --no-mirror: train on the originals only
  std::string image_size = "auto";
  std::string memory_limit;         // empty: core::default_memory_limit()
  std::string protocol = "default";  // paper, default or both
  std::vector<std::string> select;   // --select SETTING=V1,V2,...
  CommonOptions common;
};

// Stops before any image is decoded when the largest configuration's
// estimated peak (memory_plan.hpp) exceeds the limit; first split's resolution.
void check_experiment_memory(const std::vector<ExperimentConfig>& configs, const ExperimentParams& params,
                             const core::Dataset& data) {
  const core::Split split = core::random_split(data, params.train_per_class, core::derive_seed(params.seed, 0));
  const core::WorkingResolution resolution = training_resolution(configs.front().params, data, split.train);
  LoadOptions load = experiment_load_options(configs, resolution);
  fit_load_options(load, params.memory_limit_bytes);
  MemoryPlan largest;
  for (const auto& c : configs) {
    const std::size_t n = split.train.size();
    const std::size_t copies = c.params.mirror_training ? 2 * n : n;  // select_rows copies of the training rows
    MemoryPlan plan = training_memory_plan(c.params, load, n, data.images.size(), resolution.side,
                                           data.images.size() + copies);
    if (plan.total() > largest.total()) largest = std::move(plan);
  }
  largest.require_within(params.memory_limit_bytes, "experiment",
                         "use fewer training images per class (--train-per-class) or, for the n x n Gram matrix, "
                         "the hik-linear configurations (--configs bow-hik-linear)");
}

// Appends the configurations of `more` (same splits) to `into`.
void merge_results(ExperimentResult& into, ExperimentResult&& more) {
  if (into.configs.empty()) {
    into = std::move(more);
    return;
  }
  for (auto& c : more.configs) into.configs.push_back(std::move(c));
  for (const auto& [stage, sec] : more.stage_seconds) into.stage_seconds[stage] += sec;
  for (auto& f : more.failures)
    if (std::find(into.failures.begin(), into.failures.end(), f) == into.failures.end()) into.failures.push_back(std::move(f));
}

void apply_overrides(const ExperimentOptions& o, std::vector<ExperimentConfig>& configs) {
  for (auto& c : configs) apply_svm_probability(c.params, o.svm_probability, false);
  for (auto& c : configs) c.params.mirror_training = o.mirror;
  for (auto& c : configs) c.params.resolution = core::ResolutionChoice::parse(o.image_size);
  for (auto& c : configs) {
    if (c.params.encoder != EncoderKind::bow) continue;
    auto& p = c.params;
    if (o.words > 0) p.codebook.kmeans.k = o.words;
    if (o.kmeans_tolerance >= 0) p.codebook.kmeans.tolerance = o.kmeans_tolerance;
    if (o.sample > 0) p.codebook.sample.fraction = o.sample;
    if (!o.patch_norm.empty()) p.codebook.sample.patch.normalization = codebook::patch_normalization_from_string(o.patch_norm);
    if (o.patch_scale > 0) p.codebook.sample.patch.scale = o.patch_scale;
    if (o.min_variance >= 0) p.codebook.sample.patch.min_variance = static_cast<float>(o.min_variance);
    if (!o.bow_norm.empty()) p.bow.normalization = codebook::bow_normalization_from_string(o.bow_norm);
    if (!o.level_weights.empty()) p.bow.weighting = codebook::level_weighting_from_string(o.level_weights);
    if (o.bow_C > 0) {
      auto cp = p.classifier_params();
      if (auto* hik = std::get_if<classifiers::HikSvmParams>(&cp)) hik->C = o.bow_C;
      p.classifier = cp;
    }
  }
  if (o.C.empty()) return;
  const std::optional<double> value = parse_c_value(o.C);
  for (auto& c : configs) {
    auto& p = c.params;
    classifiers::ClassifierParams cp = p.classifier_params();
    if (classifiers::kind_of(cp) == classifiers::ClassifierKind::nearest_neighbor) continue;  // no C
    if (value) {
      std::visit(
          [&](auto& q) {
            if constexpr (requires { q.C; }) q.C = *value;
          },
          cp);
      p.classifier = cp;
    } else {
      p.auto_C = true;
      p.cv.folds = o.cv_folds;
    }
  }
}

// Returns 3 when unusable images were skipped (named on stderr), else 0.
int write_experiment(const ExperimentOptions& o, const ExperimentResult& result, const fs::path& root,
                     const core::Dataset& data, double total);

int run_experiment_command(ExperimentOptions o, core::Collective& world) {
  ThreadLimit threads(o.common.threads);
  TerminalProgress progress(o.common.quiet || world.rank() != 0);
  const auto start = std::chrono::steady_clock::now();
  std::vector<ExperimentConfig> configs = standard_configs(o.configs);
  apply_overrides(o, configs);
  ExperimentParams params;
  params.splits = o.splits;
  params.train_per_class = o.train_per_class;
  params.seed = o.seed;
  params.memory_limit_bytes = memory_limit_from(o.memory_limit);
  std::vector<SelectionAxis> axes;
  for (const auto& text : o.select) axes.push_back(parse_selection_axis(text));
  if (!axes.empty()) params.selection_folds = o.cv_folds;
  params.validate();
  for (auto& c : configs) c.params.memory_limit_bytes = params.memory_limit_bytes;

  fs::path root;
  core::Dataset data;
  core::run_stage(world, [&] {
    root = resolve_data_dir(o.data);
    data = core::scan_dataset(root);
    if (data.class_names.size() < 2) {
      throw InputError(root, "only one class folder ('" + data.class_names[0] + "'): a classifier needs at least two");
    }
    // Fail before the long work when the output folder cannot be made.
    std::error_code ec;
    if (world.rank() == 0) fs::create_directories(o.out, ec);
    if (ec) throw InputError(o.out, "cannot create output folder (" + ec.message() + ")");
  });

  // Each protocol runs as its own experiment (they load the images at
  // different resolutions); the splits are the same, so results pair up.
  std::vector<Protocol> protocols;
  if (o.protocol != "default") protocols.push_back(Protocol::paper);
  if (o.protocol != "paper") protocols.push_back(Protocol::standard);
  std::vector<std::vector<ExperimentConfig>> runs;  // one per protocol
  for (Protocol protocol : protocols) {
    std::vector<ExperimentConfig>& run = runs.emplace_back();
    for (const ExperimentConfig& c : with_protocol(configs, protocol)) {
      if (axes.empty()) {
        run.push_back(c);
      } else {
        for (auto& candidate : selection_candidates(c, axes)) run.push_back(std::move(candidate));
      }
    }
  }
  // Every protocol's plan is checked before any image is decoded.
  core::run_stage(world, [&] {
    for (const auto& run : runs) check_experiment_memory(run, params, data);
  });
  ExperimentResult result;
  for (std::size_t p = 0; p < protocols.size(); ++p) {
    progress.note("protocol " + to_string(protocols[p]));
    merge_results(result, run_experiment(data, runs[p], params, progress, world));
  }
  if (world.rank() != 0) return 0;  // rank 0 reports for the job
  const double total = core::seconds_since(start);
  return write_experiment(o, result, root, data, total);
}

// The summary table and the report files (rank 0).
int write_experiment(const ExperimentOptions& o, const ExperimentResult& result, const fs::path& root,
                     const core::Dataset& data, double total) {
  // Skipped images are warnings: printed even with --quiet, and exit code 3.
  for (const auto& f : result.failures) std::fprintf(stderr, "centrist: skipped %s\n", f.c_str());

  ReportContext ctx{root, data.class_names, data.images.size(), total, o.common.threads, {}};
  std::printf("\n%-16s %-8s %-58s %8s %6s %8s %10s\n", "configuration", "protocol", "description", "mean %", "std",
              "overall", "published");
  for (const auto& c : result.configs) {
    std::printf("%-16s %-8s %-58s %8s %6s %8s %10s\n", c.config.name.c_str(), to_string(c.config.protocol).c_str(),
                c.config.description.c_str(), percent(c.mean()).c_str(), percent(c.stddev()).c_str(),
                percent(c.mean_overall()).c_str(),
                shows_published(ctx, c.config) ? percent(c.config.paper_rate / 100.0).c_str() : "-");
  }
  std::printf("time:");
  for (const auto& [stage, sec] : result.stage_seconds) std::printf(" %s %.1fs", stage.c_str(), sec);
  std::printf(", total %.1fs (%d splits)\n", total, o.splits);

  // The best configuration of the scene classes gets the confusion matrix.
  const ConfigResult* best = nullptr;
  for (const auto& c : result.configs)
    if (!c.config.indoor_outdoor && (!best || c.mean() > best->mean())) best = &c;
  if (!best) best = &result.configs.front();
  ctx.best = best->config.name + " (" + to_string(best->config.protocol) + " protocol)";
  const fs::path out(o.out);
  core::write_file_atomically(out / "report.json", experiment_report_json(result, ctx).dump(2) + "\n");
  core::write_file_atomically(out / "report.md", experiment_report_markdown(result, ctx));
  const classifiers::ConfusionMatrix cm = best->total_confusion();
  cv::Mat1d counts(cm.num_classes(), cm.num_classes());
  for (int r = 0; r < cm.num_classes(); ++r)
    for (int c = 0; c < cm.num_classes(); ++c) counts(r, c) = static_cast<double>(cm.count(r, c));
  std::vector<unsigned char> png;
  cv::imencode(".png", draw_confusion_matrix(counts, best->class_names,
                                             best->config.name + ": mean per-class accuracy " + percent(best->mean()) +
                                                 "% over " + std::to_string(o.splits) + " splits"),
               png);
  core::write_file_atomically(out / "confusion.png", std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
  core::write_file_atomically(out / "confusion.csv", confusion_matrix_csv(counts, best->class_names));
  std::printf("wrote %s/{report.json,report.md,confusion.png,confusion.csv}\n", o.out.c_str());
  return result.failures.empty() ? 0 : 3;
}

}  // namespace

void add_experiment_command(CLI::App& app, core::Collective& world) {
  auto o = std::make_shared<ExperimentOptions>();
  CLI::App* cmd = app.add_subcommand("experiment", "run the paper's evaluation protocol (random splits) and report accuracies");
  add_data_option(*cmd, o->data);
  cmd->add_option("--out,-o", o->out, "folder for report.json, report.md, confusion.png/csv")->capture_default_str();
  cmd->add_option("--encoder,--configs", o->configs,
                  "bow, pact, all, or a comma-separated list of bow-euclidean, bow-hik, pact-rbf, pact-linear, "
                  "pact-1nn, pact-l0, pact-sobel, indoor-outdoor; by name only: bow-euclidean-linear, bow-hik-linear "
                  "(the hik-linear classifier)")
      ->capture_default_str();
  cmd->add_option("--splits", o->splits, "random splits")->check(CLI::Range(1, 100))->capture_default_str();
  cmd->add_option("--train-per-class", o->train_per_class, "training images per class")->check(CLI::Range(1, 100000))->capture_default_str();
  cmd->add_option("--seed", o->seed, "seed of the splits and of everything random")->capture_default_str();
  cmd->add_option("--words,-k", o->words, "override: codebook size (bow)")->check(CLI::Range(2, 100000));
  cmd->add_option("--sample", o->sample, "override: fraction of training patches clustered (bow)")->check(CLI::Range(1e-6, 1.0));
  cmd->add_option("--patch-norm", o->patch_norm, "override: none, l1 or sqrt (bow)")->check(CLI::IsMember({"none", "l1", "sqrt"}));
  cmd->add_option("--patch-scale", o->patch_scale, "override: patch histogram total (bow)")->check(CLI::Range(1, 4096));
  cmd->add_option("--min-variance", o->min_variance, "override: low-variance patch threshold (bow)")->check(CLI::Range(0.0, 1e9));
  cmd->add_option("--bow-norm", o->bow_norm, "override: none, block, level or global")->check(CLI::IsMember({"none", "block", "level", "global"}));
  cmd->add_option("--level-weights", o->level_weights, "override: uniform, spm, power2 or libhik")->check(CLI::IsMember({"uniform", "spm", "power2", "libhik"}));
  cmd->add_option("--bow-C", o->bow_C, "override: C of the HIK SVM")->check(CLI::Range(1e-9, 1e9));
  cmd->add_option("--C,--c", o->C,
                  "override: C of every configuration's SVM, a number or auto (cross-validation on each split's "
                  "training set; RBF: also gamma)")
      ->check(c_value_validator());
  cmd->add_option("--cv-folds", o->cv_folds, "folds of the cross-validation of --C auto")->check(CLI::Range(2, 100))->capture_default_str();
  add_svm_probability_option(*cmd, o->svm_probability);
  cmd->add_option("--kmeans-tolerance", o->kmeans_tolerance,
                  "override: stop k-means when the objective decreases by less than this fraction (bow)")
      ->check(CLI::Range(0.0, 1.0));
  add_image_size_option(*cmd, o->image_size);
  add_mirror_flags(*cmd, o->mirror);
  add_memory_limit_option(*cmd, o->memory_limit);
  add_protocol_option(*cmd, o->protocol, true);
  cmd->add_option("--select", o->select,
                  "SETTING=V1,V2,...: run every configuration once per value (repeat for a grid) and choose per "
                  "split by --cv-folds cross-validation on that split's training images, never the test images; "
                  "settings: patch-norm, patch-scale, min-variance, words, kmeans-tolerance, bow-norm, "
                  "level-weights, mirror, svm-probability, gamma, C, nn-metric, nn-scaling")
      ->take_all();
  add_common_options(*cmd, o->common);
  set_command_run(*cmd, [o, cmd, &world] {
    check_protocol_flags(*cmd, o->protocol);
    return run_experiment_command(*o, world);
  });
}

}  // namespace centrist::tools
