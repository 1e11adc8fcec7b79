// Lloyd iterations with group bounds (Yinyang k-means, Ding et al. ICML
// 2015; Hamerly 2010 with one lower bound per group), run by kmeans()
// (kmeans.hpp documents what is computed) in either space of
// kmeans_spaces.hpp. Internal to the codebook library.
//
// The assignment step takes the points a chunk at a time: first each
// point's filters (which points keep their label at no cost, which need
// all groups: computed there in one pass, which only some), then the
// remaining groups in ascending order over the whole chunk, one batched call
// per group. Each point still sees its groups in ascending order, with the
// same comparisons, so the labels are those of the point-by-point algorithm.
#pragma once

#include "codebook/kmeans.hpp"
#include "codebook/kmeans_spaces.hpp"
#include "core/collective.hpp"

namespace centrist::codebook::detail {

/// Runs the iterations from the space's initial centres; the codebook is left to the caller.
/// Over several ranks (every rank holds all of `data`), each rank assigns its
/// block of points (core::shard_of). Euclidean: each rank applies its own
/// points' moves to its member sums and the sums are added up, one sum of
/// (258 K + 2) int64 per iteration (8 (258 K + 2) bytes; the labels once at
/// the end, and when a cluster empties). HIK: the new labels are summed
/// (8 (N + 1) bytes per iteration) and every rank applies every move.
/// Everything else is the same on every rank.
KMeansResult lloyd(const PatchSet& data, const KMeansParams& params, EuclideanSpace& space, Progress& progress,
                   core::Collective& world);
KMeansResult lloyd(const PatchSet& data, const KMeansParams& params, HikSpace& space, Progress& progress,
                   core::Collective& world);

}  // namespace centrist::codebook::detail
