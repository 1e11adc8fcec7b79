// The spatial PACT steps of the pipeline on loaded gray images: a PCA basis
// from the training images, then PACT vectors of any images; and a cache of
// every image's blocks, which do not change from split to split.
//
//   SpatialPact pact = train_pact_on(loaded, train, params.pact, progress);
//   RowMatrixXf X = pact_features(pact, loaded, train, progress);
//   PactBlockCache cache = pact_block_cache(loaded, 2, false, true, progress);   // experiment
//   RowMatrixXf Y = pact_features(pact, cache, test, false, progress);            // same values
#pragma once

#include <cstddef>
#include <vector>

#include "classifiers/pipeline/loaded_images.hpp"
#include "core/spatial_pact.hpp"

namespace centrist::pipeline {

/// PCA basis on the first pact.pca_images_per_class of `candidates` per class.
core::SpatialPact train_pact_on(const LoadedImages& loaded, const std::vector<std::size_t>& candidates,
                                const core::PactParams& params, Progress& progress = no_progress());

/// PACT features of `images` (indices into loaded.data.images), one per row.
RowMatrixXf pact_features(const core::SpatialPact& pact, const LoadedImages& loaded,
                          const std::vector<std::size_t>& images, Progress& progress = no_progress());

/// PACT features of copies of `images` shrunk by `factor` in (0, 1]
/// (core::scaled_copy, no smaller than loaded.image.min_side; 1: the images
/// themselves), or of their mirror images with `mirrored`: multi-scale training (TrainParams::augment_scales), the copies
/// made on the fly from the gray images.
RowMatrixXf scaled_pact_features(const core::SpatialPact& pact, const LoadedImages& loaded,
                                 const std::vector<std::size_t>& images, double factor, bool mirrored,
                                 Progress& progress = no_progress());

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

}  // namespace centrist::pipeline
