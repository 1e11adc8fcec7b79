#include "codebook/cache_sample_patches.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include "core/random.hpp"

namespace centrist::codebook {

namespace {

void check_grid(const PackedImageInfo& info, std::size_t i, const PatchSampleParams& params) {
  const bool single = info.grid_cols * info.grid_rows == 1;
  if (info.patch_size != params.dense.patch_size || (!single && info.step != params.dense.step)) {
    throw std::invalid_argument("sample_packed_patches: image " + std::to_string(i) + " was described with " +
                                std::to_string(info.patch_size) + "x" + std::to_string(info.patch_size) +
                                " patches every " + std::to_string(info.step) + " px, the sample asks for " +
                                std::to_string(params.dense.patch_size) + " every " +
                                std::to_string(params.dense.step));
  }
}

// Every index is in `set` (a PackedDescriptors or a DescriptorStore) and
// described with the sample's grid.
template <typename Set>
void check_images(const Set& set, const std::vector<std::size_t>& images, const PatchSampleParams& params,
                  const char* who) {
  for (const std::size_t i : images) {
    if (i >= set.image_count()) {
      throw std::invalid_argument(std::string(who) + ": image " + std::to_string(i) + " of a set of " +
                                  std::to_string(set.image_count()));
    }
    check_grid(set.image(i), i, params);
  }
}

// The samples of set images `rows`, the first at list position `first`.
std::vector<PatchSet> sample_rows(const PackedDescriptors& set, const std::vector<std::size_t>& rows,
                                  const PatchSampleParams& params, std::size_t first, ProgressTask& task) {
  std::vector<PatchSet> per_image(rows.size());
  tbb::enumerable_thread_specific<core::DenseDescriptors> scratch;
  tbb::parallel_for(std::size_t{0}, rows.size(), [&](std::size_t f) {
    core::DenseDescriptors& d = scratch.local();
    set.unpack(rows[f], d);
    per_image[f] = sample_image_patches(d, params, first + f);
    task.advance();
  });
  return per_image;
}

}  // namespace

PatchSet sample_packed_patches(const PackedDescriptors& set, const std::vector<std::size_t>& images,
                               const PatchSampleParams& params, Progress& progress) {
  params.validate();
  check_images(set, images, params, "sample_packed_patches");
  ProgressTask task(progress, "sampling patches", images.size());
  std::vector<PatchSet> per_image = sample_rows(set, images, params, 0, task);
  return concatenate_patch_sets(per_image);
}

PatchSet sample_stored_patches(const DescriptorStore& store, const std::vector<std::size_t>& images,
                               const PatchSampleParams& params, std::uint64_t batch_bytes, Progress& progress) {
  params.validate();
  check_images(store, images, params, "sample_stored_patches");
  ProgressTask task(progress, "sampling patches", images.size());
  std::vector<PatchSet> per_image;
  per_image.reserve(images.size());
  store.for_each_batch(images, batch_bytes, [&](const PackedDescriptors& set, const std::vector<std::size_t>& rows,
                                                std::size_t first) {
    for (PatchSet& p : sample_rows(set, rows, params, first, task)) per_image.push_back(std::move(p));
  });
  return concatenate_patch_sets(per_image);
}

namespace {

KMeansResult train_on_sample(const PatchSet& patches, const CodebookTrainingParams& params, Progress& progress) {
  if (patches.size() < static_cast<std::size_t>(params.kmeans.k)) {
    throw std::invalid_argument("train_codebook_packed: the images gave " + std::to_string(patches.size()) +
                                " usable patches, fewer than the " + std::to_string(params.kmeans.k) +
                                " codewords asked for");
  }
  KMeansResult r = kmeans(patches, params.kmeans, params.sample.patch, progress);
  r.codebook.set_dense_params(params.sample.dense);
  return r;
}

}  // namespace

KMeansResult train_codebook_packed(const PackedDescriptors& set, const std::vector<std::size_t>& images,
                                   const CodebookTrainingParams& params, Progress& progress) {
  params.validate();
  return train_on_sample(sample_packed_patches(set, images, params.sample, progress), params, progress);
}

KMeansResult train_codebook_stored(const DescriptorStore& store, const std::vector<std::size_t>& images,
                                   const CodebookTrainingParams& params, std::uint64_t batch_bytes,
                                   Progress& progress) {
  params.validate();
  return train_on_sample(sample_stored_patches(store, images, params.sample, batch_bytes, progress), params, progress);
}

}  // namespace centrist::codebook
