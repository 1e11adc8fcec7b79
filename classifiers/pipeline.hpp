// The training pipeline, in steps that `centrist train` (one model from a
// dataset) and `centrist experiment` (many splits and configurations) share:
//
//   LoadedImages images = load_images(data, {.descriptors = true, .gray = true}, dense, progress);
//   TrainParams params;                                        // bag of words, K = 200, HIK SVM
//   Model model = train_model(images, train_indices, params, provenance, progress);
//
// Images are decoded and described once (LoadedImages) and reused by every
// step. The encoders see only training images when they are fitted (patch
// sample of the codebook, PCA images); encoding then covers whatever images
// the caller asks for.
//
// Cost (15-scene, 2 cores): loading and describing 4485 images ~2 s; one
// bag-of-words split (codebook on 1/4 of 1500 images' patches, encoding of
// all images, 15 one-vs-rest HIK SVMs) a few seconds — see README.md.
// Memory: the packed descriptors (~0.65 GB for 15-scene), the gray images
// when PACT is used (~0.3 GB), and the feature matrices.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "classifiers/any_classifier.hpp"
#include "classifiers/classifier_choice.hpp"
#include "classifiers/cross_validation.hpp"
#include "classifiers/model.hpp"
#include "codebook/bow_encoder.hpp"
#include "codebook/cache_packed_descriptors.hpp"
#include "codebook/train_codebook.hpp"
#include "core/dataset.hpp"
#include "core/progress.hpp"
#include "core/spatial_pact.hpp"

namespace centrist {

using kernels::RowMatrixXf;
using kernels::RowsRef;

/// Everything `train` can be told. Defaults: the paper's settings, with the
/// choices that measured best on 15-scene where the paper leaves room
/// (docs/accuracy.md).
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
  /// Train the classifier on every training image and on its left-right
  /// mirror image (scene categories do not change under a horizontal flip,
  /// so this doubles the training set for free). The encoder (codebook
  /// sample, PCA images) still sees the originals only, and cross-validation
  /// (auto_C) runs on the originals so that an image and its mirror are
  /// never on both sides of a fold. Measured on 15-scene, 5 splits
  /// (docs/experiments.md): spatial PACT L = 2 82.75 -> 84.29, with Sobel
  /// 84.47 -> 86.08, L = 0 72.51 -> 73.38; bag of words +0.7. Not in the
  /// paper. Bag of words needs LoadOptions::mirrored.
  bool mirror_training = true;
  /// RBF only: scale gamma with the feature length, gamma = 2^-7 * 1302 / d.
  /// The paper's 2^-7 was chosen for the 1302-dimensional L = 2 PACT vector;
  /// on [-1, 1]-scaled features ||x - y||^2 grows with d, so the same gamma
  /// is far too wide for L = 0 (42 dims) and too narrow with Sobel (2604):
  /// measured on 15-scene, L = 0 goes from 63% to 73% and Sobel from 82.5%
  /// to 84.4% (docs/pact.md). Off when --gamma is given.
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
  /// @throws std::invalid_argument for invalid nested params, or auto_C with
  ///         the nearest-neighbour classifier (no C).
  void validate() const;
  /// The classifier parameters for features of `dimension` values (0: as set).
  classifiers::ClassifierParams classifier_params(std::size_t dimension = 0) const;
};

/// The classifier parameters for the training features X (labels 0..num_classes-1):
/// params.classifier_params(X.cols()), chosen or checked against the memory
/// limit for the training set (X's rows, twice with mirror_training:
/// classifiers::classifier_for_memory), then, when params.auto_C, the
/// cross-validated choice with folds from derive_seed(seed, 3) (`cv`, when
/// not null, receives the table). `seed`: the run's seed (params.seed for
/// one model, the split's seed in an experiment).
classifiers::ClassifierParams resolve_classifier_params(const TrainParams& params, const RowsRef& X,
                                                        const std::vector<int>& labels, int num_classes,
                                                        std::uint64_t seed, classifiers::CvResult* cv = nullptr,
                                                        Progress& progress = no_progress());

/// The default classifier of an encoder (see TrainParams::classifier).
classifiers::ClassifierParams default_classifier(EncoderKind encoder);

struct LoadOptions {
  bool descriptors = true;  ///< dense CENTRIST (bag of words)
  bool gray = false;        ///< the gray images (spatial PACT)
  /// Also describe every image's left-right mirror image
  /// (LoadedImages::mirrored_descriptors; with `descriptors` only), for
  /// TrainParams::mirror_training with bag of words. Doubles the
  /// descriptors' memory and describe time. On by default, as
  /// mirror_training is.
  bool mirrored = true;
  /// Images smaller than this are unusable (reported, left out).
  int min_side = 18;
};

/// What `train` / `experiment` must load for `params` (one encoder), with
/// the smallest usable image side of that encoder.
LoadOptions load_options_for(const TrainParams& params);

