// Generated patch sets for the codebook tests.
#pragma once

#include <cstdint>
#include <vector>

#include "codebook/patch_set.hpp"

namespace centrist::codebook::testdata {

/// `per_cluster` points around each of `clusters` centres with disjoint
/// supports (so the clusters are far apart in both Euclidean and HIK
/// space); truth[i] is the generating cluster of point i.
PatchSet separated_clusters(int clusters, int per_cluster, std::uint64_t seed, std::vector<int>& truth);

/// Preprocessed dense CENTRIST patches of synthetic scenes (realistic
/// sparsity and many near ties), at most `max_patches`.
PatchSet scene_patches(std::size_t max_patches, std::uint64_t seed,
                       const PatchParams& params = PatchParams{});

}  // namespace centrist::codebook::testdata
