// Choosing among candidate settings without the test images (`centrist
// experiment --select SETTING=V1,V2,...`): every candidate runs on every
// split, and on each split the candidate with the best cross-validated
// accuracy on that split's training images (ExperimentParams::
// selection_folds, selection_cv.hpp) is chosen. The test accuracy of the
// chosen candidate, split by split, is the accuracy of the selection
// procedure; the candidates' own test accuracies are reported beside it,
// with paired differences against the first candidate, but never choose.
//
//   std::vector<ExperimentConfig> c = selection_candidates(base, {parse_selection_axis("patch-norm=sqrt,l1")});
//   ExperimentResult r = run_experiment(data, c, {.selection_folds = 5});
//   for (const SelectionSummary& s : summarize_selection(r)) ... s.chosen, s.selected_mean
//
// Ties in cross-validated accuracy go to the earlier candidate (list the
// incumbent first).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "classifiers/paired_comparison.hpp"
#include "classifiers/pipeline/experiment.hpp"

namespace centrist::pipeline {

/// One setting and the values to choose among.
struct SelectionAxis {
  std::string setting;              ///< e.g. "patch-norm"
  std::vector<std::string> values;  ///< e.g. {"sqrt", "l1"}
};

/// The settings a candidate can vary (the names of the experiment's flags):
/// patch-norm, patch-scale, min-variance, words, kmeans-tolerance, bow-norm,
/// level-weights, mirror (on|off), svm-probability (on|off), gamma
/// (per-dimension|fixed: TrainParams::rbf_gamma_per_dimension), C, and for
/// the 1-NN classifier nn-metric (euclidean|manhattan|hik) and nn-scaling (none|unit-range).
const std::vector<std::string>& selection_settings();

/// "SETTING=V1,V2,..." with at least two values, each valid for the setting.
/// @throws std::invalid_argument naming the problem.
SelectionAxis parse_selection_axis(std::string_view text);

/// Sets one setting of `params` (see selection_settings). Settings of the
/// other encoder (bag-of-words settings on PACT) change nothing; C applies
/// to any classifier with a C.
/// @throws std::invalid_argument for an unknown setting or a bad value.
void apply_setting(TrainParams& params, const std::string& setting, const std::string& value);

/// One configuration per combination of the axes' values (the first axis
/// varies slowest), named "NAME[setting=value ...]", with candidate_of and
/// candidate set. @throws std::invalid_argument as apply_setting.
std::vector<ExperimentConfig> selection_candidates(const ExperimentConfig& base, const std::vector<SelectionAxis>& axes);

struct CandidateSummary {
  std::string candidate;   ///< its settings
  double cv_mean = 0.0;    ///< mean over splits of the cross-validated accuracy
  double test_mean = 0.0, test_std = 0.0;
  int chosen = 0;          ///< splits on which it was chosen
  classifiers::PairedComparison cv_vs_first, test_vs_first;  ///< per-split differences against candidate 0
};

struct SelectionSummary {
  std::string base;                        ///< the configuration the candidates vary
  std::vector<CandidateSummary> candidates;
  std::vector<std::size_t> chosen;         ///< per split: index into candidates
  std::vector<double> selected_test;       ///< per split: the chosen candidate's test accuracy
  double selected_mean = 0.0, selected_std = 0.0;
  classifiers::PairedComparison selected_vs_first;  ///< test, against candidate 0
};

/// The choices of an experiment run with selection_folds over selection
/// candidates, one summary per base configuration in order of appearance.
/// @throws std::invalid_argument when a candidate lacks selection_accuracy.
std::vector<SelectionSummary> summarize_selection(const ExperimentResult& result);

}  // namespace centrist::pipeline
