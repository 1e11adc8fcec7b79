#include "codebook/cache_sample_patches.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include "core/random.hpp"

namespace centrist::codebook {

PatchSet sample_packed_patches(const PackedDescriptors& set, const std::vector<std::size_t>& images,
                               const PatchSampleParams& params, Progress& progress) {
  params.validate();
  for (const std::size_t i : images) {
    if (i >= set.image_count()) {
      throw std::invalid_argument("sample_packed_patches: image " + std::to_string(i) + " of a set of " +
                                  std::to_string(set.image_count()));
    }
    const PackedImageInfo& info = set.image(i);
    const bool single = info.grid_cols * info.grid_rows == 1;
    if (info.patch_size != params.dense.patch_size || (!single && info.step != params.dense.step)) {
      throw std::invalid_argument("sample_packed_patches: image " + std::to_string(i) + " was described with " +
                                  std::to_string(info.patch_size) + "x" + std::to_string(info.patch_size) +
                                  " patches every " + std::to_string(info.step) + " px, the sample asks for " +
                                  std::to_string(params.dense.patch_size) + " every " +
                                  std::to_string(params.dense.step));
    }
  }
  std::vector<PatchSet> per_image(images.size());
  tbb::enumerable_thread_specific<core::DenseDescriptors> scratch;
  {
    ProgressTask task(progress, "sampling patches", images.size());
    tbb::parallel_for(std::size_t{0}, images.size(), [&](std::size_t f) {
      core::DenseDescriptors& d = scratch.local();
      set.unpack(images[f], d);
      per_image[f] = sample_image_patches(d, params, f);
      task.advance();
    });
  }
  return concatenate_patch_sets(per_image);
}

KMeansResult train_codebook_packed(const PackedDescriptors& set, const std::vector<std::size_t>& images,
                                   const CodebookTrainingParams& params, Progress& progress) {
  params.validate();
  const PatchSet patches = sample_packed_patches(set, images, params.sample, progress);
  if (patches.size() < static_cast<std::size_t>(params.kmeans.k)) {
    throw std::invalid_argument("train_codebook_packed: the images gave " + std::to_string(patches.size()) +
                                " usable patches, fewer than the " + std::to_string(params.kmeans.k) +
                                " codewords asked for");
  }
  KMeansResult r = kmeans(patches, params.kmeans, params.sample.patch, progress);
  r.codebook.set_dense_params(params.sample.dense);
  return r;
}

}  // namespace centrist::codebook
