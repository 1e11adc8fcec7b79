// The pipeline flags that `centrist train` and `centrist experiment` share
// (encoder, codebook, pyramid, classifier), parsed into TrainParams, so that a
// flag means the same in both.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "classifiers/pipeline.hpp"

namespace centrist::tools {

struct PipelineOptions {
  std::string encoder = "bow";
  int words = 200;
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
  int components = 40;
  std::string classifier;   // empty: the encoder's default
  double C = 0;             // 0: the classifier's default
  double gamma = 0;         // 0: the default (RBF only)
  std::uint64_t seed = 0;
};

/// Adds the pipeline flags to `command`, bound to `options`.
void add_pipeline_options(CLI::App& command, PipelineOptions& options);

/// TrainParams from the flags. @throws std::invalid_argument for bad values.
TrainParams to_train_params(const PipelineOptions& options);

}  // namespace centrist::tools
