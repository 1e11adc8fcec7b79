// `centrist train`: the whole pipeline on a dataset (descriptors, codebook or
// PCA, encoding, classifier) into one model file.
#include <chrono>
#include <cstdio>

#include "classifiers/metrics.hpp"
#include "classifiers/pipeline/bow_features.hpp"
#include "classifiers/pipeline/memory_plan.hpp"
#include "classifiers/pipeline/pact_features.hpp"
#include "classifiers/pipeline/protocol.hpp"
#include "classifiers/pipeline/train_model.hpp"
#include "core/clock.hpp"
#include "core/dataset.hpp"
#include "tools/cli_common.hpp"
#include "tools/commands.hpp"
#include "tools/pipeline_options.hpp"
#include "tools/terminal_progress.hpp"

namespace centrist::tools {
using namespace centrist::pipeline;
namespace {

struct TrainOptions {
  std::string data;
  std::string out;
  std::size_t train_per_class = 0;
  std::string archive = "binary";
  std::string memory_limit;  // empty: core::default_memory_limit()
  PipelineOptions pipeline;
  std::string protocol = "default";
  CommonOptions common;
};

// Returns 3 when unusable images were skipped (named on stderr), else 0.
int run_train(const TrainOptions& o) {
  ThreadLimit threads(o.common.threads);
  TerminalProgress progress(o.common.quiet);
  TrainParams params = to_train_params(o.pipeline);
  const std::uint64_t limit = memory_limit_from(o.memory_limit);
  params.memory_limit_bytes = limit;
  apply_protocol(protocol_from_string(o.protocol), params);
  const core::ArchiveFormat archive = core::archive_format_from_string(o.archive);
  const auto start = std::chrono::steady_clock::now();
  // Fail before the long work when the model cannot be written there.
  const std::filesystem::path out_dir = std::filesystem::absolute(o.out).parent_path();
  if (std::error_code ec; !std::filesystem::is_directory(out_dir, ec)) {
    throw InputError(o.out, "output folder '" + out_dir.string() + "' does not exist");
  }
  const auto root = resolve_data_dir(o.data);
  const core::Dataset data = core::scan_dataset(root);
  if (data.class_names.size() < 2) {
    throw InputError(root, "only one class folder ('" + data.class_names[0] + "'): a classifier needs at least two");
  }
  std::vector<std::size_t> train, held_out;
  if (o.train_per_class > 0) {
    const core::Split split = core::random_split(data, o.train_per_class, params.seed);
    train = split.train;
    held_out = split.test;
  } else {
    for (std::size_t i = 0; i < data.images.size(); ++i) train.push_back(i);
  }
  const core::WorkingResolution resolution = training_resolution(params, data, train);
  LoadOptions load = load_options_for(params, resolution);
  if (!held_out.empty()) load.view_images = train;  // held-out images are only predicted
  fit_load_options(load, limit);
  training_memory_plan(params, load, train.size(), train.size() + held_out.size(), resolution.side)
      .require_within(limit, "train", "train on fewer images (--train-per-class) or, for the n x n Gram matrix, "
                                      "use --classifier hik-linear or --classifier auto");
  const LoadedImages images = load_images(data, load, params.codebook.sample.dense, progress);
  // Skipped images are warnings: printed even with --quiet, and exit code 3.
  for (const auto& failure : images.failures) std::fprintf(stderr, "centrist: skipped %s\n", failure.c_str());

  ModelProvenance provenance;
  provenance.data_path = std::filesystem::absolute(root).string();
  provenance.train_per_class = o.train_per_class;
  classifiers::CvResult cv;
  const Model model = train_model(images, train, params, provenance, progress, &cv);
  model.save(o.out, archive);

  const double total = core::seconds_since(start);
  std::printf("trained %s model on %llu images of %d classes -> %s\n", to_string(model.encoder()).c_str(),
              static_cast<unsigned long long>(model.provenance().training_images), model.num_classes(), o.out.c_str());
  if (params.auto_C) {
    const classifiers::CvPoint& best = cv.best_point();
    std::printf("cross-validation (%d folds, mean per-class accuracy) chose C = %g", cv.folds, best.C);
    if (best.gamma > 0) std::printf(", gamma = %g", best.gamma);
    std::printf(" (%.2f%%):\n", 100.0 * best.mean_per_class_accuracy);
    for (const std::string& line : cv_table_lines(cv)) std::printf("%s\n", line.c_str());
  }
  std::printf("training mean per-class accuracy %.2f%%\n", 100.0 * model.provenance().training_accuracy);
  if (!held_out.empty()) {
    const std::vector<std::size_t> test = images.usable_only(held_out);
    RowMatrixXf X;
    if (model.encoder() == EncoderKind::bow) {
      X = bow_features(*model.bow(), images, test, progress);
    } else {
      X = pact_features(*model.pact(), images, test, progress);
    }
    std::vector<int> truth;
    for (std::size_t i : test) truth.push_back(images.data.images[i].label);
    const classifiers::ConfusionMatrix cm(truth, model.classifier().get().predict_all(X), model.num_classes());
    std::printf("held-out images (%zu): mean per-class accuracy %.2f%%, overall %.2f%%\n", test.size(),
                100.0 * cm.mean_per_class_accuracy(), 100.0 * cm.overall_accuracy());
  }
  std::printf("time:");
  for (const auto& [stage, seconds] : model.provenance().stage_seconds) std::printf(" %s %.2fs", stage.c_str(), seconds);
  std::printf(", total %.2fs\n", total);
  return images.failures.empty() ? 0 : 3;
}

}  // namespace

void add_train_command(CLI::App& app) {
  auto o = std::make_shared<TrainOptions>();
  CLI::App* cmd = app.add_subcommand("train", "train a model (encoder + classifier) on a dataset and save it");
  add_data_option(*cmd, o->data);
  cmd->add_option("--out,-o", o->out, "model file to write")->required();
  cmd->add_option("--train-per-class", o->train_per_class,
                  "train on this many random images per class and report accuracy on the rest (0: train on all)")
      ->capture_default_str();
  cmd->add_option("--archive", o->archive, "model archive: binary, text or xml (for inspection)")
      ->check(CLI::IsMember({"binary", "text", "xml"}))->capture_default_str();
  add_pipeline_options(*cmd, o->pipeline);
  add_augment_scales_option(*cmd, o->pipeline);
  add_memory_limit_option(*cmd, o->memory_limit);
  add_protocol_option(*cmd, o->protocol, false);
  add_common_options(*cmd, o->common);
  set_command_run(*cmd, [o, cmd] {
    check_protocol_flags(*cmd, o->protocol);
    return run_train(*o);
  });
}

}  // namespace centrist::tools
