// The evaluation protocol of Wu & Rehg (SPEC 5): for each of several random
// splits (train_per_class training images per class, the rest for testing),
// train every configuration on the training images and test it on the rest;
// report per configuration the mean and standard deviation over splits of
// the mean per-class accuracy, and the overall accuracy.
//
//   LoadedImages images = load_images(data, {.descriptors = true, .gray = true}, dense, progress);
//   std::vector<ExperimentConfig> configs = standard_configs("all");
//   ExperimentResult r = run_experiment(images, configs, ExperimentParams{}, progress);
//
// Images are decoded and described once (LoadedImages) and shared by every
// split and configuration; inside a split, configurations with the same
// encoder settings share its features. Split s uses seed
// derive_seed(params.seed, s), so a split is the same whichever
// configurations run.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "classifiers/metrics.hpp"
#include "classifiers/pipeline/experiment_configs.hpp"
#include "classifiers/pipeline/loaded_images.hpp"
#include "core/collective.hpp"

namespace centrist::pipeline {

struct ExperimentParams {
  int splits = 5;                      ///< SPEC 5: 5 random splits
  std::size_t train_per_class = 100;   ///< SPEC 5: 100 training images per class
  std::uint64_t seed = 0;
  /// Sizes the descriptor stores and their batches (fit_load_options in
  /// classifiers/pipeline/memory_plan.hpp); 0: LoadOptions' defaults. The
  /// results do not depend on it.
  std::uint64_t memory_limit_bytes = 0;
  /// 0: none. k >= 2: also cross-validate each configuration's classifier,
  /// as set, with k folds of the split's training images
  /// (cross_validated_accuracy; folds from derive_seed(split seed, 4)) into
  /// SplitResult::selection_accuracy: the criterion of `experiment --select`.
  int selection_folds = 0;
  void validate() const;
};

struct SplitResult {
  std::uint64_t seed = 0;
  core::WorkingResolution resolution;  ///< the images of this split were described at it
  double mean_per_class_accuracy = 0.0;  ///< in [0, 1]
  double overall_accuracy = 0.0;
  classifiers::ConfusionMatrix confusion{1};
  std::map<std::string, double> stage_seconds;
  /// The cross-validation table when the configuration chose C automatically
  /// (TrainParams::auto_C; folds seeded from this split's seed).
  std::optional<classifiers::CvResult> cv;
  /// With ExperimentParams::selection_folds: the cross-validated mean
  /// per-class accuracy on the training images, in [0, 1].
  std::optional<double> selection_accuracy;
};

struct ConfigResult {
  ExperimentConfig config;
  std::vector<std::string> class_names;  ///< of its confusion matrices
  std::vector<SplitResult> splits;
  double mean() const;    ///< of the splits' mean per-class accuracy
  double stddev() const;  ///< sample standard deviation over splits (0 for one split)
  double mean_overall() const;
  classifiers::ConfusionMatrix total_confusion() const;  ///< summed over splits
};

struct ExperimentResult {
  ExperimentParams params;
  std::vector<std::uint64_t> split_seeds;
  std::vector<ConfigResult> configs;
  std::map<std::string, double> stage_seconds;  ///< summed over splits and configurations
  std::vector<std::string> failures;            ///< images that could not be used (file and problem)
};

/// Runs every configuration on every split of images already loaded (at
/// one working resolution). Cancelled from `progress` propagates.
/// @throws std::invalid_argument when the dataset cannot be split as asked
///         or indoor/outdoor is asked on a dataset without the 15-scene classes.
ExperimentResult run_experiment(const LoadedImages& images, const std::vector<ExperimentConfig>& configs,
                                const ExperimentParams& params, Progress& progress = no_progress());

/// The experiment on a dataset, as `centrist experiment` runs it: each
/// split's working resolution is chosen from its own training images
/// (TrainParams::resolution, which every configuration must share), and the
/// images are loaded and described once per distinct resolution (once on
/// 15-scene, whose splits all choose 256 px).
/// Over several ranks (`world`), every rank loads the images and runs its
/// share of the (split, encoder) units (experiment_exchange.hpp); the
/// results are exchanged, and every rank returns the one-process result
/// (timings aside).
/// @throws std::invalid_argument as above, or for configurations that
///         choose the resolution differently; InputError for a class without
///         a usable image; over several ranks, core::RankFailure naming the
///         first rank that failed.
ExperimentResult run_experiment(const core::Dataset& data, const std::vector<ExperimentConfig>& configs,
                                const ExperimentParams& params, Progress& progress = no_progress(),
                                core::Collective& world = core::single_process());

/// What every configuration needs, together (load_options_for of each), at `resolution`.
LoadOptions experiment_load_options(const std::vector<ExperimentConfig>& configs,
                                    const core::WorkingResolution& resolution);

}  // namespace centrist::pipeline
