// Everything `centrist train` (and each configuration of `centrist
// experiment`) can be told, with the paper's defaults and our measured
// choices where the paper leaves room, and how the classifier's parameters
// follow from them.
//
//   TrainParams params;                       // bag of words, K = 200, HIK SVM
//   params.encoder = EncoderKind::pact;       // spatial PACT, RBF SVM (8, 2^-7)
//   params.validate();
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "classifiers/any_classifier.hpp"
#include "classifiers/classifier_choice.hpp"
#include "classifiers/cross_validation.hpp"
#include "classifiers/pipeline/encoder_kind.hpp"
#include "codebook/bow_encoder.hpp"
#include "codebook/train_codebook.hpp"
#include "core/image_input.hpp"
#include "core/progress.hpp"
#include "core/spatial_pact.hpp"
#include "kernels/matrix.hpp"

namespace centrist::pipeline {

using kernels::RowMatrixXf;
using kernels::RowsRef;

struct TrainParams {
  EncoderKind encoder = EncoderKind::bow;
  codebook::CodebookTrainingParams codebook;  ///< 16x16 / 8 px patches, 1/4 sampled, K = 200
  codebook::BowParams bow;                    ///< level 2 pyramid (31 blocks)
  codebook::AssignOptions assign;             ///< exact nearest codeword
  core::PactParams pact;                      ///< L = 2, 40 components
  /// The classifier; unset: HIK SVM (one-vs-rest) for bag of words, RBF SVM
  /// (8, 2^-7, one-vs-one as LIBSVM, the paper's tool) for PACT.
  std::optional<classifiers::ClassifierParams> classifier;
  std::uint64_t seed = 0;
  /// The working resolution every image is brought to (training images,
  /// and later the images the model predicts): by default the median size
  /// of the training images (core/working_resolution.hpp). Stored in the model.
  core::ResolutionChoice resolution;
  /// Train the classifier on every training image and on its left-right
  /// mirror image (scene categories do not change under a horizontal flip,
  /// so this doubles the training set for free). The encoder (codebook
  /// sample, PCA images) still sees the originals only, and cross-validation
  /// (auto_C) runs on the originals so that an image and its mirror are
  /// never on both sides of a fold. Not in the paper; the evidence is in
  /// docs/experiments.md. Bag of words needs LoadOptions::mirrored.
  bool mirror_training = true;
  /// Multi-scale training: the classifier also trains on copies of every
  /// training image shrunk by each factor (in (0, 1), area interpolation,
  /// core::scaled_copy of the image at the working resolution), and on their
  /// mirror images with mirror_training, so that it has seen smaller photos
  /// of each scene: 0.5, 0.7, 0.85 (chosen on a validation split inside
  /// 15-scene's training images) lift half-size test images from 44 % to 73 %
  /// (bag of words) and from 52 % to 82 % (PACT + Sobel), at about one point
  /// at 1x and four times the classifier's training set (docs/robustness.md).
  /// The encoder and cross-validation see the originals only. Empty (the
  /// default): off.
  std::vector<double> augment_scales;
  /// Training samples per usable training image: 1 + augment_scales, twice with mirror_training.
  std::size_t samples_per_image() const noexcept {
    return (1 + augment_scales.size()) * (mirror_training ? 2 : 1);
  }
  /// RBF only: scale gamma with the feature length, gamma = 2^-7 * 1302 / d.
  /// The paper's 2^-7 was chosen for the 1302-dimensional L = 2 PACT vector;
  /// on [-1, 1]-scaled features ||x - y||^2 grows with d, so the same gamma
  /// is far too wide for L = 0 (42 dims) and too narrow with Sobel (2604)
  /// (docs/pact.md). Off when --gamma is given.
  bool rbf_gamma_per_dimension = true;
  /// Choose the classifier's C (and, for the RBF SVM, gamma around the rule
  /// above) by cross-validation on the training features before the final
  /// training (classifiers/cross_validation.hpp; `--C auto`). Off: the fixed
  /// defaults. The folds' seed is derived from `seed` (cv.seed is not used).
  bool auto_C = false;
  classifiers::CvParams cv;  ///< 5 folds, the classifier's default grid
  /// `--classifier auto`: train the classifier above (or the encoder's
  /// default) when its Gram matrix fits memory_limit_bytes, else its
  /// linear-time counterpart (classifiers/classifier_choice.hpp: hik-linear
  /// for bag of words, the linear SVM for PACT). Without it, an exact kernel
  /// SVM whose Gram matrix exceeds the limit is an error that says so.
  bool auto_classifier = false;
  /// Memory limit of the classifier choice, in bytes; 0: what the process
  /// can still allocate (core::available_memory_bytes()).
  std::uint64_t memory_limit_bytes = 0;
  /// Bag of words: the codebook is trained on the patches of at most this
  /// many training images (a subset drawn with derive_seed(seed, 5), kept in
  /// list order; 0: all). k-means time and its sample's memory grow with the
  /// sample, and 1500 images (15-scene's training set, 360k patches for 200
  /// words) already give ~1800 patches per word. A bound on cost, not a
  /// cross-validated choice: no 15-scene run reaches it (1500 training
  /// images), so no 15-scene result depends on it; it keeps 60,000 training
  /// images from needing a 3.3 GB sample.
  std::size_t codebook_max_images = 3000;
  /// @throws std::invalid_argument for invalid nested params, or auto_C with
  ///         the nearest-neighbour classifier (no C).
  void validate() const;
  /// The classifier parameters for features of `dimension` values (0: as set).
  classifiers::ClassifierParams classifier_params(std::size_t dimension = 0) const;
};

/// The default classifier of an encoder (see TrainParams::classifier).
classifiers::ClassifierParams default_classifier(EncoderKind encoder);
/// A classifier of `kind` as our protocol sets it: the library's defaults
/// (the paper's) but for 1-NN, whose features are scaled to [-1, 1].
classifiers::ClassifierParams protocol_classifier(classifiers::ClassifierKind kind);

/// The classifier parameters for the training features X (labels 0..num_classes-1):
/// params.classifier_params(X.cols()), chosen or checked against the memory
/// limit for the training set (X's rows x params.samples_per_image():
/// classifiers::classifier_for_memory), then, when params.auto_C, the
/// cross-validated choice with folds from derive_seed(seed, 3) (`cv`, when
/// not null, receives the table). `seed`: the run's seed (params.seed for
/// one model, the split's seed in an experiment).
classifiers::ClassifierParams resolve_classifier_params(const TrainParams& params, const RowsRef& X,
                                                        const std::vector<int>& labels, int num_classes,
                                                        std::uint64_t seed, classifiers::CvResult* cv = nullptr,
                                                        Progress& progress = no_progress());

}  // namespace centrist::pipeline
