// Small codebooks built directly from the patches of generated images (no
// k-means: the encoding tests need codebooks, not good ones), shared by the
// encoding, cache and codeword-map tests.
#pragma once

#include <cstdint>
#include <vector>

#include "codebook/codebook.hpp"
#include "codebook/patch_set.hpp"
#include "core/dense_grid.hpp"
#include "core/random.hpp"
#include "support/test_support.hpp"

namespace centrist::codebook::testing {

/// Dense descriptors of a few synthetic scenes (every kind), rows x cols.
inline std::vector<core::DenseDescriptors> sample_descriptors(int images, int rows, int cols, std::uint64_t seed) {
  std::vector<core::DenseDescriptors> out;
  for (int i = 0; i < images; ++i) {
    out.push_back(core::dense_centrist(centrist::testing::synthetic_scene(i, rows, cols, core::derive_seed(seed, i))));
  }
  return out;
}

/// Preprocessed patches of `images`.
inline PatchSet patches_of(const std::vector<core::DenseDescriptors>& images, const PatchParams& params) {
  PatchSet set;
  for (const auto& d : images) append_patches(d, params, set);
  return set;
}

/// Euclidean codebook whose K centres are K distinct random patches
/// (quantised with 5 fractional bits, i.e. exactly the patch values).
inline Codebook euclidean_codebook(const std::vector<core::DenseDescriptors>& images, int K, const PatchParams& params,
                                   std::uint64_t seed) {
  const PatchSet set = patches_of(images, params);
  core::Rng rng(seed);
  std::vector<std::int32_t> q(static_cast<std::size_t>(K) * kPatchDims, 0);
  std::vector<std::uint16_t> row(kPatchDims);
  for (int k = 0; k < K; ++k) {
    set.dense_row(rng.below(set.size()), row.data());
    for (int d = 0; d < kPatchDims; ++d) q[static_cast<std::size_t>(k) * kPatchDims + d] = row[d] * 32;
    // A small offset per codeword keeps centres distinct even when two
    // sampled patches are equal.
    q[static_cast<std::size_t>(k) * kPatchDims + static_cast<std::size_t>(k % kPatchDims)] += 1 + k;
  }
  return Codebook::euclidean(params, std::move(q), K, 5);
}

/// HIK codebook of K random clusters of the images' patches.
inline Codebook hik_codebook(const std::vector<core::DenseDescriptors>& images, int K, const PatchParams& params,
                             std::uint64_t seed) {
  const PatchSet set = patches_of(images, params);
  core::Rng rng(seed);
  std::vector<int> labels(set.size());
  for (std::size_t i = 0; i < labels.size(); ++i) {
    labels[i] = i < static_cast<std::size_t>(K) ? static_cast<int>(i) : static_cast<int>(rng.below(static_cast<std::uint64_t>(K)));
  }
  return Codebook::hik(params, set, labels, K);
}

}  // namespace centrist::codebook::testing
