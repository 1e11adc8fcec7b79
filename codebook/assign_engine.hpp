// The search structures a Codebook derives from its stored state (never
// archived; internal to the codebook library) and exact or approximate
// nearest-codeword search over batches of preprocessed patches.
//
// Exact search computes, for every codeword j, a score monotone in the
// distance and finds the first j of the smallest score:
//  - euclidean: ||q_j||^2 - 2^(F+1) x.q_j in units of 4^-F, exact integers
//    (quantised centres q_j = 2^F c_j); x.q_j by kernels::sparse_dot_many,
//    groups of patches against the centres stored block-major (16
//    codewords x 256 bins per block, exact float sums below 2^24);
//  - hik: (b_j / n_j - 2 a_j(x)) / n_j with a_j(x) = sum_d T_j[d][x_d] from
//    kernels::HikCountTables, a batch at a time block by block (so that the
//    tables a batch reads stay in cache).
// Patches outside the fast paths' exactness bounds (very large values) are
// scored in double per codeword, with the same tie rule (the first of the
// smallest). Every path gives the same words on every instruction-set level.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

#include <flann/flann.hpp>

#include "codebook/codebook.hpp"
#include "core/aligned_vector.hpp"
#include "kernels/hik_tables.hpp"

namespace centrist::codebook::detail {

/// Preprocessed patches waiting for their words: patch p has the entries
/// [offsets[p], offsets[p+1]) and goes to words[index[p]].
struct PatchBatch {
  std::vector<std::uint8_t> bins;
  std::vector<std::uint16_t> values;
  std::vector<std::uint32_t> offsets{0};
  std::vector<std::size_t> index;

  std::size_t size() const noexcept { return index.size(); }
  void clear();
  void add(const std::uint8_t* b, const std::uint16_t* v, int nnz, std::size_t at);
  const std::uint8_t* bins_of(std::size_t p) const noexcept { return bins.data() + offsets[p]; }
  const std::uint16_t* values_of(std::size_t p) const noexcept { return values.data() + offsets[p]; }
  int nnz(std::size_t p) const noexcept { return static_cast<int>(offsets[p + 1] - offsets[p]); }
};

struct AssignEngine {
  CodebookKernel kernel = CodebookKernel::euclidean;
  int k = 0;
  int kpad = 0;
  // euclidean: the quantised centres block-major, 16 codewords x 256 bins
  // per block (exact integers as floats, kernels::sparse_dot_many; cache-line
  // aligned, core/aligned_vector.hpp), and
  // row-major (K x 256), their squared norms.
  core::AlignedVector<float> qb;
  std::vector<std::int32_t> q;
  std::vector<double> qq;
  std::vector<float> qq_rounded;  // float(qq[j]): kernels::nearest_scaled screens with them
  double two_f = 2.0;   // 2^(F+1)
  double four_f = 1.0;  // 4^F
  double q_max = 0;
  // hik: the tables, c_j = b_j / n_j and inv_n_j = 1 / n_j (kpad each; padding c = +inf).
  kernels::HikCountTables tables;
  std::vector<double> c, inv_n;
  double n_max = 0;
  // flann over the explicit centres, built on first use.
  std::vector<float> centres;
  mutable std::once_flag flann_once;
  mutable std::unique_ptr<flann::Index<flann::L2<float>>> flann;
  mutable int flann_branching = 0;

  /// Squared distance of one patch to codeword j (euclidean: in
  /// preprocessed units; hik: in the kernel's feature space).
  double distance2(const std::uint8_t* b, const std::uint16_t* v, int z, int j) const;
  /// Exact nearest codeword of every patch of the batch into words[index[p]].
  void nearest(const PatchBatch& batch, int* words) const;
  /// Approximate: FLANN candidates re-scored exactly (AssignOptions).
  void nearest_flann(const PatchBatch& batch, const AssignOptions& options, int* words) const;

 private:
  void nearest_euclidean(const PatchBatch& batch, int* words) const;
  void nearest_hik(const PatchBatch& batch, int* words) const;
  /// The first j of the smallest distance2 (the paths outside the fast bounds).
  int nearest_by_distances(const std::uint8_t* b, const std::uint16_t* v, int z) const;
  const flann::Index<flann::L2<float>>& flann_index(int branching) const;
};

/// Engine of a Euclidean codebook: `quantised` K x 256, values in [0, 2^24].
/// @throws std::runtime_error for a value out of range.
std::shared_ptr<AssignEngine> euclidean_engine(const std::vector<std::int32_t>& quantised, int K, int frac_bits,
                                               const std::vector<float>& centres);

/// Engine of a HIK codebook from its clusters' sparse value counts
/// (entries [offsets[j], offsets[j+1]) of cluster j) and sizes.
std::shared_ptr<AssignEngine> hik_engine(const std::vector<std::uint64_t>& offsets, const std::vector<std::uint8_t>& bins,
                                         const std::vector<std::uint16_t>& values,
                                         const std::vector<std::uint32_t>& counts,
                                         const std::vector<std::uint32_t>& cluster_sizes,
                                         const std::vector<float>& centres);

}  // namespace centrist::codebook::detail
