// The whole training pipeline, as `centrist train` runs it: encoder
// (codebook or PCA basis) from the training images, their features (and
// their mirror images'), the classifier, and the training accuracy.
//
//   LoadedImages images = load_images(data, load_options_for(params), params.codebook.sample.dense, progress);
//   Model model = train_model(images, train_indices, params, provenance, progress);
//   model.save("scene.cnt");
//
// The encoders see only training images when they are fitted (patch sample
// of the codebook, PCA images). Cost (15-scene, 1500 training images, 2
// cores): a few seconds per stage; see README.md.
#pragma once

#include <cstddef>
#include <vector>

#include "classifiers/cross_validation.hpp"
#include "classifiers/pipeline/loaded_images.hpp"
#include "classifiers/pipeline/model.hpp"
#include "classifiers/pipeline/train_params.hpp"

namespace centrist::pipeline {

/// The whole pipeline on the training images `train` (indices into
/// loaded.data.images; unusable ones are skipped): encoder, features,
/// classifier, and the training accuracy in the provenance. With
/// params.auto_C, C is chosen by cross-validation first (stage
/// "cross-validation" in the provenance's stage_seconds; the chosen value is
/// in the model's classifier parameters) and `cv`, when not null, receives
/// the table. With params.mirror_training the classifier is also trained on
/// the mirror images (bag of words: loaded with LoadOptions::mirrored).
Model train_model(const LoadedImages& loaded, const std::vector<std::size_t>& train, const TrainParams& params,
                  ModelProvenance provenance, Progress& progress = no_progress(), classifiers::CvResult* cv = nullptr);

}  // namespace centrist::pipeline
