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

namespace centrist::pipeline {

struct ExperimentParams {
  int splits = 5;                      ///< SPEC 5: 5 random splits
  std::size_t train_per_class = 100;   ///< SPEC 5: 100 training images per class
  std::uint64_t seed = 0;
  void validate() const;
};

struct SplitResult {
  std::uint64_t seed = 0;
  double mean_per_class_accuracy = 0.0;  ///< in [0, 1]
  double overall_accuracy = 0.0;
  classifiers::ConfusionMatrix confusion{1};
  std::map<std::string, double> stage_seconds;
  /// The cross-validation table when the configuration chose C automatically
  /// (TrainParams::auto_C; folds seeded from this split's seed).
  std::optional<classifiers::CvResult> cv;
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
};

/// Runs every configuration on every split. Cancelled from `progress` propagates.
/// @throws std::invalid_argument when the dataset cannot be split as asked
///         or indoor/outdoor is asked on a dataset without the 15-scene classes.
ExperimentResult run_experiment(const LoadedImages& images, const std::vector<ExperimentConfig>& configs,
                                const ExperimentParams& params, Progress& progress = no_progress());

}  // namespace centrist::pipeline
