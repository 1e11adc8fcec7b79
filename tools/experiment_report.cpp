#include "tools/experiment_report.hpp"

#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <sstream>

#include "classifiers/paired_comparison.hpp"
#include "classifiers/pipeline/selection.hpp"
#include "kernels/kernel_functions.hpp"

namespace centrist::tools {
using namespace centrist::pipeline;
namespace {

std::vector<double> split_accuracies(const ConfigResult& c) {
  std::vector<double> v;
  for (const auto& s : c.splits) v.push_back(100.0 * s.mean_per_class_accuracy);
  return v;
}

nlohmann::json paired_json(const classifiers::PairedComparison& d) {
  return {{"pairs", d.n},           {"mean_difference", d.mean_difference}, {"stddev", d.stddev},
          {"t", std::isfinite(d.t) ? nlohmann::json(d.t) : nlohmann::json(d.t > 0 ? "inf" : "-inf")},
          {"t_p_value", d.t_p_value}, {"wins", d.wins}, {"losses", d.losses}, {"ties", d.ties},
          {"sign_p_value", d.sign_p_value}, {"significant_at_0.05", d.significant()}};
}

std::string fmt(const char* format, double a, double b = 0.0) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, a, b);
  return buf;
}

// "+1.54 +- 0.30 (t = 11.4, p = 0.0003; 5/5 splits)", or "within the noise (...)".
std::string paired_text(const classifiers::PairedComparison& d) {
  std::string s = fmt("%+.2f +- %.2f", d.mean_difference, d.stddev);
  s += std::isfinite(d.t) ? fmt(" (t = %.2f, p = %.3g", d.t, d.t_p_value) : std::string(" (t = inf, p = 0");
  s += "; " + std::to_string(d.wins) + "/" + std::to_string(d.n) + " splits up)";
  if (!d.significant()) s += ", within the noise";
  return s;
}

// The two verdicts against a published rate, each the test a reviewer would
// apply: the paper's protocol replicates it if it is at or within one std
// (ours) of it; ours improves on it if above it by more than the paired
// noise (the std of the per-split differences between the two protocols).
// Indoor/outdoor's published rate is the overall accuracy (paper IV-C).
double published_measure(const ConfigResult& c) { return c.config.indoor_outdoor ? c.mean_overall() : c.mean(); }

std::string paper_verdict(const ConfigResult& c) {
  const double gap = 100.0 * published_measure(c) - c.config.paper_rate;
  if (gap >= 0) return "above";
  if (-gap <= 100.0 * c.stddev()) return fmt("within 1 std (%.2f)", gap);
  return fmt("below by %.2f (> 1 std)", -gap);
}

std::string default_verdict(const ConfigResult& c, const classifiers::PairedComparison* d) {
  const double gap = 100.0 * published_measure(c) - c.config.paper_rate;
  if (!d) return fmt("%+.2f", gap);
  if (gap > d->stddev) return fmt("%+.2f > noise %.2f", gap, d->stddev);
  return fmt("%+.2f, not above the noise %.2f", gap, d->stddev);
}

