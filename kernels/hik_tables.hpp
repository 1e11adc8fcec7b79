// Integer histogram-intersection tables (Wu, Tan & Rehg, ICCV 2009; SPEC
// 4a): the one implementation that HIK k-means (codebook/kmeans_spaces.cpp)
// and HIK codeword assignment (codebook/codebook.cpp) share.
//
// For M groups ("outputs") of sparse integer vectors x_i (bins d < 256,
// values 0..V-1), with the value counts C_m[d][v] = #{i in m : x_id = v},
//
//   T_m[d][v] = sum_{i in m} min(v, x_id) = sum_{u = 1..v} #{i in m : x_id >= u}
//
// so that for a query q, a_m(q) = sum_{i in m} k_hik(q, x_i) = sum_d T_m[d][q_d]
// costs one table entry per non-zero of q. This is h_dm(s) of fast_hik.hpp
// (the SVM's weighted sums) with weights A(i, m) = [i in m], evaluated at
// every integer s < V instead of by binary search: the prefix-sum
// formulation h(s) = (sum of x below s) + s (count at or above s) summed
// out once per value. The self sums b_m = sum_{i, i' in m} k(x_i, x_i') =
// sum_d sum_v C_m[d][v] T_m[d][v] come from the same tables.
//
//   HikCountTables t(129, 200);                     // values 0..128, 200 outputs
//   t.add(bins, values, nnz, m);                     // one member of group m
//   t.build();                                       // T and b from the counts
//   t.sums(bins, values, nnz, a.data());             // a_m(q) for every m
//
// Layout: row (bin, value) holds the M_pad entries of all outputs
// contiguous (M_pad = M rounded up to 16; 832 bytes for M = 200). A query
// reads one row per non-zero, front to back (the hardware prefetcher
// streams the rest of a row after its first line), and sums() adds it with
// the accumulators of all outputs held in registers (13 of 16 vector
// registers per pass, 28 of 32 with AVX-512), so each row is read once per
// pass. Why not the alternatives (both exact, both tried): a block-major
// layout scored a batch at a time keeps each block's lines in L2 for the
// batch, but every first touch of a line is then a random access that no
// prefetcher anticipates, and latency dominates; storing the rows of bins
// whose entries fit 16 bits as uint16 halves their bytes, but widening them
// costs more instructions than the bytes saved while the rows a patch
// touches (a few MB for 15-scene) stay in the L3 cache.
//
// Exactness: uint32 entries and sums; the caller keeps the sums below 2^32
// (members x max row sum < 2^32: every entry of T_m is at most that).
// Costs: build O(256 V M) (parallel over blocks and bins, integer sums: the
// result does not depend on the threads); sums O(nnz M / 16) vector adds;
// memory 2 x 256 V M_pad x 4 bytes with the counts (55 MB for V = 129,
// M = 200), half after drop_counts().
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/large_pages.hpp"
#include "kernels/sparse_query.hpp"

namespace centrist::kernels {

namespace detail {
struct HikTableView;  // isa_kernels.hpp
}

/// HIK feature-space squared distance of a point with self-similarity kxx
/// to the mean of a group of n members, given a = sum_{i in m} k(x, x_i),
/// c = b / n with b = sum_{i,i' in m} k(x_i, x_i'), and inv_n = 1 / n:
///   d^2 = kxx - 2 a / n + b / n^2 = kxx + (c - 2 a) * inv_n.
/// The one formula every HIK code path uses (k-means, assignment, tests), so
/// that they compare the same numbers; HikCountTables::nearest ranks by
/// (c - 2 a) * inv_n, the same value without kxx.
inline double hik_distance2(double kxx, double a, double c, double inv_n) { return kxx + (c - 2.0 * a) * inv_n; }

class HikCountTables {
 public:
  /// Outputs per block.
  static constexpr int kBlock = 16;

  HikCountTables() = default;
  /// @throws std::invalid_argument unless 1 <= values_per_bin <= 65536 and outputs >= 1.
  HikCountTables(int values_per_bin, int outputs);

