#include "classifiers/pipeline/bow_features.hpp"

#include <stdexcept>

#include "codebook/cache_sample_patches.hpp"

namespace centrist::pipeline {

codebook::Codebook train_codebook_on(const LoadedImages& loaded, const std::vector<std::size_t>& images,
                                     const codebook::CodebookTrainingParams& params, Progress& progress) {
  params.validate();
  if (loaded.descriptors.empty()) throw std::invalid_argument("train_codebook_on: images were loaded without descriptors");
  codebook::KMeansResult result =
      codebook::train_codebook_packed(loaded.descriptors, loaded.packed_rows(images), params, progress);
  result.codebook.set_dense_params(params.sample.dense);
  result.codebook.set_resolution(loaded.image.resolution);
  return std::move(result.codebook);
}

RowMatrixXf bow_features(const codebook::BowEncoder& encoder, const LoadedImages& loaded, Progress& progress) {
  return encoder.encode_all(loaded.descriptors, progress);
}

RowMatrixXf bow_features(const codebook::BowEncoder& encoder, const LoadedImages& loaded,
                         const std::vector<std::size_t>& images, Progress& progress) {
  return encoder.encode_images(loaded.descriptors, loaded.packed_rows(images), progress);
}

RowMatrixXf mirrored_bow_features(const codebook::BowEncoder& encoder, const LoadedImages& loaded,
                                  const std::vector<std::size_t>& images, Progress& progress) {
  if (loaded.mirrored_descriptors.image_count() != loaded.descriptors.image_count()) {
    throw std::invalid_argument("mirrored_bow_features: images were loaded without mirror images (LoadOptions::mirrored)");
  }
  return encoder.encode_images(loaded.mirrored_descriptors, loaded.packed_rows(images), progress);
}

}  // namespace centrist::pipeline
