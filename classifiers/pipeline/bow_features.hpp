// The bag-of-words steps of the pipeline on loaded images: a codebook from
// the training images' patches, then pyramid vectors of any images.
//
//   Codebook words = train_codebook_on(loaded, train, params.codebook, progress);
//   BowEncoder encoder(words, params.bow, params.assign);
//   RowMatrixXf X = bow_features(encoder, loaded, train, progress);   // one image per row
//
// Cost: see codebook/kmeans.hpp (training) and codebook/bow_encoder.hpp
// (encoding, parallel over images). Memory: rows x K x 31 floats.
#pragma once

#include <cstddef>
#include <vector>

#include "classifiers/pipeline/loaded_images.hpp"
#include "codebook/bow_encoder.hpp"
#include "codebook/train_codebook.hpp"

namespace centrist::pipeline {

/// At most max_images of `images` (all when 0 or fewer): a subset drawn
/// with Rng(seed), in the order of `images` (TrainParams::codebook_max_images).
std::vector<std::size_t> codebook_images(const std::vector<std::size_t>& images, std::size_t max_images,
                                         std::uint64_t seed);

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

/// BoW features of `view` of `images` (the images, their mirror images or
/// their shrunk copies) written into rows first_row, first_row + 1, ... of
/// `out` (sized by the caller), so that every version of the training
/// images is encoded into one training matrix without a copy. Memory: one batch.
/// @throws std::invalid_argument when `out` is too small or `view` was not loaded.
void bow_features_into(const codebook::BowEncoder& encoder, const LoadedImages& loaded,
                       const std::vector<std::size_t>& images, const ImageView& view, RowMatrixXf& out,
                       std::size_t first_row, Progress& progress = no_progress());

/// BoW features of the mirror images of `images` (loaded with LoadOptions::mirrored).
/// @throws std::invalid_argument when the mirror images were not described.
RowMatrixXf mirrored_bow_features(const codebook::BowEncoder& encoder, const LoadedImages& loaded,
                                  const std::vector<std::size_t>& images, Progress& progress = no_progress());

}  // namespace centrist::pipeline
