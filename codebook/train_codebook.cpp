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

PatchSet sample_patches(const std::vector<std::filesystem::path>& files, const PatchSampleParams& params,
                        Progress& progress) {
  params.validate();
  std::vector<PatchSet> per_image(files.size());
  std::vector<std::exception_ptr> errors(files.size());
  const int min_side = params.dense.patch_size + 2;
  {
    ProgressTask task(progress, "describing images", files.size());
    tbb::parallel_for(std::size_t{0}, files.size(), [&](std::size_t f) {
      try {
        const core::DenseDescriptors d = core::dense_centrist(core::load_gray(files[f], min_side), params.dense);
        per_image[f] = sample_image_patches(d, params, f);
      } catch (const InputError&) {
        errors[f] = std::current_exception();
      }
      task.advance();
    });
  }
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);  // the first unreadable file, whatever the threads did
  return concatenate_patch_sets(per_image);
}

KMeansResult train_codebook(const std::vector<std::filesystem::path>& files, const CodebookTrainingParams& params,
                            Progress& progress) {
  params.validate();
  const PatchSet patches = sample_patches(files, params.sample, progress);
  if (patches.size() < static_cast<std::size_t>(params.kmeans.k))
    throw std::invalid_argument("train_codebook: the images gave " + std::to_string(patches.size()) +
                                " usable patches, fewer than the " + std::to_string(params.kmeans.k) +
                                " codewords asked for");
  KMeansResult r = kmeans(patches, params.kmeans, params.sample.patch, progress);
  r.codebook.set_dense_params(params.sample.dense);
  return r;
}

}  // namespace centrist::codebook
