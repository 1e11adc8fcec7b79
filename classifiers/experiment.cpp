#include "classifiers/experiment.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numeric>
#include <sstream>
#include <stdexcept>

#include "classifiers/linear_svm.hpp"
#include "core/random.hpp"

namespace centrist {
namespace {

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

ExperimentConfig make(std::string name, std::string description, double paper, auto&& tweak) {
  ExperimentConfig c;
  c.name = std::move(name);
  c.description = std::move(description);
  c.paper_rate = paper;
  tweak(c.params);
  return c;
}

std::vector<ExperimentConfig> all_configs() {
  using classifiers::ClassifierKind;
  std::vector<ExperimentConfig> configs;
  configs.push_back(make("bow-euclidean", "BoW, Euclidean k-means K=200, L=2, HIK SVM", 80.73, [](TrainParams& p) {
    p.encoder = EncoderKind::bow;
    p.codebook.kmeans.kernel = codebook::CodebookKernel::euclidean;
  }));
  configs.push_back(make("bow-hik", "BoW, HIK k-means K=200, L=2, HIK SVM", 0.0, [](TrainParams& p) {
    p.encoder = EncoderKind::bow;
    p.codebook.kmeans.kernel = codebook::CodebookKernel::hik;
  }));
  // The linear-time HIK classifier on the same features as the two above
  // (shared within a split), for the side-by-side comparison (docs/hik-linear.md).
  configs.push_back(make("bow-euclidean-linear", "BoW, Euclidean k-means K=200, L=2, HIK feature map + linear SVM", 0.0,
                         [](TrainParams& p) {
                           p.encoder = EncoderKind::bow;
                           p.codebook.kmeans.kernel = codebook::CodebookKernel::euclidean;
                           p.classifier = classifiers::default_params(ClassifierKind::hik_linear);
                         }));
  configs.push_back(make("bow-hik-linear", "BoW, HIK k-means K=200, L=2, HIK feature map + linear SVM", 0.0,
                         [](TrainParams& p) {
                           p.encoder = EncoderKind::bow;
                           p.codebook.kmeans.kernel = codebook::CodebookKernel::hik;
                           p.classifier = classifiers::default_params(ClassifierKind::hik_linear);
                         }));
  configs.push_back(make("pact-rbf", "spatial PACT L=2, RBF SVM (8, 2^-7), one-vs-one", 83.10,
                         [](TrainParams& p) { p.encoder = EncoderKind::pact; }));
  configs.push_back(make("pact-linear", "spatial PACT L=2, linear SVM (C=2^-5), one-vs-one", 81.78, [](TrainParams& p) {
    p.encoder = EncoderKind::pact;
    // The paper's linear SVM is LIBSVM's (one-vs-one): +2.5 points over
    // one-vs-rest on 15-scene (docs/pact-accuracy.md).
    classifiers::LinearSvmParams linear;
    linear.multiclass.strategy = classifiers::MulticlassStrategy::one_vs_one;
    p.classifier = linear;
  }));
  configs.push_back(make("pact-1nn", "spatial PACT L=2 without block statistics, 1-NN", 63.84, [](TrainParams& p) {
    p.encoder = EncoderKind::pact;
    p.pact.block_stats = false;
    p.classifier = classifiers::default_params(ClassifierKind::nearest_neighbor);
  }));
  configs.push_back(make("pact-l0", "spatial PACT L=0, RBF SVM", 73.29, [](TrainParams& p) {
    p.encoder = EncoderKind::pact;
    p.pact.levels = 0;
  }));
  configs.push_back(make("pact-sobel", "spatial PACT L=2 with Sobel image, RBF SVM", 84.96, [](TrainParams& p) {
    p.encoder = EncoderKind::pact;
    p.pact.sobel = true;
  }));
  // Indoor/outdoor: the paper's 98.02 is the share of test images labelled
  // correctly (overall accuracy). The SVM is trained on the 14 scene classes
  // and a prediction counts by its class's group: +0.8 point over a
  // two-class SVM on the same features (docs/pact-accuracy.md).
  ExperimentConfig io = make("indoor-outdoor",
                             "indoor/outdoor: PACT L=2, RBF SVM on 14 scenes, by group", 98.02,
                             [](TrainParams& p) { p.encoder = EncoderKind::pact; });
  io.indoor_outdoor = true;
  configs.push_back(io);
  return configs;
}

// Settings that determine an encoder's features: configurations with the
// same key share them within a split.
std::string encoder_key(const TrainParams& p) {
  std::ostringstream key;
  key << to_string(p.encoder);
  if (p.encoder == EncoderKind::bow) {
    const auto& s = p.codebook.sample;
    key << '/' << to_string(p.codebook.kmeans.kernel) << '/' << p.codebook.kmeans.k << '/' << s.fraction << '/'
        << s.dense.patch_size << '/' << s.dense.step << '/' << to_string(s.patch.normalization) << '/' << s.patch.scale
        << '/' << s.patch.min_variance << '/' << p.codebook.kmeans.max_iterations << '/' << p.codebook.kmeans.tolerance
        << '/' << p.bow.levels << '/' << to_string(p.bow.normalization) << '/' << to_string(p.bow.weighting) << '/'
        << to_string(p.assign.method);
  } else {
    key << '/' << p.pact.levels << '/' << p.pact.components << '/' << p.pact.sobel << '/' << p.pact.block_stats << '/'
        << p.pact.pca_images_per_class;
  }
  key << "/mirror" << p.mirror_training;
  return key.str();
}

// Features of every usable image of one split, for one encoder.
struct SplitFeatures {
  RowMatrixXf X;
  std::vector<std::size_t> row_of;  // image index -> row (valid for usable images)
  // With mirror_training: the mirror images of the split's training images,
  // in the order of `train` (mirrored_row_of: image index -> row).
  RowMatrixXf X_mirrored;
  std::vector<std::size_t> mirrored_row_of;
  std::map<std::string, double> seconds;
};

// The PACT block caches of `configs`, one per pyramid depth (with the Sobel
// channel and the mirror images when any configuration of that depth needs them).
std::map<int, PactBlockCache> pact_block_caches(const LoadedImages& images, const std::vector<ExperimentConfig>& configs,
                                                Progress& progress) {
  std::map<int, std::pair<bool, bool>> needs;  // levels -> (sobel, mirrored)
  for (const auto& c : configs) {
    if (c.params.encoder != EncoderKind::pact) continue;
    auto& [sobel, mirrored] = needs[c.params.pact.levels];
    sobel = sobel || c.params.pact.sobel;
    mirrored = mirrored || c.params.mirror_training;
  }
  std::map<int, PactBlockCache> caches;
  for (const auto& [levels, need] : needs) {
    caches.emplace(levels, pact_block_cache(images, levels, need.first, need.second, progress));
  }
  return caches;
}

SplitFeatures compute_features(const LoadedImages& images, const std::map<int, PactBlockCache>& pact_caches,
                               const std::vector<std::size_t>& train, const TrainParams& params,
                               std::uint64_t split_seed, Progress& progress) {
  SplitFeatures f;
  f.row_of.assign(images.data.images.size(), 0);
  auto t = std::chrono::steady_clock::now();
  if (params.encoder == EncoderKind::bow) {
    codebook::CodebookTrainingParams cp = params.codebook;
    cp.sample.dense = images.dense;
    cp.sample.seed = core::derive_seed(split_seed, 1);
    cp.kmeans.seed = core::derive_seed(split_seed, 2);
    const codebook::Codebook words = train_codebook_on(images, train, cp, progress);
    f.seconds["codebook"] = seconds_since(t);
    t = std::chrono::steady_clock::now();
    const codebook::BowEncoder encoder(words, params.bow, params.assign);
    f.X = bow_features(encoder, images, progress);
    for (std::size_t i = 0; i < images.usable.size(); ++i)
      if (images.usable[i]) f.row_of[i] = images.packed_index[i];
    if (params.mirror_training) f.X_mirrored = mirrored_bow_features(encoder, images, train, progress);
    f.seconds["encode"] = seconds_since(t);
  } else {
    const PactBlockCache& cache = pact_caches.at(params.pact.levels);
    const core::SpatialPact pact = train_pact_on(cache, images, train, params.pact, progress);
    f.seconds["pca"] = seconds_since(t);
    t = std::chrono::steady_clock::now();
    std::vector<std::size_t> all;
    for (std::size_t i = 0; i < images.usable.size(); ++i) {
      if (!images.usable[i]) continue;
      f.row_of[i] = all.size();
      all.push_back(i);
    }
    f.X = pact_features(pact, cache, all, false, progress);
    if (params.mirror_training) f.X_mirrored = pact_features(pact, cache, train, true, progress);
    f.seconds["encode"] = seconds_since(t);
  }
  if (params.mirror_training) {
    f.mirrored_row_of.assign(images.data.images.size(), 0);
    for (std::size_t r = 0; r < train.size(); ++r) f.mirrored_row_of[train[r]] = r;
  }
  return f;
}

double split_mean(const std::vector<SplitResult>& splits, double SplitResult::*field) {
  if (splits.empty()) return 0.0;
  double sum = 0.0;
  for (const auto& s : splits) sum += s.*field;
  return sum / static_cast<double>(splits.size());
}

}  // namespace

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

void ExperimentParams::validate() const {
  if (splits < 1) throw std::invalid_argument("ExperimentParams: splits must be >= 1");
  if (train_per_class < 1) throw std::invalid_argument("ExperimentParams: train_per_class must be >= 1");
}

double ConfigResult::mean() const { return split_mean(splits, &SplitResult::mean_per_class_accuracy); }
double ConfigResult::mean_overall() const { return split_mean(splits, &SplitResult::overall_accuracy); }

double ConfigResult::stddev() const {
  if (splits.size() < 2) return 0.0;
  const double m = mean();
  double sum = 0.0;
  for (const auto& s : splits) sum += (s.mean_per_class_accuracy - m) * (s.mean_per_class_accuracy - m);
  return std::sqrt(sum / static_cast<double>(splits.size() - 1));
}

classifiers::ConfusionMatrix ConfigResult::total_confusion() const {
  classifiers::ConfusionMatrix total(static_cast<int>(class_names.size()));
  for (const auto& s : splits) total += s.confusion;
  return total;
}

ExperimentResult run_experiment(const LoadedImages& images, const std::vector<ExperimentConfig>& configs,
                                const ExperimentParams& params, Progress& progress) {
  params.validate();
  for (const auto& c : configs) c.params.validate();
  const auto& data = images.data;
  const int classes = static_cast<int>(data.class_names.size());
  ExperimentResult result;
  result.params = params;
  for (const auto& c : configs) {
    ConfigResult r;
    r.config = c;
    if (c.indoor_outdoor) {
      for (const auto& name : data.class_names) {
        if (name != "industrial" && indoor_outdoor_label(name) < 0) {
          throw std::invalid_argument("indoor-outdoor needs the 15-scene classes; '" + name + "' is not one of them");
        }
      }
      r.class_names = {"indoor", "outdoor"};
    } else {
      r.class_names = data.class_names;
    }
    result.configs.push_back(std::move(r));
  }
  const auto t_blocks = std::chrono::steady_clock::now();
  const std::map<int, PactBlockCache> pact_caches = pact_block_caches(images, configs, progress);
  if (!pact_caches.empty()) result.stage_seconds["pact blocks"] = seconds_since(t_blocks);
  for (int s = 0; s < params.splits; ++s) {
    const std::uint64_t seed = core::derive_seed(params.seed, static_cast<std::uint64_t>(s));
    result.split_seeds.push_back(seed);
    const core::Split split = core::random_split(data, params.train_per_class, seed);
    const std::vector<std::size_t> train = images.usable_only(split.train);
    const std::vector<std::size_t> test = images.usable_only(split.test);
    std::map<std::string, std::shared_ptr<const SplitFeatures>> features;
    for (std::size_t ci = 0; ci < configs.size(); ++ci) {
      const ExperimentConfig& config = configs[ci];
      progress.note("split " + std::to_string(s + 1) + "/" + std::to_string(params.splits) + ": " + config.name);
      SplitResult sr;
      sr.seed = seed;
      const std::string key = encoder_key(config.params);
      auto& shared = features[key];
      if (!shared) {
        shared = std::make_shared<const SplitFeatures>(
            compute_features(images, pact_caches, train, config.params, seed, progress));
        sr.stage_seconds = shared->seconds;
      }
      // Labels of this configuration. Indoor/outdoor leaves `industrial` out,
      // trains on the remaining scene classes (renumbered 0..13) and scores a
      // prediction by its scene's group (group_of).
      std::vector<int> train_label_of(static_cast<std::size_t>(classes), -1);
      std::vector<int> group_of;
      for (int c = 0; c < classes; ++c) {
        if (!config.indoor_outdoor) {
          train_label_of[static_cast<std::size_t>(c)] = c;
        } else if (const int group = indoor_outdoor_label(data.class_names[static_cast<std::size_t>(c)]); group >= 0) {
          train_label_of[static_cast<std::size_t>(c)] = static_cast<int>(group_of.size());
          group_of.push_back(group);
        }
      }
      auto label_of = [&](std::size_t i) { return train_label_of[static_cast<std::size_t>(data.images[i].label)]; };
      auto scored_label = [&](int label) { return config.indoor_outdoor ? group_of[static_cast<std::size_t>(label)] : label; };
      std::vector<std::size_t> train_rows, mirrored_rows, test_rows;
      std::vector<int> train_labels, test_labels;
      for (std::size_t i : train) {
        if (label_of(i) < 0) continue;
        train_rows.push_back(shared->row_of[i]);
        if (config.params.mirror_training) mirrored_rows.push_back(shared->mirrored_row_of[i]);
        train_labels.push_back(label_of(i));
      }
      for (std::size_t i : test) {
        if (label_of(i) < 0) continue;
        test_rows.push_back(shared->row_of[i]);
        test_labels.push_back(scored_label(label_of(i)));
      }
      const int num_classes = config.indoor_outdoor ? static_cast<int>(group_of.size()) : classes;
      const int scored_classes = config.indoor_outdoor ? 2 : classes;
      auto t = std::chrono::steady_clock::now();
      const RowMatrixXf X_train = select_rows(shared->X, train_rows);
      classifiers::CvResult cv;
      const classifiers::ClassifierParams cp =
          resolve_classifier_params(config.params, X_train, train_labels, num_classes, seed, &cv, progress);
      if (config.params.auto_C) {
        sr.stage_seconds["cross-validation"] = seconds_since(t);
        t = std::chrono::steady_clock::now();
        const classifiers::CvPoint& best = cv.best_point();
        char gamma[48] = "";
        if (best.gamma > 0) std::snprintf(gamma, sizeof gamma, ", gamma = %g", best.gamma);
        char line[200];
        std::snprintf(line, sizeof line, "  %s: cross-validation chose C = %g%s (%.2f%% on %d folds)", config.name.c_str(),
                      best.C, gamma, 100.0 * best.mean_per_class_accuracy, cv.folds);
        progress.note(line);
        sr.cv = std::move(cv);
      }
      // Cross-validation (above) saw the originals only, so that no image
      // and its mirror fall on both sides of a fold.
      const classifiers::AnyClassifier classifier =
          config.params.mirror_training
              ? classifiers::AnyClassifier::train(cp, stack_rows(X_train, select_rows(shared->X_mirrored, mirrored_rows)),
                                                  twice(train_labels), num_classes, progress)
              : classifiers::AnyClassifier::train(cp, X_train, train_labels, num_classes, progress);
      sr.stage_seconds["classifier"] = seconds_since(t);
      t = std::chrono::steady_clock::now();
      std::vector<int> predicted = classifier.get().predict_all(select_rows(shared->X, test_rows));
      for (int& label : predicted) label = scored_label(label);
      sr.stage_seconds["predict"] = seconds_since(t);
      sr.confusion = classifiers::ConfusionMatrix(test_labels, predicted, scored_classes);
      sr.mean_per_class_accuracy = sr.confusion.mean_per_class_accuracy();
      sr.overall_accuracy = sr.confusion.overall_accuracy();
      for (const auto& [stage, sec] : sr.stage_seconds) result.stage_seconds[stage] += sec;
      progress.note("  " + config.name + ": mean per-class accuracy " +
                    std::to_string(100.0 * sr.mean_per_class_accuracy).substr(0, 5) + "%");
      result.configs[ci].splits.push_back(std::move(sr));
    }
  }
  return result;
}

}  // namespace centrist