  /// Built tables straight from sparse value counts, as a stored codebook
  /// holds them: output m has the entries [offsets[m], offsets[m+1]) of
  /// (bin, value, count), sorted by bin, values in 1 .. values_per_bin - 1.
  /// Equal to add() of every entry then build(), without the dense counts:
  /// a codebook loads with one table-sized array instead of two zero-filled
  /// ones (the load cost of a single-image prediction). Counts are absent
  /// afterwards (build() throws, as after drop_counts()).
  /// @throws std::invalid_argument for entries out of order or out of range.
  static HikCountTables from_sparse_counts(int values_per_bin, int outputs, const std::uint64_t* offsets,
                                           const std::uint8_t* bins, const std::uint16_t* values,
                                           const std::uint32_t* counts);

  int values_per_bin() const noexcept { return values_; }
  int outputs() const noexcept { return outputs_; }
  /// outputs() rounded up to a multiple of kBlock.
  int padded_outputs() const noexcept { return blocks_ * kBlock; }
  int blocks() const noexcept { return blocks_; }

  /// Counts of one member of `output` (values < values_per_bin()), added
  /// `times` times; remove() takes them out again.
  void add(const std::uint8_t* bins, const std::uint16_t* values, int nnz, int output, std::uint32_t times = 1);
  void remove(const std::uint8_t* bins, const std::uint16_t* values, int nnz, int output);
  /// All counts to zero (the tables keep their values until build()).
  void clear_counts();
  /// The tables T and the self sums from the current counts.
  /// @throws std::logic_error after drop_counts().
  void build();
  /// Frees the counts (build() then throws; the tables stay).
  void drop_counts();

  /// b_m = sum_d sum_v C_m[d][v] T_m[d][v] (over all members: sum_{i,i'} k(x_i, x_i')).
  std::uint64_t self_sum(int output) const noexcept { return self_[static_cast<std::size_t>(output)]; }
  /// T_m[d][v].
  std::uint32_t entry(int bin, int value, int output) const noexcept;

  /// out[m] = a_m(q) for every m < padded_outputs() (padding: 0).
  void sums(const std::uint8_t* bins, const std::uint16_t* values, int nnz, std::uint32_t* out) const noexcept;
  /// out[16 q + l] = a_m(queries[q]) for the 16 outputs m = 16 block + l, q < n.
  void block_sums(const SparseQuery* queries, std::size_t n, int block, std::uint32_t* out) const noexcept;
  /// a_m(q) of one output (64-bit: no overflow check needed).
  std::uint64_t sum(const std::uint8_t* bins, const std::uint16_t* values, int nnz, int output) const noexcept;

  /// For each of the n queries: the first output m < outputs() minimising
  /// (c[m] - 2 a_m(q)) inv[m], in best_index, its score in best.
  void nearest(const SparseQuery* queries, std::size_t n, const double* c, const double* inv, double* best,
               int* best_index) const;

  std::size_t memory_bytes() const noexcept;

 private:
  /// Checked shape, self sums zero; the dense counts only `with_counts`.
  HikCountTables(int values_per_bin, int outputs, bool with_counts);
  /// self_ = the sum of kBinChunks blocks of padded_outputs() partial self sums.
  void sum_partial_self_sums(const std::vector<std::uint64_t>& partial);
  std::size_t row(int bin, int value) const noexcept {
    return (static_cast<std::size_t>(bin) * static_cast<std::size_t>(values_) + static_cast<std::size_t>(value)) *
           static_cast<std::size_t>(padded_outputs());
  }
  detail::HikTableView view() const noexcept;

  int values_ = 0;
  int outputs_ = 0;
  int blocks_ = 0;
  bool counts_dropped_ = false;
  core::LargeVector<std::uint32_t> counts_;  // [bin][value][padded output]
  core::LargeVector<std::uint32_t> table_;   // the tables, same layout
  std::vector<std::uint64_t> self_;    // padded_outputs()
};

}  // namespace centrist::kernels