nlohmann::json settings_json(const TrainParams& p) {
  nlohmann::json s;
  s["encoder"] = to_string(p.encoder);
  if (p.encoder == EncoderKind::bow) {
    s["words"] = p.codebook.kmeans.k;
    s["codebook_kernel"] = to_string(p.codebook.kmeans.kernel);
    s["sample_fraction"] = p.codebook.sample.fraction;
    s["patch_normalization"] = to_string(p.codebook.sample.patch.normalization);
    s["patch_scale"] = p.codebook.sample.patch.scale;
    s["min_variance"] = p.codebook.sample.patch.min_variance;
    s["pyramid_levels"] = p.bow.levels;
    s["pyramid_normalization"] = to_string(p.bow.normalization);
    s["level_weighting"] = to_string(p.bow.weighting);
    s["kmeans_tolerance"] = p.codebook.kmeans.tolerance;
  } else {
    s["levels"] = p.pact.levels;
    s["components"] = p.pact.components;
    s["sobel"] = p.pact.sobel;
    s["block_stats"] = p.pact.block_stats;
  }
  s["mirror_training"] = p.mirror_training;
  s["image_size"] = p.resolution.to_string();
  const classifiers::ClassifierParams classifier = p.classifier_params();
  s["classifier"] = to_string(classifiers::kind_of(classifier));
  std::visit(
      [&s](const auto& q) {
        if constexpr (requires { q.multiclass; }) s["multiclass"] = to_string(q.multiclass.strategy);
      },
      classifier);
  if (const auto* svm = std::get_if<classifiers::KernelSvmParams>(&classifier)) {
    s["kernel"] = to_string(svm->kernel.kind);
    s["probability_output"] = svm->probability;
    if (svm->kernel.kind == kernels::KernelKind::rbf) {
      s["gamma"] = p.rbf_gamma_per_dimension ? nlohmann::json("2^-7 * 1302 / feature length") : nlohmann::json(svm->kernel.gamma);
    }
  }
  if (p.auto_C) {
    s["C"] = "auto";
    s["cv_folds"] = p.cv.folds;
  } else {
    std::visit(
        [&s](const auto& q) {
          if constexpr (requires { q.C; }) s["C"] = q.C;
        },
        classifier);
  }
  return s;
}

nlohmann::json cv_json(const classifiers::CvResult& cv) {
  nlohmann::json j;
  j["folds"] = cv.folds;
  j["chosen_C"] = cv.best_point().C;
  if (cv.best_point().gamma > 0) j["chosen_gamma"] = cv.best_point().gamma;
  j["chosen_mean_per_class_accuracy"] = cv.best_point().mean_per_class_accuracy;
  for (const auto& p : cv.points) {
    nlohmann::json pj{{"C", p.C}, {"mean_per_class_accuracy", p.mean_per_class_accuracy}, {"overall_accuracy", p.overall_accuracy}};
    if (p.gamma > 0) pj["gamma"] = p.gamma;
    j["grid"].push_back(pj);
  }
  return j;
}

nlohmann::json config_json(const ConfigResult& c, const ReportContext& ctx) {
  nlohmann::json cj;
  cj["name"] = c.config.name;
  cj["description"] = c.config.description;
  cj["protocol"] = to_string(c.config.protocol);
  if (!c.config.candidate_of.empty()) {
    cj["candidate_of"] = c.config.candidate_of;
    cj["candidate"] = c.config.candidate;
  }
  cj["mean_per_class_accuracy"] = c.mean();
  cj["stddev"] = c.stddev();
  cj["overall_accuracy"] = c.mean_overall();
  if (shows_published(ctx, c.config)) {
    cj["paper"] = c.config.paper_rate / 100.0;
    if (c.config.paper_std > 0) cj["paper_stddev"] = c.config.paper_std / 100.0;
  }
  cj["settings"] = settings_json(c.config.params);
  for (const auto& s : c.splits) {
    const Eigen::VectorXd per_class = s.confusion.per_class_accuracy();
    nlohmann::json sj{{"seed", s.seed},
                      {"working_resolution", s.resolution.side},
                      {"mean_per_class_accuracy", s.mean_per_class_accuracy},
                      {"overall_accuracy", s.overall_accuracy},
                      {"per_class_accuracy", std::vector<double>(per_class.data(), per_class.data() + per_class.size())},
                      {"stage_seconds", s.stage_seconds}};
    if (s.cv) sj["cross_validation"] = cv_json(*s.cv);
    if (s.selection_accuracy) sj["selection_cv_accuracy"] = *s.selection_accuracy;
    cj["splits"].push_back(sj);
  }
  return cj;
}

