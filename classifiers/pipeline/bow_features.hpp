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

}  // namespace centrist::pipeline
