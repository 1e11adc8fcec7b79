// Codebook training from descriptors already in memory: the experiment
// describes every image once (PackedDescriptors, DescriptorCache) and trains
// each split's codebook from its training images without decoding them
// again. The sample is exactly the one train_codebook.hpp draws from the
// image files (per image, round(fraction * valid patches) patches chosen with
// the stream derive_seed(seed, position of the image in the list), kept in
// grid order), so both paths give the same codebook.
//
//   PackedDescriptors all = cache.describe(files, dense).descriptors;
//   KMeansResult r = train_codebook_packed(all, split.train, params, progress);
//   RowMatrixXf features = BowEncoder(r.codebook).encode_all(all, progress);
//
// Cost: O(sum of the images' patches x 256) to unpack and preprocess, in
// parallel (one task per image), plus k-means. Memory: the sample (~230
// bytes per patch) plus one unpacked image per thread.
#pragma once

#include <cstddef>
#include <vector>

#include "codebook/cache_packed_descriptors.hpp"
#include "codebook/descriptor_store.hpp"
#include "codebook/kmeans.hpp"
#include "codebook/patch_set.hpp"
#include "codebook/train_codebook.hpp"
#include "core/progress.hpp"

namespace centrist::codebook {

/// The patches sample_patches(files, params) would give for the files of
/// `images` (indices into `set`, in this order).
/// @throws std::invalid_argument for invalid params, an index out of range,
///         or images described with another grid than params.dense.
PatchSet sample_packed_patches(const PackedDescriptors& set, const std::vector<std::size_t>& images,
                               const PatchSampleParams& params, Progress& progress = no_progress());

/// sample_packed_patches then kmeans, as train_codebook does for files.
/// @throws std::invalid_argument as above, or when the images give fewer
///         usable patches than codewords.
KMeansResult train_codebook_packed(const PackedDescriptors& set, const std::vector<std::size_t>& images,
                                   const CodebookTrainingParams& params, Progress& progress = no_progress());

/// sample_packed_patches for the images `images` of a store (possibly on
/// disk), read in batches of at most batch_bytes: the same patches.
/// Memory: the sample plus one batch.
/// @throws as sample_packed_patches; InputError when the store's file cannot be read.
PatchSet sample_stored_patches(const DescriptorStore& store, const std::vector<std::size_t>& images,
                               const PatchSampleParams& params, std::uint64_t batch_bytes,
                               Progress& progress = no_progress());

/// sample_stored_patches then kmeans: the codebook train_codebook_packed gives.
KMeansResult train_codebook_stored(const DescriptorStore& store, const std::vector<std::size_t>& images,
                                   const CodebookTrainingParams& params, std::uint64_t batch_bytes,
                                   Progress& progress = no_progress());

}  // namespace centrist::codebook