nlohmann::json selection_json(const SelectionSummary& s) {
  nlohmann::json j;
  j["configuration"] = s.base;
  for (const CandidateSummary& c : s.candidates) {
    j["candidates"].push_back({{"candidate", c.candidate},
                               {"cv_mean", c.cv_mean},
                               {"test_mean", c.test_mean},
                               {"test_stddev", c.test_std},
                               {"chosen_on_splits", c.chosen},
                               {"cv_minus_first", paired_json(c.cv_vs_first)},
                               {"test_minus_first", paired_json(c.test_vs_first)}});
  }
  for (std::size_t sp = 0; sp < s.chosen.size(); ++sp) {
    j["per_split"].push_back({{"chosen", s.candidates[s.chosen[sp]].candidate}, {"test", s.selected_test[sp]}});
  }
  j["selected_test_mean"] = s.selected_mean;
  j["selected_test_stddev"] = s.selected_std;
  j["selected_minus_first"] = paired_json(s.selected_vs_first);
  return j;
}

}  // namespace

std::string percent(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", 100.0 * v);
  return buf;
}

std::vector<ProtocolPair> protocol_pairs(const ExperimentResult& r) {
  std::vector<ProtocolPair> pairs;
  std::map<std::string, std::size_t> index;
  for (const auto& c : r.configs) {
    auto [it, inserted] = index.emplace(c.config.name, pairs.size());
    if (inserted) pairs.push_back({c.config.name});
    ProtocolPair& p = pairs[it->second];
    (c.config.protocol == Protocol::paper ? p.paper : p.standard) = &c;
  }
  return pairs;
}

bool shows_published(const ReportContext& ctx, const ExperimentConfig& config) {
  return config.paper_rate > 0 && config.candidate_of.empty() && is_scene15(ctx.class_names);
}

nlohmann::json experiment_report_json(const ExperimentResult& r, const ReportContext& ctx) {
  nlohmann::json j;
  j["data"] = ctx.data.string();
  j["images"] = ctx.images;
  j["unusable_images"] = r.failures;
  j["splits"] = r.params.splits;
  j["train_per_class"] = r.params.train_per_class;
  j["seed"] = r.params.seed;
  j["split_seeds"] = r.split_seeds;
  j["threads"] = ctx.threads;
  j["total_seconds"] = ctx.total_seconds;
  j["stage_seconds"] = r.stage_seconds;
  j["dataset_is_15_scene"] = is_scene15(ctx.class_names);
  for (const auto& c : r.configs) j["configurations"].push_back(config_json(c, ctx));
  for (const ProtocolPair& p : protocol_pairs(r)) {
    if (!p.paper || !p.standard) continue;
    const auto d = classifiers::paired_comparison(split_accuracies(*p.standard), split_accuracies(*p.paper));
    j["protocol_comparisons"].push_back({{"name", p.name}, {"default_minus_paper_protocol", paired_json(d)}});
  }
  if (r.params.selection_folds > 0) {
    j["selection_folds"] = r.params.selection_folds;
    for (const SelectionSummary& s : summarize_selection(r)) j["selection"].push_back(selection_json(s));
  }
  return j;
}

