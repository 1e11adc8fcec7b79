// The configurations of the paper's 15-scene table (Wu & Rehg, Table 2;
// SPEC 6), each a name, a description, the training parameters and the
// published rate, for `centrist experiment --configs`.
//
//   std::vector<ExperimentConfig> configs = standard_configs("bow,pact-sobel");
#pragma once

#include <string>
#include <vector>

#include "classifiers/pipeline/protocol.hpp"
#include "classifiers/pipeline/train_params.hpp"

namespace centrist::pipeline {

/// One row of the results table.
struct ExperimentConfig {
  std::string name;         ///< short id, e.g. "bow-hik"
  std::string description;  ///< what it is, e.g. "BoW, HIK codebook K=200, HIK SVM"
  TrainParams params;
  /// Indoor/outdoor (SPEC 5): 15-scene without `industrial`, 5 indoor vs 9
  /// outdoor classes on the same splits. The SVM is trained on the 14 scene
  /// classes and each prediction is scored by its scene's group (better than
  /// a two-class SVM in every trial: docs/pact-accuracy.md).
  bool indoor_outdoor = false;
  double paper_rate = 0.0;  ///< published mean per-class accuracy on 15-scene (%), 0 if none
  double paper_std = 0.0;   ///< its published std over splits (%), 0 if none given
  /// The protocol `params` were set to (apply_protocol); the report pairs a
  /// configuration's paper and default runs by name.
  Protocol protocol = Protocol::standard;
  /// A candidate of `experiment --select` (selection_candidates): the name
  /// of the configuration it is a variant of, and its settings
  /// ("patch-norm=l1"); both empty otherwise.
  std::string candidate_of, candidate;
};

/// The configurations of the paper's 15-scene table: `which` is "bow",
/// "pact", "all", or a comma-separated list of names (bow-euclidean,
/// bow-hik, pact-rbf, pact-linear, pact-1nn, pact-l0, pact-sobel,
/// indoor-outdoor; and, by name only, bow-euclidean-linear and
/// bow-hik-linear: the same with the hik-linear classifier).
/// @throws std::invalid_argument for an unknown name.
std::vector<ExperimentConfig> standard_configs(const std::string& which);

/// `configs` with every configuration set to `protocol` (apply_protocol).
std::vector<ExperimentConfig> with_protocol(std::vector<ExperimentConfig> configs, Protocol protocol);

/// True when `class_names` are exactly the 15 classes of 15-scene (in any
/// order): the published rates (paper_rate) apply to that dataset only.
bool is_scene15(const std::vector<std::string>& class_names);

/// Indoor (0) / outdoor (1) label of a 15-scene class name, -1 for
/// `industrial` and unknown names.
int indoor_outdoor_label(const std::string& class_name);

}  // namespace centrist::pipeline
