// report.json and report.md of `centrist experiment`: per configuration and
// protocol the mean and std over splits, the published rate (only on
// 15-scene: the paper's numbers are for that dataset), with both protocols
// the paired per-split differences (default minus paper protocol) and the
// verdicts against the published rate, and with --select the choice per
// split (classifiers/pipeline/selection.hpp).
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "classifiers/pipeline/experiment.hpp"

namespace centrist::tools {

struct ReportContext {
  std::filesystem::path data;             ///< the dataset folder as given
  std::vector<std::string> class_names;   ///< of the dataset
  std::size_t images = 0;
  double total_seconds = 0.0;
  int threads = 0;
  std::string best;                       ///< the configuration whose confusion matrix is written
};

/// One configuration's runs under each protocol (null when it did not run under it).
struct ProtocolPair {
  std::string name;
  const pipeline::ConfigResult* paper = nullptr;
  const pipeline::ConfigResult* standard = nullptr;
};
/// The configurations of `r` grouped by name, in order of first appearance.
std::vector<ProtocolPair> protocol_pairs(const pipeline::ExperimentResult& r);

/// The published rate applies: the dataset is 15-scene and the configuration has one.
bool shows_published(const ReportContext& ctx, const pipeline::ExperimentConfig& config);

nlohmann::json experiment_report_json(const pipeline::ExperimentResult& r, const ReportContext& ctx);
std::string experiment_report_markdown(const pipeline::ExperimentResult& r, const ReportContext& ctx);

/// "83.10": 100 * v with two decimals.
std::string percent(double v);

}  // namespace centrist::tools
