#include "classifiers/pipeline/train_model.hpp"

#include <chrono>
#include <optional>

#include "classifiers/metrics.hpp"
#include "classifiers/pipeline/bow_features.hpp"
#include "classifiers/pipeline/pact_features.hpp"
#include "core/clock.hpp"
#include "core/random.hpp"

namespace centrist::pipeline {

Model train_model(const LoadedImages& loaded, const std::vector<std::size_t>& train_all, const TrainParams& params,
                  ModelProvenance provenance, Progress& progress, classifiers::CvResult* cv) {
  params.validate();
  const std::vector<std::size_t> train = loaded.usable_only(train_all);
  std::vector<int> labels;
  labels.reserve(train.size());
  for (std::size_t i : train) labels.push_back(loaded.data.images[i].label);
  const int classes = static_cast<int>(loaded.data.class_names.size());
  provenance.training_images = train.size();
  provenance.skipped_images = train_all.size() - train.size();
  provenance.seed = params.seed;
  provenance.library_version = core::library_version();
  provenance.created = core::utc_timestamp();
  provenance.mirror_training = params.mirror_training;
  provenance.image_size = params.resolution.to_string();
  provenance.augment_scales = params.augment_scales;

  auto t = std::chrono::steady_clock::now();
  // The training matrix: the originals' rows, then (mirror_training) the
  // mirror images' rows in the same order, then the same for each shrunk
  // copy (augment_scales); bag of words encodes them in place so that the
  // classifier's input is never copied (at 60,000 images a copy is 3 GB).
  const std::size_t n = train.size();
  std::vector<ImageView> views;
  for (std::size_t copy = 0; copy <= params.augment_scales.size(); ++copy) {
    views.push_back({copy, false});
    if (params.mirror_training) views.push_back({copy, true});
  }
  RowMatrixXf X_all;
  std::optional<codebook::BowEncoder> bow;
  core::SpatialPact pact;
  if (params.encoder == EncoderKind::bow) {
    codebook::CodebookTrainingParams cp = params.codebook;
    cp.sample.seed = core::derive_seed(params.seed, 1);
    cp.kmeans.seed = core::derive_seed(params.seed, 2);
    cp.sample.dense = loaded.dense;
    codebook::Codebook words = train_codebook_on(
        loaded, codebook_images(train, params.codebook_max_images, core::derive_seed(params.seed, 5)), cp, progress);
    provenance.stage_seconds["codebook"] = core::seconds_since(t);
    t = std::chrono::steady_clock::now();
    bow.emplace(words, params.bow, params.assign);
    X_all.resize(static_cast<Eigen::Index>(views.size() * n), static_cast<Eigen::Index>(bow->dimension()));
    for (std::size_t v = 0; v < views.size(); ++v) bow_features_into(*bow, loaded, train, views[v], X_all, v * n, progress);
  } else {
    pact = train_pact_on(loaded, train, params.pact, progress);
    provenance.stage_seconds["pca"] = core::seconds_since(t);
    t = std::chrono::steady_clock::now();
    const RowMatrixXf originals = pact_features(pact, loaded, train, progress);
    X_all.resize(static_cast<Eigen::Index>(views.size() * n), originals.cols());
    X_all.topRows(static_cast<Eigen::Index>(n)) = originals;
    for (std::size_t v = 1; v < views.size(); ++v) {
      const double factor = views[v].copy == 0 ? 1.0 : params.augment_scales[views[v].copy - 1];
      X_all.middleRows(static_cast<Eigen::Index>(v * n), static_cast<Eigen::Index>(n)) =
          scaled_pact_features(pact, loaded, train, factor, views[v].mirrored, progress);
    }
  }
  const RowsRef X = X_all.topRows(static_cast<Eigen::Index>(n));
  provenance.stage_seconds["encode"] = core::seconds_since(t);
  t = std::chrono::steady_clock::now();

  // Cross-validation on the originals: with the mirror images in the folds,
  // an image's mirror would sit on the other side of the split.
  const classifiers::ClassifierParams cp = resolve_classifier_params(params, X, labels, classes, params.seed, cv, progress);
  if (params.auto_C) {
    provenance.stage_seconds["cross-validation"] = core::seconds_since(t);
    t = std::chrono::steady_clock::now();
  }
  std::vector<int> sample_labels;
  sample_labels.reserve(views.size() * n);
  for (std::size_t v = 0; v < views.size(); ++v) sample_labels.insert(sample_labels.end(), labels.begin(), labels.end());
  classifiers::AnyClassifier classifier = classifiers::AnyClassifier::train(cp, X_all, sample_labels, classes, progress);
  provenance.stage_seconds["classifier"] = core::seconds_since(t);
  const std::vector<int> predicted = classifier.get().predict_all(X);
  provenance.training_accuracy = classifiers::ConfusionMatrix(labels, predicted, classes).mean_per_class_accuracy();

  if (params.encoder == EncoderKind::bow) {
    return Model::bag_of_words(std::move(*bow), std::move(classifier), loaded.data.class_names, std::move(provenance));
  }
  return Model::spatial_pact(std::move(pact), std::move(classifier), loaded.data.class_names, std::move(provenance),
                            loaded.image.resolution);
}

}  // namespace centrist::pipeline
