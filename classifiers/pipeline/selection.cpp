#include "classifiers/pipeline/selection.hpp"

#include <algorithm>
#include <functional>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "classifiers/feature_scaler.hpp"
#include "classifiers/metrics.hpp"
#include "classifiers/nearest_neighbor.hpp"
#include "core/text_format.hpp"

namespace centrist::pipeline {
namespace {

double number(const std::string& value) {
  const std::optional<double> v = core::parse_number(value);
  if (!v) throw std::invalid_argument("'" + value + "' is not a number");
  return *v;
}

bool on_off(const std::string& value) {
  if (value == "on") return true;
  if (value == "off") return false;
  throw std::invalid_argument("expected on or off, got '" + value + "'");
}

void set_C(TrainParams& p, double C) {
  classifiers::ClassifierParams cp = p.classifier_params();
  std::visit(
      [C](auto& q) {
        if constexpr (requires { q.C; }) q.C = C;
      },
      cp);
  p.classifier = cp;
}

void set_probability(TrainParams& p, bool on) {
  classifiers::ClassifierParams cp = p.classifier_params();
  auto* svm = std::get_if<classifiers::KernelSvmParams>(&cp);
  if (!svm || svm->multiclass.strategy != classifiers::MulticlassStrategy::one_vs_one) return;
  svm->probability = on;
  p.classifier = cp;
}

// Sets a nearest-neighbour classifier's parameter; other classifiers are left as they are.
template <class F>
void set_neighbor(TrainParams& p, F&& set) {
  classifiers::ClassifierParams cp = p.classifier_params();
  auto* nn = std::get_if<classifiers::NearestNeighborParams>(&cp);
  if (!nn) return;
  set(*nn);
  p.classifier = cp;
}

// A setter's errors name the value only; apply_setting adds the setting.
using Setter = std::function<void(TrainParams&, const std::string&)>;

const std::map<std::string, Setter>& setters() {
  static const std::map<std::string, Setter> table = {
      {"patch-norm", [](TrainParams& p, const std::string& v) {
         p.codebook.sample.patch.normalization = codebook::patch_normalization_from_string(v);
       }},
      {"patch-scale", [](TrainParams& p, const std::string& v) {
         p.codebook.sample.patch.scale = static_cast<int>(number(v));
       }},
      {"min-variance", [](TrainParams& p, const std::string& v) {
         p.codebook.sample.patch.min_variance = static_cast<float>(number(v));
       }},
      {"words", [](TrainParams& p, const std::string& v) {
         p.codebook.kmeans.k = static_cast<int>(number(v));
       }},
      {"kmeans-tolerance", [](TrainParams& p, const std::string& v) {
         p.codebook.kmeans.tolerance = number(v);
       }},
      {"bow-norm", [](TrainParams& p, const std::string& v) {
         p.bow.normalization = codebook::bow_normalization_from_string(v);
       }},
      {"level-weights", [](TrainParams& p, const std::string& v) {
         p.bow.weighting = codebook::level_weighting_from_string(v);
       }},
      {"mirror", [](TrainParams& p, const std::string& v) { p.mirror_training = on_off(v); }},
      {"svm-probability", [](TrainParams& p, const std::string& v) { set_probability(p, on_off(v)); }},
      {"gamma", [](TrainParams& p, const std::string& v) {
         if (v != "per-dimension" && v != "fixed") {
           throw std::invalid_argument("expected per-dimension or fixed, got '" + v + "'");
         }
         p.rbf_gamma_per_dimension = v == "per-dimension";
       }},
      {"C", [](TrainParams& p, const std::string& v) { set_C(p, number(v)); }},
      {"nn-metric", [](TrainParams& p, const std::string& v) {
         const classifiers::NeighborMetric metric = classifiers::neighbor_metric_from_string(v);
         set_neighbor(p, [&](classifiers::NearestNeighborParams& nn) { nn.metric = metric; });
       }},
      {"nn-scaling", [](TrainParams& p, const std::string& v) {
         const classifiers::FeatureScaling scaling = classifiers::feature_scaling_from_string(v);
         set_neighbor(p, [&](classifiers::NearestNeighborParams& nn) { nn.scaling = scaling; });
       }},
  };
  return table;
}

}  // namespace

const std::vector<std::string>& selection_settings() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const auto& [name, setter] : setters()) n.push_back(name);
    return n;
  }();
  return names;
}

void apply_setting(TrainParams& params, const std::string& setting, const std::string& value) {
  const auto it = setters().find(setting);
  if (it == setters().end()) {
    std::string known;
    for (const auto& name : selection_settings()) known += " " + name;
    throw std::invalid_argument("--select: unknown setting '" + setting + "' (known:" + known + ")");
  }
  try {
    it->second(params, value);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("--select " + setting + ": " + e.what());
  }
}

