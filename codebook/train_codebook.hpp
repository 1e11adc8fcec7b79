// Training a codebook from image files: dense CENTRIST patches of every
// image, a random fraction of each image's valid patches (SPEC 4: one
// quarter of the training patches), k-means (kmeans.hpp).
//
//   CodebookTrainingParams p;                 // 16x16 / 8, sqrt 128, 1/4, K = 200
//   p.kmeans.kernel = CodebookKernel::hik;
//   KMeansResult r = train_codebook(files, p, progress);
//   r.codebook.save("words.cnt");
//
// Images are described in parallel (one task per image); each keeps
// round(fraction * valid patches) patches chosen with its own random stream
// (derive_seed(seed, index in `files`)), so the sample does not depend on
// the number of threads. Memory: the sampled patches in sparse form (~230
// bytes each; 340k patches for 1500 15-scene images: ~80 MB) plus one
// image's descriptors per thread.
#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

#include "codebook/kmeans.hpp"
#include "codebook/patch_set.hpp"
#include "core/collective.hpp"
#include "core/dense_grid.hpp"
#include "core/image_input.hpp"
#include "core/progress.hpp"

namespace centrist::codebook {

struct PatchSampleParams {
  core::DenseParams dense;   ///< 16x16 patches every 8 px (Wu & Rehg IV-E)
  PatchParams patch;         ///< preprocessing (libHIK defaults)
  double fraction = 0.25;    ///< of each image's valid patches (SPEC 4: one quarter)
  std::uint64_t seed = 0;
  /// @throws std::invalid_argument unless 0 < fraction <= 1 (and the nested params are valid).
  void validate() const;
};

struct CodebookTrainingParams {
  PatchSampleParams sample;
  KMeansParams kmeans;
  void validate() const;
};

/// The sample of one image: round(fraction * kept patches) of its
/// preprocessed patches, drawn by a partial Fisher-Yates shuffle with the
/// stream derive_seed(params.seed, stream), kept in grid order. Every
/// sampler (from files, from packed descriptors) uses this one rule.
PatchSet sample_image_patches(const core::DenseDescriptors& d, const PatchSampleParams& params, std::uint64_t stream);

/// The patch sets one after another (the parts are emptied).
PatchSet concatenate_patch_sets(std::vector<PatchSet>& parts);

/// Reads `files` at the working resolution `resolution` (core::read_image)
/// and returns the sampled, preprocessed patches (in file order).
/// @param failures receives the files that cannot be used (ascending); when
///        null, the first of them is thrown as an InputError instead.
PatchSet sample_patches(const std::vector<std::filesystem::path>& files, const PatchSampleParams& params,
                        const core::WorkingResolution& resolution = {}, Progress& progress = no_progress(),
                        std::vector<core::ImageFailure>* failures = nullptr);

/// sample_patches at resolution.resolve(files), then kmeans; the codebook
/// records the working resolution, the dense grid and the preprocessing.
/// Over several ranks (`world`), each samples its block of the files
/// (core::shard_of), the samples are gathered on every rank in file order
/// (the one-process sample) and k-means shares the assignment step; every
/// rank returns the one-process result, and `failures` lists every rank's.
/// @throws InputError for unreadable images (unless `failures` collects
///         them); std::invalid_argument when the images give fewer patches
///         than clusters.
KMeansResult train_codebook(const std::vector<std::filesystem::path>& files, const CodebookTrainingParams& params,
                            const core::ResolutionChoice& resolution = {}, Progress& progress = no_progress(),
                            std::vector<core::ImageFailure>* failures = nullptr,
                            core::Collective& world = core::single_process());

/// sample_patches for decoded images in memory (any type core::prepare_image
/// takes; image i stands where file i would, so the sample is the one of
/// files that decode to these images).
/// @throws InputError naming the first unusable image ("image <i>", as
///         pipeline::load_images names them).
PatchSet sample_patches(const std::vector<cv::Mat>& images, const PatchSampleParams& params,
                        const core::WorkingResolution& resolution = {}, Progress& progress = no_progress());

/// train_codebook for decoded images in memory (the Python bindings'
/// Codebook.train); automatic resolution: the median of their sizes.
/// @throws InputError as sample_patches; std::invalid_argument as above.
KMeansResult train_codebook(const std::vector<cv::Mat>& images, const CodebookTrainingParams& params,
                            const core::ResolutionChoice& resolution = {}, Progress& progress = no_progress());

}  // namespace centrist::codebook
