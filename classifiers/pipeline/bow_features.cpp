#include "classifiers/pipeline/bow_features.hpp"

#include <algorithm>
#include <stdexcept>

#include "codebook/cache_sample_patches.hpp"
#include "core/random.hpp"

namespace centrist::pipeline {

std::vector<std::size_t> codebook_images(const std::vector<std::size_t>& images, std::size_t max_images,
                                         std::uint64_t seed) {
  if (max_images == 0 || images.size() <= max_images) return images;
  std::vector<std::size_t> order(images.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  core::Rng rng(seed);
  rng.shuffle(order);
  order.resize(max_images);
  std::sort(order.begin(), order.end());
  std::vector<std::size_t> kept;
  kept.reserve(max_images);
  for (std::size_t k : order) kept.push_back(images[k]);
  return kept;
}

codebook::Codebook train_codebook_on(const LoadedImages& loaded, const std::vector<std::size_t>& images,
                                     const codebook::CodebookTrainingParams& params, Progress& progress) {
  params.validate();
  if (loaded.descriptors.empty()) throw std::invalid_argument("train_codebook_on: images were loaded without descriptors");
  codebook::KMeansResult result =
      codebook::train_codebook_stored(loaded.descriptors, loaded.packed_rows(images), params, loaded.batch_bytes,
                                      progress);
  result.codebook.set_dense_params(params.sample.dense);
  result.codebook.set_resolution(loaded.image.resolution);
  return std::move(result.codebook);
}

RowMatrixXf bow_features(const codebook::BowEncoder& encoder, const LoadedImages& loaded, Progress& progress) {
  std::vector<std::size_t> all(loaded.descriptors.image_count());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  return encoder.encode_stored(loaded.descriptors, all, loaded.batch_bytes, progress);
}

RowMatrixXf bow_features(const codebook::BowEncoder& encoder, const LoadedImages& loaded,
                         const std::vector<std::size_t>& images, Progress& progress) {
  return encoder.encode_stored(loaded.descriptors, loaded.packed_rows(images), loaded.batch_bytes, progress);
}

void bow_features_into(const codebook::BowEncoder& encoder, const LoadedImages& loaded,
                       const std::vector<std::size_t>& images, const ImageView& view, RowMatrixXf& out,
                       std::size_t first_row, Progress& progress) {
  const codebook::DescriptorStore& store = loaded.store(view);
  if (first_row + images.size() > static_cast<std::size_t>(out.rows()) ||
      static_cast<std::size_t>(out.cols()) != encoder.dimension()) {
    throw std::invalid_argument("bow_features_into: " + std::to_string(images.size()) + " rows from row " +
                                std::to_string(first_row) + " do not fit a " + std::to_string(out.rows()) + " x " +
                                std::to_string(out.cols()) + " matrix");
  }
  encoder.encode_stored_batches(store, loaded.rows(view, images), loaded.batch_bytes,
                                [&](const RowMatrixXf& rows, std::size_t first) {
                                  out.middleRows(static_cast<Eigen::Index>(first_row + first), rows.rows()) = rows;
                                }, progress);
}

RowMatrixXf mirrored_bow_features(const codebook::BowEncoder& encoder, const LoadedImages& loaded,
                                  const std::vector<std::size_t>& images, Progress& progress) {
  return encoder.encode_stored(loaded.store({0, true}), loaded.rows({0, true}, images), loaded.batch_bytes, progress);
}

}  // namespace centrist::pipeline