/// The images of a dataset, decoded and described once.
struct LoadedImages {
  core::Dataset data;
  /// usable[i]: image i of data.images was read (and described).
  std::vector<bool> usable;
  /// One line per unusable image: file and problem.
  std::vector<std::string> failures;
  core::DenseParams dense;
  /// Descriptors of the usable images; packed_index[i] is image i's index
  /// in `descriptors` (only valid when usable[i]).
  codebook::PackedDescriptors descriptors;
  std::vector<std::size_t> packed_index;
  /// Descriptors of the mirror images (same packing as `descriptors`), when
  /// loaded with LoadOptions::mirrored; empty otherwise.
  codebook::PackedDescriptors mirrored_descriptors;
  /// Gray images (empty Mat for unusable ones), when asked for.
  std::vector<cv::Mat1b> gray;
  std::size_t usable_count() const;
  /// The usable subset of `indices`.
  std::vector<std::size_t> usable_only(const std::vector<std::size_t>& indices) const;
  /// packed_index of each of `images` (usable images only): their indices in `descriptors`.
  std::vector<std::size_t> packed_rows(const std::vector<std::size_t>& images) const;
};

/// Loads and describes every image of `data` in parallel. Unreadable images
/// are recorded in `failures`, not thrown.
/// @throws InputError naming the class folder when a class has no usable image.
LoadedImages load_images(const core::Dataset& data, const LoadOptions& options, const core::DenseParams& dense,
                         Progress& progress = no_progress());

/// Codebook from the patches of the training images `images` (indices into
/// loaded.data.images, all usable): a fraction of each image's kept patches,
/// sampled with a per-image random stream, then k-means.
/// @throws std::invalid_argument when the images give fewer patches than words.
codebook::Codebook train_codebook_on(const LoadedImages& loaded, const std::vector<std::size_t>& images,
                                     const codebook::CodebookTrainingParams& params, Progress& progress = no_progress());

/// Encodes the usable images (rows in loaded.packed order: row packed_index[i]).
RowMatrixXf bow_features(const codebook::BowEncoder& encoder, const LoadedImages& loaded,
                         Progress& progress = no_progress());

/// BoW features of `images` (indices into loaded.data.images, usable), one
/// per row, encoding only those images.
RowMatrixXf bow_features(const codebook::BowEncoder& encoder, const LoadedImages& loaded,
                         const std::vector<std::size_t>& images, Progress& progress = no_progress());

/// BoW features of the mirror images of `images` (loaded with LoadOptions::mirrored).
/// @throws std::invalid_argument when the mirror images were not described.
RowMatrixXf mirrored_bow_features(const codebook::BowEncoder& encoder, const LoadedImages& loaded,
                                  const std::vector<std::size_t>& images, Progress& progress = no_progress());

/// PCA basis on the first pact.pca_images_per_class of `candidates` per class.
core::SpatialPact train_pact_on(const LoadedImages& loaded, const std::vector<std::size_t>& candidates,
                                const core::PactParams& params, Progress& progress = no_progress());

/// PACT features of `images` (indices into loaded.data.images), one per row.
RowMatrixXf pact_features(const core::SpatialPact& pact, const LoadedImages& loaded,
                          const std::vector<std::size_t>& images, Progress& progress = no_progress());

/// PACT features of the mirror images of `images` (flipped on the fly).
RowMatrixXf mirrored_pact_features(const core::SpatialPact& pact, const LoadedImages& loaded,
                                   const std::vector<std::size_t>& images, Progress& progress = no_progress());

/// The PACT blocks (core::pact_image_blocks) of every usable image and, with
/// `mirrored`, of its mirror image, computed once and reused by every split
/// of an experiment: the PCA basis changes with the split, the blocks do
/// not. Memory: about 32 KB per image per channel and orientation for L = 2
/// (565 MB for 15-scene with Sobel and mirror images).
struct PactBlockCache {
  int levels = 2;
  bool sobel = false;
  std::vector<core::PactImageBlocks> original;  ///< per image of loaded.data (empty for unusable ones)
  std::vector<core::PactImageBlocks> mirrored;  ///< the same for the mirror images (empty without)
};

/// @throws std::invalid_argument when the images were loaded without gray images.
PactBlockCache pact_block_cache(const LoadedImages& loaded, int levels, bool sobel, bool mirrored,
                                Progress& progress = no_progress());

/// train_pact_on from cached blocks: the same basis.
/// @throws std::invalid_argument when the cache does not fit params (levels, Sobel).
core::SpatialPact train_pact_on(const PactBlockCache& cache, const LoadedImages& loaded,
                                const std::vector<std::size_t>& candidates, const core::PactParams& params,
                                Progress& progress = no_progress());

/// pact_features (mirrored: mirrored_pact_features) from cached blocks: the same features.
/// @throws std::invalid_argument when the cache does not fit the encoder or lacks the mirror images.
RowMatrixXf pact_features(const core::SpatialPact& pact, const PactBlockCache& cache,
                          const std::vector<std::size_t>& images, bool mirrored, Progress& progress = no_progress());

/// [top; bottom]: the rows of `top`, then those of `bottom` (same width).
RowMatrixXf stack_rows(const RowMatrixXf& top, const RowMatrixXf& bottom);

/// `labels` followed by `labels` again: the labels of stack_rows(X, X_mirrored).
std::vector<int> twice(const std::vector<int>& labels);

/// Rows `rows` of X, in that order.
RowMatrixXf select_rows(const RowMatrixXf& X, const std::vector<std::size_t>& rows);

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

/// Current UTC time as ISO 8601 (for provenance).
std::string utc_timestamp();

}  // namespace centrist
