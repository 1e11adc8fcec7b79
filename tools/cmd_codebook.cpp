// `centrist codebook`: trains a visual-word codebook (k-means, Euclidean or
// HIK) on dense CENTRIST patches sampled from a dataset's (training) images
// and writes it atomically in the versioned codebook format.
#include <chrono>
#include <cstdio>
#include <memory>

#include "codebook/train_codebook.hpp"
#include "core/clock.hpp"
#include "core/dataset.hpp"
#include "tools/cli_common.hpp"
#include "tools/commands.hpp"
#include "tools/terminal_progress.hpp"

namespace centrist::tools {
namespace {

struct CodebookOptions {
  std::string data;
  std::string out;
  std::string kernel = "euclidean";
  std::string normalization = codebook::to_string(codebook::PatchParams{}.normalization);
  std::string archive = "binary";
  std::size_t train_per_class = 0;
  codebook::CodebookTrainingParams params;
  std::string image_size = "auto";
  CommonOptions common;
};

int run_codebook(CodebookOptions& o, core::Collective& world) {
  ThreadLimit threads(o.common.threads);
  // Rank 0 speaks for the job.
  if (world.rank() != 0) o.common.quiet = true;
  TerminalProgress progress(o.common.quiet);
  auto& p = o.params;
  p.kmeans.kernel = codebook::codebook_kernel_from_string(o.kernel);
  p.sample.patch.normalization = codebook::patch_normalization_from_string(o.normalization);
  p.sample.seed = p.kmeans.seed;
  const core::ArchiveFormat archive = core::archive_format_from_string(o.archive);
  p.validate();

  std::filesystem::path root;
  core::Dataset data;
  core::run_stage(world, [&] {
    root = resolve_data_dir(o.data);
    data = core::scan_dataset(root);
  });
  std::vector<std::filesystem::path> files;
  if (o.train_per_class > 0) {
    // The experiment's training images: a random split with the same seed.
    const core::Split split = core::random_split(data, o.train_per_class, p.kmeans.seed);
    for (std::size_t i : split.train) files.push_back(data.images[i].path);
  } else {
    for (const auto& image : data.images) files.push_back(image.path);
  }
  if (!o.common.quiet)
    std::fprintf(stderr, "codebook: %zu images of %s, %d x %d patches every %d px, %.3g of them, K = %d, %s kernel\n",
                 files.size(), root.string().c_str(), p.sample.dense.patch_size, p.sample.dense.patch_size,
                 p.sample.dense.step, p.sample.fraction, p.kmeans.k, o.kernel.c_str());
  const auto start = std::chrono::steady_clock::now();
  std::vector<core::ImageFailure> failures;
  const codebook::KMeansResult r =
      codebook::train_codebook(files, p, core::ResolutionChoice::parse(o.image_size), progress, &failures, world);
  // Skipped images are warnings: printed even with --quiet, and exit code 3.
  if (world.rank() == 0)
    for (const auto& f : failures) std::fprintf(stderr, "centrist: skipped %s\n", f.message.c_str());
  const double seconds = core::seconds_since(start);
  core::run_stage(world, [&] {
    if (world.rank() == 0) r.codebook.save(o.out, archive);
  });
  if (!o.common.quiet)
    std::fprintf(stderr, "codebook: %zu patches, %d iterations%s, objective %.6g, %.2f s; wrote %s\n",
                 static_cast<std::size_t>(r.codebook.training_info().patches), r.iterations(),
                 r.converged ? "" : " (cap reached)", r.objective(), seconds, o.out.c_str());
  return failures.empty() ? 0 : 3;
}

}  // namespace

void add_codebook_command(CLI::App& app, core::Collective& world) {
  auto o = std::make_shared<CodebookOptions>();
  CLI::App* cmd = app.add_subcommand("codebook", "train a visual-word codebook (k-means on dense CENTRIST patches)");
  add_data_option(*cmd, o->data);
  cmd->add_option("--out", o->out, "codebook file to write (atomically)")->required();
  cmd->add_option("--words,-k", o->params.kmeans.k, "codebook size K (Wu & Rehg: 200)")->capture_default_str()->check(CLI::Range(1, 100000));
  cmd->add_option("--kernel", o->kernel, "k-means space: euclidean (the paper) or hik (histogram intersection, Wu et al. 2009)")
      ->capture_default_str()->check(CLI::IsMember({"euclidean", "hik"}));
  cmd->add_option("--sample", o->params.sample.fraction, "fraction of each image's patches clustered (paper: 1/4)")
      ->capture_default_str()->check(CLI::Range(1e-6, 1.0));
  cmd->add_option("--seed", o->params.kmeans.seed, "random seed (patch sample, split, k-means++)")->capture_default_str();
  cmd->add_option("--train-per-class", o->train_per_class,
                  "use only the training images of a random split with this many per class and --seed, as the "
                  "experiment does (0: all images)")->capture_default_str();
  cmd->add_option("--normalization", o->normalization,
                  "patch histograms: none (counts), l1 (integers summing to ~--scale, libHIK), sqrt (square-rooted)")
      ->capture_default_str()->check(CLI::IsMember({"none", "l1", "sqrt"}));
  cmd->add_option("--scale", o->params.sample.patch.scale, "l1: target sum; sqrt: target L2 norm (libHIK: 128)")
      ->capture_default_str()->check(CLI::Range(1, 4096));
  cmd->add_option("--min-variance", o->params.sample.patch.min_variance,
                  "leave out patches whose pixel variance is below this (libHIK: 5; 0 keeps all)")->capture_default_str()->check(CLI::Range(0.0, 1e9));
  cmd->add_option("--patch", o->params.sample.dense.patch_size, "patch side in pixels")->capture_default_str()->check(CLI::Range(2, 255));
  cmd->add_option("--step", o->params.sample.dense.step, "grid step in pixels")->capture_default_str()->check(CLI::Range(1, 1024));
  cmd->add_option("--max-iterations", o->params.kmeans.max_iterations, "k-means iteration cap")->capture_default_str()->check(CLI::Range(1, 100000));
  cmd->add_option("--tolerance", o->params.kmeans.tolerance, "stop when the objective decreases by less than this fraction")
      ->capture_default_str()->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--archive", o->archive, "file encoding: binary, text or xml (for inspection)")
      ->capture_default_str()->check(CLI::IsMember({"binary", "text", "xml"}));
  add_image_size_option(*cmd, o->image_size);
  add_common_options(*cmd, o->common);
  set_command_run(*cmd, [o, &world] { return run_codebook(*o, world); });
}

}  // namespace centrist::tools
