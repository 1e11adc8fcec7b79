#include "classifiers/pipeline/experiment.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numeric>
#include <set>
#include <sstream>
#include <stdexcept>

#include "classifiers/pipeline/bow_features.hpp"
#include "classifiers/pipeline/experiment_exchange.hpp"
#include "classifiers/pipeline/feature_rows.hpp"
#include "classifiers/pipeline/memory_plan.hpp"
#include "classifiers/pipeline/pact_features.hpp"
#include "classifiers/pipeline/selection_cv.hpp"
#include "core/clock.hpp"
#include "core/random.hpp"

namespace centrist::pipeline {

std::string detail::encoder_key(const TrainParams& p) {
  std::ostringstream key;
  key << to_string(p.encoder);
  if (p.encoder == EncoderKind::bow) {
    const auto& s = p.codebook.sample;
    key << '/' << to_string(p.codebook.kmeans.kernel) << '/' << p.codebook.kmeans.k << '/' << s.fraction << '/'
        << s.dense.patch_size << '/' << s.dense.step << '/' << to_string(s.patch.normalization) << '/' << s.patch.scale
        << '/' << s.patch.min_variance << '/' << p.codebook.kmeans.max_iterations << '/' << p.codebook.kmeans.tolerance
        << '/' << p.bow.levels << '/' << to_string(p.bow.normalization) << '/' << to_string(p.bow.weighting) << '/'
        << to_string(p.assign.method) << '/' << p.codebook_max_images;
  } else {
    key << '/' << p.pact.levels << '/' << p.pact.components << '/' << p.pact.sobel << '/' << p.pact.block_stats << '/'
        << p.pact.pca_images_per_class;
  }
  key << "/mirror" << p.mirror_training;
  return key.str();
}

namespace {

using Clock = std::chrono::steady_clock;
using detail::encoder_key;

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
  auto t = Clock::now();
  if (params.encoder == EncoderKind::bow) {
    codebook::CodebookTrainingParams cp = params.codebook;
    cp.sample.dense = images.dense;
    cp.sample.seed = core::derive_seed(split_seed, 1);
    cp.kmeans.seed = core::derive_seed(split_seed, 2);
    const codebook::Codebook words = train_codebook_on(
        images, codebook_images(train, params.codebook_max_images, core::derive_seed(split_seed, 5)), cp, progress);
    f.seconds["codebook"] = core::seconds_since(t);
    t = Clock::now();
    const codebook::BowEncoder encoder(words, params.bow, params.assign);
    f.X = bow_features(encoder, images, progress);
    for (std::size_t i = 0; i < images.usable.size(); ++i)
      if (images.usable[i]) f.row_of[i] = images.packed_index[i];
    if (params.mirror_training) f.X_mirrored = mirrored_bow_features(encoder, images, train, progress);
    f.seconds["encode"] = core::seconds_since(t);
  } else {
    const PactBlockCache& cache = pact_caches.at(params.pact.levels);
    const core::SpatialPact pact = train_pact_on(cache, images, train, params.pact, progress);
    f.seconds["pca"] = core::seconds_since(t);
    t = Clock::now();
    std::vector<std::size_t> all;
    for (std::size_t i = 0; i < images.usable.size(); ++i) {
      if (!images.usable[i]) continue;
      f.row_of[i] = all.size();
      all.push_back(i);
    }
    f.X = pact_features(pact, cache, all, false, progress);
    if (params.mirror_training) f.X_mirrored = pact_features(pact, cache, train, true, progress);
    f.seconds["encode"] = core::seconds_since(t);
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

// The labels one configuration trains and scores with. Indoor/outdoor
// leaves `industrial` out, trains on the remaining scene classes (renumbered
// 0..13) and scores a prediction by its scene's group.
struct ConfigLabels {
  std::vector<int> train_label_of;  // dataset class -> training label (-1: left out)
  std::vector<int> group_of;        // training label -> scored label (indoor/outdoor only)
  int train_classes = 0;
  int scored_classes = 0;

  ConfigLabels(const ExperimentConfig& config, const std::vector<std::string>& class_names) {
    const int classes = static_cast<int>(class_names.size());
    train_label_of.assign(class_names.size(), -1);
    for (int c = 0; c < classes; ++c) {
      if (!config.indoor_outdoor) {
        train_label_of[static_cast<std::size_t>(c)] = c;
      } else if (const int group = indoor_outdoor_label(class_names[static_cast<std::size_t>(c)]); group >= 0) {
        train_label_of[static_cast<std::size_t>(c)] = static_cast<int>(group_of.size());
        group_of.push_back(group);
      }
    }
    train_classes = config.indoor_outdoor ? static_cast<int>(group_of.size()) : classes;
    scored_classes = config.indoor_outdoor ? 2 : classes;
  }
  int scored(int label) const { return group_of.empty() ? label : group_of[static_cast<std::size_t>(label)]; }
};

// The rows and labels of one configuration's training and test sets.
struct SplitRows {
  std::vector<std::size_t> train, mirrored, test;
  std::vector<int> train_labels, test_labels;
};

SplitRows split_rows(const LoadedImages& images, const SplitFeatures& f, const ConfigLabels& labels, bool mirror,
                     const std::vector<std::size_t>& train, const std::vector<std::size_t>& test) {
  SplitRows rows;
  auto label_of = [&](std::size_t i) {
    return labels.train_label_of[static_cast<std::size_t>(images.data.images[i].label)];
  };
  for (std::size_t i : train) {
    if (label_of(i) < 0) continue;
    rows.train.push_back(f.row_of[i]);
    if (mirror) rows.mirrored.push_back(f.mirrored_row_of[i]);
    rows.train_labels.push_back(label_of(i));
  }
  for (std::size_t i : test) {
    if (label_of(i) < 0) continue;
    rows.test.push_back(f.row_of[i]);
    rows.test_labels.push_back(labels.scored(label_of(i)));
  }
  return rows;
}

void note_cv_choice(const std::string& config, const classifiers::CvResult& cv, Progress& progress) {
  const classifiers::CvPoint& best = cv.best_point();
  char gamma[48] = "";
  if (best.gamma > 0) std::snprintf(gamma, sizeof gamma, ", gamma = %g", best.gamma);
  char line[200];
  std::snprintf(line, sizeof line, "  %s: cross-validation chose C = %g%s (%.2f%% on %d folds)", config.c_str(),
                best.C, gamma, 100.0 * best.mean_per_class_accuracy, cv.folds);
  progress.note(line);
}

// Trains one configuration on a split's training rows and scores its test rows.
void train_and_test(const ExperimentConfig& config, const SplitFeatures& f, const ConfigLabels& labels,
                    const SplitRows& rows, int selection_folds, SplitResult& sr, Progress& progress) {
  auto t = Clock::now();
  const RowMatrixXf X_train = select_rows(f.X, rows.train);
  classifiers::CvResult cv;
  const classifiers::ClassifierParams cp = resolve_classifier_params(config.params, X_train, rows.train_labels,
                                                                     labels.train_classes, sr.seed, &cv, progress);
  if (config.params.auto_C) {
    sr.stage_seconds["cross-validation"] = core::seconds_since(t);
    t = Clock::now();
    note_cv_choice(config.name, cv, progress);
    sr.cv = std::move(cv);
  }
  if (selection_folds > 0) {
    t = Clock::now();
    const RowMatrixXf X_mirrored = config.params.mirror_training ? select_rows(f.X_mirrored, rows.mirrored) : RowMatrixXf();
    sr.selection_accuracy =
        cross_validated_accuracy(cp, X_train, config.params.mirror_training ? &X_mirrored : nullptr, rows.train_labels,
                                 labels.train_classes, selection_folds, core::derive_seed(sr.seed, 4), progress);
    sr.stage_seconds["selection"] = core::seconds_since(t);
    t = Clock::now();
  }
  // Cross-validation (above) saw the originals only, so that no image and
  // its mirror fall on both sides of a fold.
  const classifiers::AnyClassifier classifier =
      config.params.mirror_training
          ? classifiers::AnyClassifier::train(cp, stack_rows(X_train, select_rows(f.X_mirrored, rows.mirrored)),
                                              twice(rows.train_labels), labels.train_classes, progress)
          : classifiers::AnyClassifier::train(cp, X_train, rows.train_labels, labels.train_classes, progress);
  sr.stage_seconds["classifier"] = core::seconds_since(t);
  t = Clock::now();
  std::vector<int> predicted = classifier.get().predict_all(select_rows(f.X, rows.test));
  for (int& label : predicted) label = labels.scored(label);
  sr.stage_seconds["predict"] = core::seconds_since(t);
  sr.confusion = classifiers::ConfusionMatrix(rows.test_labels, predicted, labels.scored_classes);
  sr.mean_per_class_accuracy = sr.confusion.mean_per_class_accuracy();
  sr.overall_accuracy = sr.confusion.overall_accuracy();
}

// One empty result per configuration, with the class names of its confusion matrices.
std::vector<ConfigResult> empty_results(const std::vector<ExperimentConfig>& configs,
                                        const std::vector<std::string>& class_names) {
  std::vector<ConfigResult> results;
  for (const auto& c : configs) {
    ConfigResult r;
    r.config = c;
    if (c.indoor_outdoor) {
      for (const auto& name : class_names) {
        if (name != "industrial" && indoor_outdoor_label(name) < 0) {
          throw std::invalid_argument("indoor-outdoor needs the 15-scene classes; '" + name + "' is not one of them");
        }
      }
      r.class_names = {"indoor", "outdoor"};
    } else {
      r.class_names = class_names;
    }
    results.push_back(std::move(r));
  }
  return results;
}

}  // namespace

void ExperimentParams::validate() const {
  if (splits < 1) throw std::invalid_argument("ExperimentParams: splits must be >= 1");
  if (train_per_class < 1) throw std::invalid_argument("ExperimentParams: train_per_class must be >= 1");
  if (selection_folds == 1 || selection_folds < 0) {
    throw std::invalid_argument("ExperimentParams: selection_folds must be 0 (none) or >= 2");
  }
}

double ConfigResult::mean() const { return split_mean(splits, &SplitResult::mean_per_class_accuracy); }
double ConfigResult::mean_overall() const { return split_mean(splits, &SplitResult::overall_accuracy); }

double ConfigResult::stddev() const {
  if (splits.empty()) return 0.0;
  std::vector<double> accuracies;
  for (const auto& s : splits) accuracies.push_back(s.mean_per_class_accuracy);
  return classifiers::mean_std(accuracies).stddev;
}

classifiers::ConfusionMatrix ConfigResult::total_confusion() const {
  classifiers::ConfusionMatrix total(static_cast<int>(class_names.size()));
  for (const auto& s : splits) total += s.confusion;
  return total;
}

namespace {

// Runs every configuration on split s of `images` into result (slot s of
// each configuration's splits).
void run_split(const LoadedImages& images, const std::vector<ExperimentConfig>& configs,
               const std::map<int, PactBlockCache>& pact_caches, const ExperimentParams& params, int s,
               const detail::UnitOwners& owners, ExperimentResult& result, Progress& progress) {
  const auto& data = images.data;
  const std::uint64_t seed = result.split_seeds[static_cast<std::size_t>(s)];
  const core::Split split = core::random_split(data, params.train_per_class, seed);
  const std::vector<std::size_t> train = images.usable_only(split.train);
  const std::vector<std::size_t> test = images.usable_only(split.test);
  std::map<std::string, std::shared_ptr<const SplitFeatures>> features;  // by encoder_key
  std::map<std::string, std::size_t> last_use;                           // encoder_key -> last configuration
  for (std::size_t ci = 0; ci < configs.size(); ++ci) {
    if (owners.mine(s, ci)) last_use[encoder_key(configs[ci].params)] = ci;
  }
  for (std::size_t ci = 0; ci < configs.size(); ++ci) {
    const ExperimentConfig& config = configs[ci];
    if (!owners.mine(s, ci)) continue;  // another rank's
    progress.note("split " + std::to_string(s + 1) + "/" + std::to_string(params.splits) + ": " + config.name);
    SplitResult& sr = result.configs[ci].splits[static_cast<std::size_t>(s)];
    sr.seed = seed;
    sr.resolution = images.image.resolution;
    auto& shared = features[encoder_key(config.params)];
    if (!shared) {
      shared = std::make_shared<const SplitFeatures>(
          compute_features(images, pact_caches, train, config.params, seed, progress));
      sr.stage_seconds = shared->seconds;
    }
    const ConfigLabels labels(config, data.class_names);
    const SplitRows rows = split_rows(images, *shared, labels, config.params.mirror_training, train, test);
    train_and_test(config, *shared, labels, rows, params.selection_folds, sr, progress);
    // No later configuration of the split reads these features: free them
    // now rather than at the end of the split (0.15 GB per BoW encoder on 15-scene).
    if (last_use[encoder_key(config.params)] == ci) shared.reset();
    for (const auto& [stage, sec] : sr.stage_seconds) result.stage_seconds[stage] += sec;
    progress.note("  " + config.name + ": mean per-class accuracy " +
                  std::to_string(100.0 * sr.mean_per_class_accuracy).substr(0, 5) + "%");
  }
}

// The result skeleton: one slot per configuration and split, and the split seeds.
ExperimentResult start_experiment(const core::Dataset& data, const std::vector<ExperimentConfig>& configs,
                                  const ExperimentParams& params) {
  params.validate();
  for (const auto& c : configs) c.params.validate();
  ExperimentResult result;
  result.params = params;
  result.configs = empty_results(configs, data.class_names);
  for (auto& c : result.configs) c.splits.resize(static_cast<std::size_t>(params.splits));
  for (int s = 0; s < params.splits; ++s) {
    result.split_seeds.push_back(core::derive_seed(params.seed, static_cast<std::uint64_t>(s)));
  }
  return result;
}

// The PACT block caches of `configs`, timed as the "pact blocks" stage.
std::map<int, PactBlockCache> timed_pact_caches(const LoadedImages& images, const std::vector<ExperimentConfig>& configs,
                                                ExperimentResult& result, Progress& progress) {
  const auto t_blocks = Clock::now();
  std::map<int, PactBlockCache> pact_caches = pact_block_caches(images, configs, progress);
  if (!pact_caches.empty()) result.stage_seconds["pact blocks"] += core::seconds_since(t_blocks);
  return pact_caches;
}

// Runs the splits `splits` on images loaded at one working resolution.
void run_splits(const LoadedImages& images, const std::map<int, PactBlockCache>& pact_caches,
                const std::vector<ExperimentConfig>& configs, const std::vector<int>& splits,
                const detail::UnitOwners& owners, ExperimentResult& result, Progress& progress) {
  for (int s : splits) run_split(images, configs, pact_caches, result.params, s, owners, result, progress);
}

}  // namespace

ExperimentResult run_experiment(const LoadedImages& images, const std::vector<ExperimentConfig>& configs,
                                const ExperimentParams& params, Progress& progress) {
  ExperimentResult result = start_experiment(images.data, configs, params);
  std::vector<int> all(static_cast<std::size_t>(params.splits));
  std::iota(all.begin(), all.end(), 0);
  run_splits(images, timed_pact_caches(images, configs, result, progress), configs, all,
             detail::UnitOwners(configs, core::single_process()), result, progress);
  result.failures = images.failures;
  return result;
}

LoadOptions experiment_load_options(const std::vector<ExperimentConfig>& configs,
                                    const core::WorkingResolution& resolution) {
  LoadOptions load;
  load.descriptors = load.mirrored = load.gray = false;
  load.image.resolution = resolution;
  for (const auto& c : configs) {
    const LoadOptions one = load_options_for(c.params, resolution);
    load.descriptors = load.descriptors || one.descriptors;
    load.mirrored = load.mirrored || (one.descriptors && one.mirrored);
    load.gray = load.gray || one.gray;
    load.image.min_side = std::max(load.image.min_side, one.image.min_side);
  }
  return load;
}

ExperimentResult run_experiment(const core::Dataset& data, const std::vector<ExperimentConfig>& configs,
                                const ExperimentParams& params, Progress& progress, core::Collective& world) {
  if (configs.empty()) throw std::invalid_argument("run_experiment: no configuration");
  const core::ResolutionChoice& choice = configs.front().params.resolution;
  for (const auto& c : configs) {
    if (!(c.params.resolution == choice)) {
      throw std::invalid_argument("run_experiment: the configurations choose the working resolution differently (" +
                                  choice.to_string() + ", " + c.params.resolution.to_string() + ")");
    }
  }
  ExperimentResult result = start_experiment(data, configs, params);
  // Each split's resolution comes from its own training images; the splits
  // that agree (all of them on 15-scene) share one loading of the images.
  std::map<int, std::vector<int>> splits_at;  // working side -> splits
  std::vector<int> order;                     // sides in order of first use
  for (int s = 0; s < params.splits; ++s) {
    const core::Split split = core::random_split(data, params.train_per_class, result.split_seeds[static_cast<std::size_t>(s)]);
    const int side = training_resolution(configs.front().params, data, split.train).side;
    if (splits_at[side].empty()) order.push_back(side);
    splits_at[side].push_back(s);
  }
  std::set<std::string> failures;
  const detail::UnitOwners owners(configs, world);
  core::run_stage(world, [&] {
    for (int side : order) {
      LoadOptions load = experiment_load_options(configs, core::WorkingResolution{side});
      if (params.memory_limit_bytes > 0) fit_load_options(load, params.memory_limit_bytes);
      LoadedImages images = load_images(data, load, core::DenseParams{}, progress);
      for (const auto& f : images.failures) {
        if (failures.insert(f).second) result.failures.push_back(f);
      }
      const std::map<int, PactBlockCache> pact_caches = timed_pact_caches(images, configs, result, progress);
      // From here on PACT reads only the block caches: the gray images (0.3 GB
      // on 15-scene) can go.
      std::vector<cv::Mat1b>().swap(images.gray);
      run_splits(images, pact_caches, configs, splits_at[side], owners, result, progress);
    }
  });
  detail::exchange_results(world, owners, result);
  return result;
}

}  // namespace centrist::pipeline
