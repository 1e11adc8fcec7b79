#include "classifiers/pipeline/pact_features.hpp"

#include <stdexcept>
#include <string>

#include <tbb/parallel_for.h>

#include "core/image.hpp"

namespace centrist::pipeline {

core::SpatialPact train_pact_on(const LoadedImages& loaded, const std::vector<std::size_t>& candidates,
                                const core::PactParams& params, Progress& progress) {
  if (loaded.gray.empty()) throw std::invalid_argument("train_pact_on: images were loaded without gray images");
  const std::vector<std::size_t> chosen = core::pca_training_indices(
      loaded.data, loaded.usable_only(candidates), static_cast<std::size_t>(params.pca_images_per_class));
  std::vector<cv::Mat1b> images;
  images.reserve(chosen.size());
  for (std::size_t i : chosen) images.push_back(loaded.gray[i]);
  return core::SpatialPact::train(images, params, progress);
}

RowMatrixXf pact_features(const core::SpatialPact& pact, const LoadedImages& loaded,
                          const std::vector<std::size_t>& images, Progress& progress) {
  std::vector<cv::Mat1b> gray;
  gray.reserve(images.size());
  for (std::size_t i : images) gray.push_back(loaded.gray.at(i));
  return pact.describe_all(gray, progress);
}

RowMatrixXf mirrored_pact_features(const core::SpatialPact& pact, const LoadedImages& loaded,
                                   const std::vector<std::size_t>& images, Progress& progress) {
  return scaled_pact_features(pact, loaded, images, 1.0, true, progress);  // factor 1: the images themselves
}

RowMatrixXf scaled_pact_features(const core::SpatialPact& pact, const LoadedImages& loaded,
                                 const std::vector<std::size_t>& images, double factor, bool mirrored,
                                 Progress& progress) {
  std::vector<cv::Mat1b> gray(images.size());
  tbb::parallel_for(std::size_t{0}, images.size(), [&](std::size_t k) {
    const cv::Mat1b copy = core::scaled_copy(loaded.gray.at(images[k]), factor, loaded.image.min_side);
    gray[k] = mirrored ? core::mirror_image(copy) : copy;
  });
  return pact.describe_all(gray, progress);
}

PactBlockCache pact_block_cache(const LoadedImages& loaded, int levels, bool sobel, bool mirrored, Progress& progress) {
  if (loaded.gray.empty()) throw std::invalid_argument("pact_block_cache: images were loaded without gray images");
  PactBlockCache cache;
  cache.levels = levels;
  cache.sobel = sobel;
  const std::size_t n = loaded.gray.size();
  cache.original.resize(n);
  if (mirrored) cache.mirrored.resize(n);
  ProgressTask task(progress, "PACT: blocks of every image", n);
  tbb::parallel_for(std::size_t{0}, n, [&](std::size_t i) {
    if (loaded.usable[i]) {
      cache.original[i] = core::pact_image_blocks(loaded.gray[i], levels, sobel);
      if (mirrored) cache.mirrored[i] = core::pact_image_blocks(core::mirror_image(loaded.gray[i]), levels, sobel);
    }
    task.advance();
  });
  return cache;
}

namespace {

void check_cache(const PactBlockCache& cache, const core::PactParams& params, const char* where) {
  if (cache.levels != params.levels || (params.sobel && !cache.sobel)) {
    throw std::invalid_argument(std::string(where) + ": the block cache is for L = " + std::to_string(cache.levels) +
                                (cache.sobel ? " with Sobel" : "") + ", the encoder for L = " +
                                std::to_string(params.levels) + (params.sobel ? " with Sobel" : ""));
  }
}

}  // namespace

core::SpatialPact train_pact_on(const PactBlockCache& cache, const LoadedImages& loaded,
                                const std::vector<std::size_t>& candidates, const core::PactParams& params,
                                Progress& progress) {
  check_cache(cache, params, "train_pact_on");
  const std::vector<std::size_t> chosen = core::pca_training_indices(
      loaded.data, loaded.usable_only(candidates), static_cast<std::size_t>(params.pca_images_per_class));
  std::vector<const core::PactImageBlocks*> blocks;
  blocks.reserve(chosen.size());
  for (std::size_t i : chosen) blocks.push_back(&cache.original.at(i));
  return core::SpatialPact::train_from_blocks(blocks, params, progress);
}

RowMatrixXf pact_features(const core::SpatialPact& pact, const PactBlockCache& cache,
                          const std::vector<std::size_t>& images, bool mirrored, Progress& progress) {
  check_cache(cache, pact.params(), "pact_features");
  if (mirrored && cache.mirrored.size() != cache.original.size()) {
    throw std::invalid_argument("pact_features: the block cache has no mirror images");
  }
  const std::vector<core::PactImageBlocks>& source = mirrored ? cache.mirrored : cache.original;
  std::vector<const core::PactImageBlocks*> blocks;
  blocks.reserve(images.size());
  for (std::size_t i : images) blocks.push_back(&source.at(i));
  return pact.describe_all_blocks(blocks, progress);
}

}  // namespace centrist::pipeline
