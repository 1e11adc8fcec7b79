#include "codebook/train_codebook.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <stdexcept>
#include <string>

#include <tbb/parallel_for.h>

#include "core/errors.hpp"
#include "core/image.hpp"
#include "core/random.hpp"

namespace centrist::codebook {

void PatchSampleParams::validate() const {
  dense.validate();
  patch.validate();
  if (!(fraction > 0.0 && fraction <= 1.0))
    throw std::invalid_argument("PatchSampleParams: fraction must be in (0, 1], got " + std::to_string(fraction));
}

void CodebookTrainingParams::validate() const {
  sample.validate();
  kmeans.validate();
}

PatchSet sample_image_patches(const core::DenseDescriptors& d, const PatchSampleParams& params, std::uint64_t stream) {
  PatchSet valid;
  append_patches(d, params.patch, valid);
  const std::size_t n = valid.size();
  const auto take = static_cast<std::size_t>(std::floor(params.fraction * static_cast<double>(n) + 0.5));
  std::vector<std::size_t> idx(n);
  for (std::size_t i = 0; i < n; ++i) idx[i] = i;
  core::Rng rng(core::derive_seed(params.seed, stream));
  for (std::size_t i = 0; i < take; ++i) std::swap(idx[i], idx[i + rng.below(n - i)]);
  idx.resize(take);
  std::sort(idx.begin(), idx.end());
  PatchSet out;
  out.reserve(take, take * 80);
  for (std::size_t i : idx) out.push_back(valid.bins(i), valid.values(i), valid.nnz(i));
  return out;
}

PatchSet concatenate_patch_sets(std::vector<PatchSet>& parts) {
  std::size_t rows = 0, nnz = 0;
  for (const auto& p : parts) {
    rows += p.size();
    nnz += p.total_nnz();
  }
  PatchSet all;
  all.reserve(rows, nnz);
  for (auto& p : parts) {
    for (std::size_t i = 0; i < p.size(); ++i) all.push_back(p.bins(i), p.values(i), p.nnz(i));
    p = PatchSet();
  }
  return all;
}

namespace {

// The sample of each of n images (gray_of(i): image i, 8-bit gray), described
// in parallel; the first image (by index) that fails is rethrown, whatever
// the threads did.
template <class GrayOf>
PatchSet sample_each(std::size_t n, const GrayOf& gray_of, const PatchSampleParams& params, Progress& progress) {
  params.validate();
  std::vector<PatchSet> per_image(n);
  std::vector<std::exception_ptr> errors(n);
  {
    ProgressTask task(progress, "describing images", n);
    tbb::parallel_for(std::size_t{0}, n, [&](std::size_t i) {
      try {
        per_image[i] = sample_image_patches(core::dense_centrist(gray_of(i), params.dense), params, i);
      } catch (const std::exception&) {
        errors[i] = std::current_exception();
      }
      task.advance();
    });
  }
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
  return concatenate_patch_sets(per_image);
}

KMeansResult codebook_from_sample(const PatchSet& patches, const CodebookTrainingParams& params, Progress& progress) {
  if (patches.size() < static_cast<std::size_t>(params.kmeans.k))
    throw std::invalid_argument("train_codebook: the images gave " + std::to_string(patches.size()) +
                                " usable patches, fewer than the " + std::to_string(params.kmeans.k) +
                                " codewords asked for");
  KMeansResult r = kmeans(patches, params.kmeans, params.sample.patch, progress);
  r.codebook.set_dense_params(params.sample.dense);
  return r;
}

}  // namespace

PatchSet sample_patches(const std::vector<std::filesystem::path>& files, const PatchSampleParams& params,
                        Progress& progress) {
  const int min_side = params.dense.patch_size + 2;
  return sample_each(files.size(), [&](std::size_t f) { return core::load_gray(files[f], min_side); }, params, progress);
}

PatchSet sample_patches(const std::vector<cv::Mat1b>& images, const PatchSampleParams& params, Progress& progress) {
  params.validate();
  const int min_side = params.dense.patch_size + 2;
  for (std::size_t i = 0; i < images.size(); ++i) {
    if (images[i].cols < min_side || images[i].rows < min_side) {
      throw std::invalid_argument("sample_patches: image " + std::to_string(i) + " is " +
                                  std::to_string(images[i].cols) + "x" + std::to_string(images[i].rows) +
                                  ", smaller than one " + std::to_string(params.dense.patch_size) +
                                  "-pixel patch plus the census border (" + std::to_string(min_side) + " pixels)");
    }
  }
  return sample_each(images.size(), [&](std::size_t i) { return images[i]; }, params, progress);
}

KMeansResult train_codebook(const std::vector<std::filesystem::path>& files, const CodebookTrainingParams& params,
                            Progress& progress) {
  params.validate();
  return codebook_from_sample(sample_patches(files, params.sample, progress), params, progress);
}

KMeansResult train_codebook(const std::vector<cv::Mat1b>& images, const CodebookTrainingParams& params,
                            Progress& progress) {
  params.validate();
  return codebook_from_sample(sample_patches(images, params.sample, progress), params, progress);
}

}  // namespace centrist::codebook