SelectionAxis parse_selection_axis(std::string_view text) {
  const std::size_t eq = text.find('=');
  if (eq == std::string_view::npos || eq == 0) {
    throw std::invalid_argument("--select: expected SETTING=V1,V2,..., got '" + std::string(text) + "'");
  }
  SelectionAxis axis;
  axis.setting = std::string(text.substr(0, eq));
  std::stringstream values{std::string(text.substr(eq + 1))};
  for (std::string v; std::getline(values, v, ',');) {
    if (v.empty()) throw std::invalid_argument("--select " + axis.setting + ": empty value");
    if (std::find(axis.values.begin(), axis.values.end(), v) != axis.values.end()) {
      throw std::invalid_argument("--select " + axis.setting + ": value '" + v + "' given twice");
    }
    axis.values.push_back(v);
  }
  if (axis.values.size() < 2) {
    throw std::invalid_argument("--select " + axis.setting + ": give at least two values to choose among");
  }
  TrainParams check;
  for (const auto& v : axis.values) apply_setting(check, axis.setting, v);
  return axis;
}

std::vector<ExperimentConfig> selection_candidates(const ExperimentConfig& base, const std::vector<SelectionAxis>& axes) {
  std::vector<ExperimentConfig> out{base};
  out.front().candidate_of = base.name;
  for (const SelectionAxis& axis : axes) {
    std::vector<ExperimentConfig> next;
    for (const ExperimentConfig& c : out) {
      for (const std::string& v : axis.values) {
        ExperimentConfig e = c;
        apply_setting(e.params, axis.setting, v);
        e.candidate += (e.candidate.empty() ? "" : " ") + axis.setting + "=" + v;
        next.push_back(std::move(e));
      }
    }
    out = std::move(next);
  }
  for (ExperimentConfig& c : out) {
    c.name = base.name + "[" + c.candidate + "]";
    c.params.validate();
  }
  return out;
}

namespace {

// The per-split values of one field of every split of `c`, in percent.
std::vector<double> per_split(const ConfigResult& c, bool cv) {
  std::vector<double> v;
  for (const SplitResult& s : c.splits) {
    if (cv && !s.selection_accuracy) {
      throw std::invalid_argument("summarize_selection: " + c.config.name + " has no cross-validated accuracy");
    }
    v.push_back(100.0 * (cv ? *s.selection_accuracy : s.mean_per_class_accuracy));
  }
  return v;
}

SelectionSummary summarize_one(const std::string& base, const std::vector<const ConfigResult*>& group) {
  SelectionSummary s;
  s.base = base;
  std::vector<std::vector<double>> cv, test;
  for (const ConfigResult* c : group) {
    cv.push_back(per_split(*c, true));
    test.push_back(per_split(*c, false));
  }
  const std::size_t splits = cv.front().size();
  for (std::size_t sp = 0; sp < splits; ++sp) {
    std::size_t best = 0;
    for (std::size_t k = 1; k < group.size(); ++k)
      if (cv[k][sp] > cv[best][sp]) best = k;
    s.chosen.push_back(best);
    s.selected_test.push_back(test[best][sp]);
  }
  for (std::size_t k = 0; k < group.size(); ++k) {
    CandidateSummary c;
    c.candidate = group[k]->config.candidate;
    c.cv_mean = classifiers::mean_std(cv[k]).mean;
    const classifiers::MeanStd on_test = classifiers::mean_std(test[k]);
    c.test_mean = on_test.mean;
    c.test_std = on_test.stddev;
    c.chosen = static_cast<int>(std::count(s.chosen.begin(), s.chosen.end(), k));
    c.cv_vs_first = classifiers::paired_comparison(cv[k], cv[0]);
    c.test_vs_first = classifiers::paired_comparison(test[k], test[0]);
    s.candidates.push_back(std::move(c));
  }
  const classifiers::MeanStd selected = classifiers::mean_std(s.selected_test);
  s.selected_mean = selected.mean;
  s.selected_std = selected.stddev;
  s.selected_vs_first = classifiers::paired_comparison(s.selected_test, test[0]);
  return s;
}

}  // namespace

std::vector<SelectionSummary> summarize_selection(const ExperimentResult& result) {
  std::vector<std::string> order;
  std::map<std::string, std::vector<const ConfigResult*>> groups;
  for (const ConfigResult& c : result.configs) {
    if (c.config.candidate_of.empty()) continue;
    auto& g = groups[c.config.candidate_of];
    if (g.empty()) order.push_back(c.config.candidate_of);
    g.push_back(&c);
  }
  std::vector<SelectionSummary> out;
  for (const std::string& base : order) out.push_back(summarize_one(base, groups[base]));
  return out;
}

}  // namespace centrist::pipeline
