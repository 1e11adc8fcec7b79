#include "classifiers/pipeline/experiment_configs.hpp"

#include <algorithm>
#include <set>
#include <utility>
#include <sstream>
#include <stdexcept>

#include "classifiers/linear_svm.hpp"

namespace centrist::pipeline {
namespace {

// `paper`: the published rate and its std (paper Table IV and IV-C/E; 0: none).
ExperimentConfig make(std::string name, std::string description, std::pair<double, double> paper, auto&& tweak) {
  ExperimentConfig c;
  c.name = std::move(name);
  c.description = std::move(description);
  c.paper_rate = paper.first;
  c.paper_std = paper.second;
  tweak(c.params);
  return c;
}

std::vector<ExperimentConfig> all_configs() {
  using classifiers::ClassifierKind;
  std::vector<ExperimentConfig> configs;
  configs.push_back(make("bow-euclidean", "BoW, Euclidean k-means K=200, L=2, HIK SVM", {80.73, 0.59}, [](TrainParams& p) {
    p.encoder = EncoderKind::bow;
    p.codebook.kmeans.kernel = codebook::CodebookKernel::euclidean;
  }));
  configs.push_back(make("bow-hik", "BoW, HIK k-means K=200, L=2, HIK SVM", {0.0, 0.0}, [](TrainParams& p) {
    p.encoder = EncoderKind::bow;
    p.codebook.kmeans.kernel = codebook::CodebookKernel::hik;
  }));
  configs.push_back(make("pact-rbf", "spatial PACT L=2, RBF SVM (8, 2^-7), one-vs-one", {83.10, 0.60},
                         [](TrainParams& p) { p.encoder = EncoderKind::pact; }));
  configs.push_back(make("pact-linear", "spatial PACT L=2, linear SVM (C=2^-5), one-vs-one", {81.78, 0.0}, [](TrainParams& p) {
    p.encoder = EncoderKind::pact;
    // The paper's linear SVM is LIBSVM's, whose multi-class scheme is one-vs-one.
    classifiers::LinearSvmParams linear;
    linear.multiclass.strategy = classifiers::MulticlassStrategy::one_vs_one;
    p.classifier = linear;
  }));
  configs.push_back(make("pact-1nn", "spatial PACT L=2 without block statistics, 1-NN", {63.84, 1.21}, [](TrainParams& p) {
    p.encoder = EncoderKind::pact;
    p.pact.block_stats = false;
    p.classifier = protocol_classifier(ClassifierKind::nearest_neighbor);
  }));
  configs.push_back(make("pact-l0", "spatial PACT L=0, RBF SVM", {73.29, 0.96}, [](TrainParams& p) {
    p.encoder = EncoderKind::pact;
    p.pact.levels = 0;
  }));
  configs.push_back(make("pact-sobel", "spatial PACT L=2 with Sobel image, RBF SVM", {84.96, 0.34}, [](TrainParams& p) {
    p.encoder = EncoderKind::pact;
    p.pact.sobel = true;
  }));
  // Indoor/outdoor: the paper's 98.02 is the share of test images labelled
  // correctly (overall accuracy). The SVM is trained on the 14 scene classes
  // and a prediction counts by its class's group: +0.8 point over a
  // two-class SVM on the same features (docs/pact-accuracy.md).
  ExperimentConfig io = make("indoor-outdoor",
                             "indoor/outdoor: PACT L=2, RBF SVM on 14 scenes, by group", {98.02, 0.0},
                             [](TrainParams& p) { p.encoder = EncoderKind::pact; });
  io.indoor_outdoor = true;
  configs.push_back(io);
  return configs;
}

// Configurations asked for by name only (not in bow / pact / all, which are
// the paper's table): the linear-time HIK classifier on the features of
// bow-euclidean and bow-hik (shared within a split when run together), for
// the side-by-side comparison of docs/hik-linear.md.
std::vector<ExperimentConfig> named_only_configs() {
  using classifiers::ClassifierKind;
  std::vector<ExperimentConfig> configs;
  configs.push_back(make("bow-euclidean-linear", "BoW, Euclidean k-means K=200, L=2, HIK feature map + linear SVM", {0.0, 0.0},
                         [](TrainParams& p) {
                           p.encoder = EncoderKind::bow;
                           p.codebook.kmeans.kernel = codebook::CodebookKernel::euclidean;
                           p.classifier = classifiers::default_params(ClassifierKind::hik_linear);
                         }));
  configs.push_back(make("bow-hik-linear", "BoW, HIK k-means K=200, L=2, HIK feature map + linear SVM", {0.0, 0.0},
                         [](TrainParams& p) {
                           p.encoder = EncoderKind::bow;
                           p.codebook.kmeans.kernel = codebook::CodebookKernel::hik;
                           p.classifier = classifiers::default_params(ClassifierKind::hik_linear);
                         }));
  return configs;
}

}  // namespace

std::vector<ExperimentConfig> with_protocol(std::vector<ExperimentConfig> configs, Protocol protocol) {
  for (auto& c : configs) {
    apply_protocol(protocol, c.params);
    c.protocol = protocol;
  }
  return configs;
}

bool is_scene15(const std::vector<std::string>& class_names) {
  if (class_names.size() != 15) return false;
  std::set<std::string> names(class_names.begin(), class_names.end());
  if (names.size() != 15 || !names.contains("industrial")) return false;
  return std::all_of(class_names.begin(), class_names.end(),
                     [](const std::string& n) { return n == "industrial" || indoor_outdoor_label(n) >= 0; });
}

int indoor_outdoor_label(const std::string& name) {
  static const char* const indoor[] = {"bedroom", "kitchen", "livingroom", "PARoffice", "store"};
  static const char* const outdoor[] = {"CALsuburb", "MITcoast",       "MITforest", "MIThighway",     "MITinsidecity",
                                        "MITmountain", "MITopencountry", "MITstreet", "MITtallbuilding"};
  for (const char* c : indoor)
    if (name == c) return 0;
  for (const char* c : outdoor)
    if (name == c) return 1;
  return -1;
}

std::vector<ExperimentConfig> standard_configs(const std::string& which) {
  std::vector<ExperimentConfig> all = all_configs();
  if (which == "all") return all;
  std::vector<ExperimentConfig> chosen;
  if (which == "bow" || which == "pact") {
    for (auto& c : all)
      if (c.name.rfind(which, 0) == 0 || (which == "pact" && c.indoor_outdoor)) chosen.push_back(c);
    return chosen;
  }
  for (auto& c : named_only_configs()) all.push_back(std::move(c));
  std::stringstream names(which);
  for (std::string name; std::getline(names, name, ',');) {
    auto it = std::find_if(all.begin(), all.end(), [&](const ExperimentConfig& c) { return c.name == name; });
    if (it == all.end()) {
      std::string known;
      for (const auto& c : all) known += " " + c.name;
      throw std::invalid_argument("unknown configuration '" + name + "' (known: bow, pact, all," + known + ")");
    }
    chosen.push_back(*it);
  }
  return chosen;
}

}  // namespace centrist::pipeline