namespace {

std::string mean_std(const ConfigResult* c) {
  return c ? percent(c->mean()) + " +- " + percent(c->stddev()) : std::string("-");
}

void protocol_table(std::ostringstream& md, const ExperimentResult& r, const ReportContext& ctx) {
  const bool scene15 = is_scene15(ctx.class_names);
  md << "| configuration | paper protocol | default protocol | default - paper protocol, per split |";
  if (scene15) md << " published | paper protocol vs published | default vs published |";
  md << "\n| --- | ---: | ---: | --- |" << (scene15 ? " ---: | --- | --- |" : "") << "\n";
  for (const ProtocolPair& p : protocol_pairs(r)) {
    const ConfigResult* any = p.standard ? p.standard : p.paper;
    std::optional<classifiers::PairedComparison> d;
    if (p.paper && p.standard) {
      d = classifiers::paired_comparison(split_accuracies(*p.standard), split_accuracies(*p.paper));
    }
    md << "| " << p.name << ": " << any->config.description << " | " << mean_std(p.paper) << " | "
       << mean_std(p.standard) << " | " << (d ? paired_text(*d) : std::string("-")) << " |";
    if (scene15) {
      if (!shows_published(ctx, any->config)) {
        md << " - | - | - |\n";
        continue;
      }
      md << " " << fmt("%.2f", any->config.paper_rate)
         << (any->config.paper_std > 0 ? fmt(" +- %.2f", any->config.paper_std) : std::string()) << " | "
         << (p.paper ? paper_verdict(*p.paper) : "-") << " | "
         << (p.standard ? default_verdict(*p.standard, d ? &*d : nullptr) : "-") << " |";
    }
    md << "\n";
  }
}

void selection_section(std::ostringstream& md, const ExperimentResult& r) {
  for (const SelectionSummary& s : summarize_selection(r)) {
    md << "\n## Selection for " << s.base << " (" << r.params.selection_folds
       << "-fold cross-validation on each split's training images)\n\n";
    md << "| candidate | CV mean (%) | CV - first, per split | chosen on splits | test mean +- std (%) | test - first, per split |\n";
    md << "| --- | ---: | --- | ---: | ---: | --- |\n";
    for (const CandidateSummary& c : s.candidates) {
      md << "| " << c.candidate << " | " << fmt("%.2f", c.cv_mean) << " | " << paired_text(c.cv_vs_first) << " | "
         << c.chosen << " | " << fmt("%.2f +- %.2f", c.test_mean, c.test_std) << " | " << paired_text(c.test_vs_first)
         << " |\n";
    }
    md << "\nChosen per split:";
    for (std::size_t sp = 0; sp < s.chosen.size(); ++sp) {
      md << " " << sp + 1 << ": " << s.candidates[s.chosen[sp]].candidate << fmt(" (test %.2f);", s.selected_test[sp]);
    }
    md << " selection procedure on the test images " << fmt("%.2f +- %.2f", s.selected_mean, s.selected_std)
       << ", against the first candidate " << paired_text(s.selected_vs_first) << ".\n";
  }
}

}  // namespace

std::string experiment_report_markdown(const ExperimentResult& r, const ReportContext& ctx) {
  std::ostringstream md;
  md << "# centrist experiment\n\n";
  md << "Data: `" << ctx.data.string() << "`, " << r.params.splits << " random splits, " << r.params.train_per_class
     << " training images per class, seed " << r.params.seed
     << ". Mean per-class accuracy (%), mean +- std over splits; the verdicts of indoor-outdoor compare its "
        "overall accuracy, which is what the paper reports for it.\n\n";
  protocol_table(md, r, ctx);
  for (const auto& c : r.configs) {
    std::string chosen;
    for (const auto& s : c.splits) {
      if (!s.cv) continue;
      const auto& b = s.cv->best_point();
      chosen += b.gamma > 0 ? fmt(" C = %g, gamma = %g", b.C, b.gamma) : fmt(" C = %g", b.C);
      chosen += fmt(" (%.2f%%);", 100.0 * b.mean_per_class_accuracy);
    }
    if (!chosen.empty()) {
      chosen.pop_back();
      md << "\nCross-validation of " << c.config.name << " (" << to_string(c.config.protocol) << " protocol, per split, "
         << c.splits.front().cv->folds << " folds):" << chosen << ".\n";
    }
  }
  if (r.params.selection_folds > 0) selection_section(md, r);
  md << "\nTime per stage (s, summed over splits):";
  for (const auto& [stage, sec] : r.stage_seconds) md << " " << stage << " " << percent(sec / 100.0);
  md << "; total " << percent(ctx.total_seconds / 100.0) << " s.\n\n";
  md << "Split seeds:";
  for (auto s : r.split_seeds) md << " " << s;
  md << "\n\nConfusion matrix of the best configuration (" << ctx.best << "): `confusion.png`, `confusion.csv`.\n";
  return md.str();
}

}  // namespace centrist::tools
