// The pipeline flags that `centrist train` and `centrist experiment` share
// (encoder, codebook, pyramid, classifier), parsed into pipeline::TrainParams, so that a
// flag means the same in both.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "classifiers/pipeline/train_params.hpp"
#include "tools/cli_common.hpp"

namespace centrist::tools {

struct PipelineOptions {
  std::string encoder = "bow";
  int words = 200;
  double kmeans_tolerance = -1;  // < 0: the library default
  std::string kernel = "hik";
  double sample = 0.25;
  int patch = 16;
  int step = 8;
  std::string patch_norm;   // empty: the library default
  int patch_scale = 0;      // 0: the library default
  double min_variance = -1; // < 0: the library default
  int levels = 2;
  std::string bow_norm;
  std::string level_weights;
  std::string assign = "exact";
  bool sobel = false;
  bool mirror = true;       // --mirror / --no-mirror (pipeline::TrainParams::mirror_training)
  int components = 40;
  std::string classifier;   // empty: the encoder's default
  std::string C;            // empty: the classifier's default; a number; or "auto" (cross-validation)
  int cv_folds = 5;         // folds of --C auto
  double gamma = 0;         // 0: the default (RBF only)
  std::string svm_probability;  // empty: the classifier's default; "on" or "off"
  std::string image_size = "auto";  // --image-size: auto, native or a side in pixels
  std::uint64_t seed = 0;
  std::vector<double> augment_scales;  // --augment-scales (train only: add_augment_scales_option)
};


/// Adds the pipeline flags to `command`, bound to `options`.
void add_pipeline_options(CLI::App& command, PipelineOptions& options);

/// `--augment-scales` (multi-scale training; `train` only: the experiment's
/// loading has no copies), bound to options.augment_scales.
void add_augment_scales_option(CLI::App& command, PipelineOptions& options);

/// pipeline::TrainParams from the flags. @throws std::invalid_argument for bad values.
pipeline::TrainParams to_train_params(const PipelineOptions& options);

/// Adds `--svm-probability on|off` (LIBSVM's -b 1 on the kernel SVM), bound
/// to `value` (left empty when not given). add_pipeline_options adds it.
void add_svm_probability_option(CLI::App& command, std::string& value);
/// Applies a `--svm-probability` value to `params`: "on" / "off" set
/// KernelSvmParams::probability when the classifier (the given one or the
/// encoder's default) is a kernel SVM; empty changes nothing. With
/// `require_kernel_svm`, "on" for another classifier throws; without, such
/// configurations are left alone (experiment: the flag reaches the RBF ones).
/// @throws std::invalid_argument for another value, or as described.
void apply_svm_probability(pipeline::TrainParams& params, const std::string& value, bool require_kernel_svm);

/// Adds `--protocol paper|default` (pipeline/protocol.hpp), bound to `value`;
/// `both` is offered too when `with_both` (experiment: both side by side).
void add_protocol_option(CLI::App& command, std::string& value, bool with_both);
/// A usage error (CLI::ValidationError, exit 2) when `protocol` is not
/// "default" and `command` was given a flag whose setting the paper's
/// protocol fixes (--mirror, --image-size, --patch-norm, --C, ...).
void check_protocol_flags(const CLI::App& command, const std::string& protocol);

/// Validator of a `--C` value: a number in [1e-9, 1e9] or `auto`.
CLI::Validator c_value_validator();
/// The value of a valid `--C` text: nullopt for `auto`.
/// @throws std::invalid_argument for anything else.
std::optional<double> parse_c_value(const std::string& text);

/// The cross-validation table as printable lines ("C  gamma  accuracy", the
/// chosen row marked).
std::vector<std::string> cv_table_lines(const classifiers::CvResult& cv);

}  // namespace centrist::tools
