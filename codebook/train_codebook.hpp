// Training a codebook from images (files or decoded): dense CENTRIST patches of every
// image, a random fraction of each image's valid patches (SPEC 4: one
// quarter of the training patches), k-means (kmeans.hpp).
//
//   CodebookTrainingParams p;                 // 16x16 / 8, l1 128, 1/4, K = 200
//   p.kmeans.kernel = CodebookKernel::hik;
//   KMeansResult r = train_codebook(files, p, progress);   // or decoded gray images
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

#include <opencv2/core.hpp>

#include "codebook/kmeans.hpp"
#include "codebook/patch_set.hpp"
#include "core/dense_grid.hpp"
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

/// Describes `files` and returns the sampled, preprocessed patches (in file
/// order). @throws InputError naming the first file that cannot be read.
PatchSet sample_patches(const std::vector<std::filesystem::path>& files, const PatchSampleParams& params,
                        Progress& progress = no_progress());

/// The same for decoded 8-bit gray images (image i takes the place of file
/// i: the same sample as from files that decode to these images).
/// @throws std::invalid_argument naming the first image smaller than one
///         patch plus the census border.
PatchSet sample_patches(const std::vector<cv::Mat1b>& images, const PatchSampleParams& params,
                        Progress& progress = no_progress());

/// sample_patches then kmeans; the codebook records the dense grid and the
/// preprocessing used.
/// @throws InputError for unreadable images; std::invalid_argument when the
///         images give fewer patches than clusters.
KMeansResult train_codebook(const std::vector<std::filesystem::path>& files, const CodebookTrainingParams& params,
                            Progress& progress = no_progress());

/// The same on decoded 8-bit gray images (the Python bindings' Codebook.train).
/// @throws std::invalid_argument for an image smaller than one patch, or
///         fewer patches than clusters.
KMeansResult train_codebook(const std::vector<cv::Mat1b>& images, const CodebookTrainingParams& params,
                            Progress& progress = no_progress());

}  // namespace centrist::codebook
