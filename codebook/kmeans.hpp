// k-means on preprocessed CENTRIST patches (patch_set.hpp), in Euclidean
// space or in the feature space of the histogram intersection kernel, with
// k-means++ seeding, exact Lloyd iterations accelerated by triangle-inequality
// bounds (Yinyang / Hamerly),
// empty-cluster repair and a deterministic, thread-count-independent result.
//
//   KMeansParams p;  p.k = 200;  p.kernel = CodebookKernel::hik;  p.seed = 1;
//   KMeansResult r = kmeans(patches, p, PatchParams{}, progress);
//   r.codebook.save("words.cnt");      // r.labels: cluster of each patch
//
// What is computed
//  - Seeding: k-means++ (Arthur & Vassilvitskii 2007) on a uniform random
//    subsample of `init_sample` patches (default min(N, 50 K)): cost
//    O(init_sample * K * z), z = non-zero bins per patch (~75).
//  - euclidean: Lloyd's algorithm on the integer patch values, with every
//    centre coordinate rounded to a multiple of 2^-F after each update
//    (F = frac_bits, the largest in [0, 16] with max_row_sum * max_value *
//    2^F < 2^24: F = 8 for l1/128 patches). Rounding each coordinate of the
//    mean is the best centre on that grid, so the objective
//      J = (1/N) sum_i ||x_i - c_{a(i)}||^2
//    never increases, and all distances are exact integers: the result is
//    the same on every machine, SIMD width and thread count. The rounding
//    changes J by at most d/4 * 4^-F per patch (1e-3 of a count^2).
//  - hik (Wu, Tan & Rehg, ICCV 2009; SPEC 4a): Lloyd's algorithm in the HIK
//    feature space, centres implicit (cluster means), objective
//      J = (1/N) sum_i ||phi(x_i) - m_{a(i)}||^2 = (1/N) (sum_i k(x_i,x_i) - sum_j b_j / n_j),
//    b_j = sum_{i,i' in j} k(x_i, x_i'). Per iteration the tables
//    T_jd[v] = sum_{i in j} min(v, x_id) (v in [0, v_max]) are rebuilt from
//    per-cluster value counts (kernels/hik_tables.hpp): O(256 (v_max + 1) K);
//    a point-to-centre distance costs z table lookups (kernel sums exact in uint32).
//  - Bounds (Yinyang k-means, Ding et al. ICML 2015; Hamerly 2010 with one
//    lower bound per group instead of one): the centres are put in groups of
//    16 nearby seeds, each group one block of the kernels' tables (one
//    64-byte line per bin and value). Each point keeps an upper bound on the
//    distance to its centre and, per group, a lower bound on the distance to
//    the group's other centres, updated by the centres' movements (in
//    feature space for HIK, computed exactly from the tables). A point whose
//    upper bound is below every group bound keeps its label at no cost;
//    otherwise only the groups whose bound does not exceed the best distance
//    found are computed (z vector operations each). After a few iterations
//    ~85% of the distances are skipped on 15-scene. The bounds are rounded
//    outwards and carry a margin larger than the rounding error, so the
//    accelerated run gives exactly the labels and centres of plain Lloyd
//    (accelerated = false) from the same seeds. Points are taken in chunks
//    of 512, group by group over the chunk (kmeans_lloyd.hpp), so that the
//    HIK tables of a group stay in cache for the whole chunk. Extra memory:
//    N * (K_pad / 16) floats (17 MB for 340k patches, K = 200).
//  - Empty clusters: each takes the point farthest from its centre (lowest
//    index on ties) among clusters of two or more points.
//  - Stops when no label changes, when J decreased by less than
//    `tolerance` (relative) in an iteration, or after max_iterations.
//
// Cost per iteration: O(N z K) without pruning (the first iteration), plus
// O(N K / 16) for the bounds. Parallel over points with TBB; every reduction is on
// integers or in a fixed order, so any thread count gives bit-identical
// results.
//
// Memory, beyond the PatchSet (~230 bytes per patch): O(N) (labels, the
// upper bound, K_pad/16 group bounds per point: ~70 bytes for K = 200),
// O(K d) for Euclidean centres, and for HIK the count and table arrays,
// 2 x 256 (v_max + 1) K_pad uint32 (55 MB for K = 200, v_max = 128). The
// k-means++ subsample is held densely (512 bytes per sampled patch).
// The inner loops run at the instruction-set level chosen at start-up
// (core/isa.hpp); every level gives the same result.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "codebook/codebook.hpp"
#include "codebook/patch_set.hpp"
#include "core/collective.hpp"
#include "core/progress.hpp"

namespace centrist::codebook {

struct KMeansParams {
  int k = 200;                                    ///< Wu & Rehg IV-E: 200 visual words
  CodebookKernel kernel = CodebookKernel::euclidean;  ///< the paper's choice (SPEC 4)
  int max_iterations = 100;                       ///< our choice (convergence comes first in practice)
  /// Relative decrease of J below which we stop (our choice): cross-validation
  /// on the training images cannot tell 1e-3 from 5e-4, and 1e-3 stops
  /// earlier (docs/experiments.md, "k-means tolerance").
  double tolerance = 1e-3;
  std::uint64_t seed = 0;
  std::size_t init_sample = 0;                    ///< k-means++ subsample; 0: min(N, 50 K) (our choice)
  bool accelerated = true;                        ///< group bounds; false: plain Lloyd (the reference)
  /// @throws std::invalid_argument unless k >= 1, max_iterations >= 1, tolerance >= 0.
  void validate() const;
};

struct KMeansIteration {
  int iteration = 0;             ///< 1-based
  double objective = 0.0;        ///< J after this iteration's update (mean per patch)
  std::size_t changed = 0;       ///< labels changed in the assignment step
  double distance_fraction = 0;  ///< point-centre distances computed / (N K)
  double seconds = 0.0;
};

struct KMeansResult {
  Codebook codebook;
  std::vector<int> labels;                 ///< cluster of each patch
  std::vector<std::size_t> seeds;          ///< the initial centres (patch indices)
  std::vector<KMeansIteration> history;
  bool converged = false;
  double objective() const { return history.empty() ? 0.0 : history.back().objective; }
  int iterations() const { return static_cast<int>(history.size()); }
};

/// k-means++ seeds (indices into `data`, K distinct patches) under `kernel`,
/// drawn from a subsample of `init_sample` patches (0: min(N, 50 K)).
/// @throws std::invalid_argument when data has fewer than k patches.
std::vector<std::size_t> kmeanspp_seeds(const PatchSet& data, int k, CodebookKernel kernel, std::uint64_t seed,
                                        std::size_t init_sample = 0, Progress& progress = no_progress());

/// Clusters `data` into params.k clusters. `patch_params` is recorded in
/// the codebook (the preprocessing the data went through).
/// @param seeds initial centres (k distinct patch indices); empty: k-means++.
/// @param world over several ranks, each holding all of `data`: each rank
///        assigns its block of points every iteration and the labels are
///        shared (8 N bytes per rank and iteration), the rest runs on every
///        rank; the result is the one-process result, bit for bit.
/// @throws std::invalid_argument for bad params, fewer patches than k, bad
///         seeds, or (hik) N * max_row_sum >= 2^32.
KMeansResult kmeans(const PatchSet& data, const KMeansParams& params, const PatchParams& patch_params,
                    Progress& progress = no_progress(), const std::vector<std::size_t>& seeds = {},
                    core::Collective& world = core::single_process());

}  // namespace centrist::codebook
