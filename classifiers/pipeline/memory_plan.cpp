#include "classifiers/pipeline/memory_plan.hpp"

#include <algorithm>

#include "classifiers/classifier_choice.hpp"
#include "codebook/bow_pyramid.hpp"
#include "core/errors.hpp"
#include "core/memory.hpp"

namespace centrist::pipeline {
namespace {

constexpr std::uint64_t kNonZeroBins = 75;        // per patch histogram, measured on 15-scene
constexpr std::uint64_t kPatchSetRowBytes = 230;  // a PatchSet row at that density (codebook/patch_set.hpp)
constexpr std::uint64_t kKmeansPatchBytes = 16;   // k-means' label, bound and distance per sampled patch

std::uint64_t mul(std::uint64_t a, std::uint64_t b) { return core::matrix_bytes(a, b, 1); }

std::uint64_t side_or_default(int side) { return side > 0 ? static_cast<std::uint64_t>(side) : 256; }

std::uint64_t patches_per_image(int side, const core::DenseParams& dense) {
  const std::uint64_t h = side_or_default(side), w = h * 4 / 3;
  const auto count = [&](std::uint64_t extent) {
    const auto p = static_cast<std::uint64_t>(dense.patch_size);
    return extent < p ? 1 : (extent - p) / static_cast<std::uint64_t>(std::max(1, dense.step)) + 1;
  };
  return count(w) * count(h);
}

std::size_t feature_dimension(const TrainParams& params) {
  const bool bow = params.encoder == EncoderKind::bow;
  const std::size_t blocks = codebook::bow_dimension(1, bow ? params.bow.levels : params.pact.levels);
  if (bow) return blocks * static_cast<std::size_t>(params.codebook.kmeans.k);
  return blocks * static_cast<std::size_t>(params.pact.components + 2) * (params.pact.sobel ? 2 : 1);
}

void add(MemoryPlan& plan, std::string what, std::uint64_t bytes) {
  if (bytes > 0) plan.items.push_back({std::move(what), bytes});
}

// Bag of words: the stores (in memory up to their budget), one batch read
// back, and the codebook's patch sample with k-means' per-patch state.
void add_bow_inputs(MemoryPlan& plan, const TrainParams& params, const LoadOptions& load, std::size_t n_train,
                    std::size_t n_encoded, int side) {
  const core::DenseParams& dense = params.codebook.sample.dense;
  const std::uint64_t per_image = estimated_image_descriptor_bytes(side, dense);
  const std::uint64_t all = mul(per_image, n_encoded);
  // One store of the images as read, and one per other version (each shrunk
  // copy, the mirror images of each) of the images with views only.
  const std::size_t n_views = load.view_images.empty() ? n_encoded : load.view_images.size();
  const std::uint64_t views = mul(per_image, n_views);
  const std::uint64_t other_stores = (1 + load.copy_scales.size()) * (load.mirrored ? 2 : 1) - 1;
  add(plan, "descriptors kept in memory",
      std::min(all, load.descriptor_memory_bytes) + mul(std::min(views, load.descriptor_memory_bytes), other_stores));
  if (all > load.descriptor_memory_bytes) add(plan, "one batch of descriptors read back", load.batch_bytes);
  const std::size_t sampled = params.codebook_max_images > 0 ? std::min(n_train, params.codebook_max_images) : n_train;
  const auto patches = static_cast<std::uint64_t>(static_cast<double>(mul(patches_per_image(side, dense), sampled)) *
                                                  params.codebook.sample.fraction);
  add(plan, "codebook patch sample of " + std::to_string(sampled) + " images",
      mul(patches, kPatchSetRowBytes + kKmeansPatchBytes));
}

// PACT: the gray images and the census blocks of every image (and mirror).
void add_pact_inputs(MemoryPlan& plan, const TrainParams& params, std::size_t n_encoded, int side) {
  const std::uint64_t h = side_or_default(side), pixels = h * h * 4 / 3;
  add(plan, "gray images", mul(pixels, n_encoded));
  const std::uint64_t blocks = codebook::bow_dimension(1, params.pact.levels) * 256 * sizeof(float);
  add(plan, "PACT block histograms", mul(blocks * (params.pact.sobel ? 2 : 1), mul(n_encoded, params.mirror_training ? 2 : 1)));
}

}  // namespace

std::uint64_t MemoryPlan::total() const {
  std::uint64_t sum = 0;
  for (const MemoryItem& item : items) sum = sum > core::kUnknownMemory - item.bytes ? core::kUnknownMemory : sum + item.bytes;
  return sum;
}

std::string MemoryPlan::describe() const {
  std::vector<MemoryItem> sorted = items;
  std::stable_sort(sorted.begin(), sorted.end(), [](const MemoryItem& a, const MemoryItem& b) { return a.bytes > b.bytes; });
  std::string text;
  for (const MemoryItem& item : sorted) {
    if (!text.empty()) text += ", ";
    text += item.what + " " + core::format_bytes(item.bytes);
  }
  return text;
}

void MemoryPlan::require_within(std::uint64_t limit, std::string_view command, std::string_view advice) const {
  const std::uint64_t needed = total();
  if (needed <= limit) return;
  std::string message(command);
  message += " needs about " + core::format_bytes(needed) + " of memory (" + describe() + ") but the memory limit is " +
             core::format_bytes(limit) + "; " + std::string(advice) + ", or raise --memory-limit";
  throw ResourceError(message, needed, limit);
}

std::uint64_t estimated_image_descriptor_bytes(int side, const core::DenseParams& dense) {
  return mul(patches_per_image(side, dense), 1 + 2 * kNonZeroBins + sizeof(float));
}

MemoryPlan training_memory_plan(const TrainParams& params, const LoadOptions& load, std::size_t n_train,
                                std::size_t n_encoded, int side, std::size_t extra_feature_rows) {
  MemoryPlan plan;
  add(plan, "program", kBaseMemory);
  if (params.encoder == EncoderKind::bow) {
    add_bow_inputs(plan, params, load, n_train, n_encoded, side);
  } else {
    add_pact_inputs(plan, params, n_encoded, side);
  }
  const std::uint64_t row = feature_dimension(params) * sizeof(float);
  const std::uint64_t samples = mul(n_train, params.samples_per_image());
  add(plan, "training matrix of " + std::to_string(samples) + " samples", mul(row, samples));
  add(plan, "other feature vectors", mul(row, extra_feature_rows));
  const classifiers::ClassifierParams classifier = params.classifier_params(feature_dimension(params));
  if (classifiers::needs_gram_matrix(classifier) && !params.auto_classifier) {
    add(plan, "Gram matrix of " + std::to_string(samples) + " training samples", classifiers::gram_matrix_bytes(samples));
  } else if (classifiers::kind_of(classifier) == classifiers::ClassifierKind::hik_linear || params.auto_classifier) {
    // Sparse rows (8 bytes per non-zero, ~1/6 of the dimensions) and their
    // mapped form, which HikLinearSvm caches up to 1 GiB.
    add(plan, "hik-linear training rows", mul(samples, row / 3) + std::min(mul(samples, row), std::uint64_t{1} << 30));
  }
  return plan;
}

void fit_load_options(LoadOptions& load, std::uint64_t memory_limit) {
  load.descriptor_memory_bytes = std::min(LoadOptions::kDefaultDescriptorMemory, memory_limit / 8);
  load.batch_bytes = std::max<std::uint64_t>(std::min(LoadOptions::kDefaultBatchBytes, memory_limit / 16), 1);
}

}  // namespace centrist::pipeline
