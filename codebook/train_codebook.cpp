#include "codebook/train_codebook.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <optional>
#include <stdexcept>
#include <string>

#include <tbb/parallel_for.h>

#include "core/byte_packing.hpp"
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

// The sample of files[shard]: each image's stream is its index in `files`,
// failures are indexed in `files`.
PatchSet sample_shard(const std::vector<std::filesystem::path>& files, const core::Shard& shard,
                      const PatchSampleParams& params, const core::WorkingResolution& resolution, Progress& progress,
                      std::vector<core::ImageFailure>& failed) {
  const std::vector<std::filesystem::path> mine(files.begin() + static_cast<std::ptrdiff_t>(shard.begin),
                                                files.begin() + static_cast<std::ptrdiff_t>(shard.end));
  std::vector<PatchSet> per_image(mine.size());
  const core::ImageParams image{resolution, core::min_image_side(params.dense)};
  failed = core::for_each_image(mine, image, "describing images", [&](std::size_t f, const cv::Mat1b& gray) {
    per_image[f] = sample_image_patches(core::dense_centrist(gray, params.dense), params, shard.begin + f);
  }, progress);
  for (auto& f : failed) f.index += shard.begin;
  return concatenate_patch_sets(per_image);
}

// A rank's sample and failures as bytes: rows, then nnz, bins and values
// of each row, then the failures.
std::vector<std::byte> pack_sample(const PatchSet& patches, const std::vector<core::ImageFailure>& failed) {
  core::ByteWriter w;
  w.put<std::uint64_t>(patches.size());
  for (std::size_t i = 0; i < patches.size(); ++i) {
    const auto z = static_cast<std::uint16_t>(patches.nnz(i));
    w.put(z);
    w.raw(patches.bins(i), z);
    w.raw(patches.values(i), z * sizeof(std::uint16_t));
  }
  core::put_failures(w, failed, 0);
  return w.bytes();
}

// Appends a pack_sample message to `patches` and `failed`.
void unpack_sample(std::span<const std::byte> in, PatchSet& patches, std::vector<core::ImageFailure>& failed) {
  core::ByteReader r(in);
  const auto rows = r.get<std::uint64_t>();
  std::uint8_t bins[kPatchDims];
  std::uint16_t values[kPatchDims];
  for (std::uint64_t i = 0; i < rows; ++i) {
    const auto z = r.get<std::uint16_t>();
    r.raw(bins, z);
    r.raw(values, z * sizeof(std::uint16_t));
    patches.push_back(bins, values, z);
  }
  core::get_failures(r, failed);
}

// Every rank samples its block of the files; all samples on every rank, in file order.
PatchSet sample_over_ranks(const std::vector<std::filesystem::path>& files, const PatchSampleParams& params,
                           const core::WorkingResolution& resolution, Progress& progress,
                           std::vector<core::ImageFailure>& failed, core::Collective& world) {
  PatchSet mine;
  std::vector<core::ImageFailure> mine_failed;
  core::run_stage(world, [&] {
    mine = sample_shard(files, core::shard_of(files.size(), world), params, resolution, progress, mine_failed);
  });
  const core::GatheredBytes parts = world.all_gather(pack_sample(mine, mine_failed));
  mine = PatchSet();
  PatchSet all;
  failed.clear();
  for (int r = 0; r < parts.parts(); ++r) unpack_sample(parts.part(r), all, failed);
  return all;
}

}  // namespace

PatchSet sample_patches(const std::vector<std::filesystem::path>& files, const PatchSampleParams& params,
                        const core::WorkingResolution& resolution, Progress& progress,
                        std::vector<core::ImageFailure>* failures) {
  params.validate();
  std::vector<core::ImageFailure> failed;
  PatchSet patches = sample_shard(files, {0, files.size()}, params, resolution, progress, failed);
  if (!failed.empty() && failures == nullptr) throw InputError(files[failed.front().index], failed.front().problem);
  if (failures) *failures = std::move(failed);
  return patches;
}

namespace {

// k-means on the sample; the codebook records how its images were read.
KMeansResult codebook_from_sample(const PatchSet& patches, const CodebookTrainingParams& params,
                                  const core::WorkingResolution& working, Progress& progress,
                                  core::Collective& world = core::single_process()) {
  if (patches.size() < static_cast<std::size_t>(params.kmeans.k))
    throw std::invalid_argument("train_codebook: the images gave " + std::to_string(patches.size()) +
                                " usable patches, fewer than the " + std::to_string(params.kmeans.k) +
                                " codewords asked for");
  KMeansResult r = kmeans(patches, params.kmeans, params.sample.patch, progress, {}, world);
  r.codebook.set_dense_params(params.sample.dense);
  r.codebook.set_resolution(working);
  return r;
}

std::string memory_image_name(std::size_t i) { return "image " + std::to_string(i); }

}  // namespace

KMeansResult train_codebook(const std::vector<std::filesystem::path>& files, const CodebookTrainingParams& params,
                            const core::ResolutionChoice& resolution, Progress& progress,
                            std::vector<core::ImageFailure>* failures, core::Collective& world) {
  params.validate();
  resolution.validate();
  const core::WorkingResolution working = resolution.resolve(files);
  if (!world.distributed())
    return codebook_from_sample(sample_patches(files, params.sample, working, progress, failures), params, working,
                                progress);
  params.sample.validate();
  std::vector<core::ImageFailure> failed;
  const PatchSet patches = sample_over_ranks(files, params.sample, working, progress, failed, world);
  if (!failed.empty() && failures == nullptr) throw InputError(files[failed.front().index], failed.front().problem);
  if (failures) *failures = std::move(failed);
  std::optional<KMeansResult> r;
  core::run_stage(world, [&] { r = codebook_from_sample(patches, params, working, progress, world); });
  return std::move(*r);
}

PatchSet sample_patches(const std::vector<cv::Mat>& images, const PatchSampleParams& params,
                        const core::WorkingResolution& resolution, Progress& progress) {
  params.validate();
  std::vector<PatchSet> per_image(images.size());
  const core::ImageParams image{resolution, core::min_image_side(params.dense)};
  const std::vector<core::ImageFailure> failed = core::for_each_input(images.size(), "describing images", [&](std::size_t i) {
    const cv::Mat1b gray = core::prepare_image(images[i], image, memory_image_name(i));
    per_image[i] = sample_image_patches(core::dense_centrist(gray, params.dense), params, i);
  }, progress);
  if (!failed.empty()) throw InputError(memory_image_name(failed.front().index), failed.front().problem);
  return concatenate_patch_sets(per_image);
}

KMeansResult train_codebook(const std::vector<cv::Mat>& images, const CodebookTrainingParams& params,
                            const core::ResolutionChoice& resolution, Progress& progress) {
  params.validate();
  resolution.validate();
  core::WorkingResolution working = resolution.fixed;
  if (resolution.automatic && !images.empty()) {
    std::vector<cv::Size> sizes;
    for (const cv::Mat& m : images) sizes.push_back(m.size());
    working = core::WorkingResolution::median_of(sizes);
  }
  return codebook_from_sample(sample_patches(images, params.sample, working, progress), params, working, progress);
}

}  // namespace centrist::codebook
