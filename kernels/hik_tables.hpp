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
// Layout (what keeps the queries in cache): outputs in blocks of 16, the
// unit of one 64-byte line of uint32; block-major, for each block the
// 256 x V rows (bin, value) of 16 entries. A query against one block reads
// one line per non-zero from that block's 256 V 64 bytes (2.1 MB for
// V = 129), and nearest() runs a batch of queries block by block, so that
// the lines a batch uses (a few thousand (bin, value) pairs: a few hundred
// KB) stay in the L2 cache while every query of the batch reads them.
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

namespace centrist::kernels {

/// A batch of sparse queries: query q has the entries [offsets[q], offsets[q+1])
/// of bins / values (bins ascending, values > 0).
struct SparseQueries {
  const std::uint8_t* bins = nullptr;
  const std::uint16_t* values = nullptr;
  const std::uint32_t* offsets = nullptr;  ///< count + 1 entries
  std::size_t count = 0;
};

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
  /// out[0..16) = a_m(q) for the outputs of block `block`.
  void block_sums(const std::uint8_t* bins, const std::uint16_t* values, int nnz, int block,
                  std::uint32_t* out) const noexcept;
  /// a_m(q) of one output (64-bit: no overflow check needed).
  std::uint64_t sum(const std::uint8_t* bins, const std::uint16_t* values, int nnz, int output) const noexcept;

  /// For every query of `q`: the first output m minimising (c[m] - 2 a_m(q)) inv[m]
  /// (c, inv: padded_outputs() values; give padding c = +inf), in best_index,
  /// its score in best. Block by block over the whole batch (see the layout).
  void nearest(const SparseQueries& q, const double* c, const double* inv, double* best, int* best_index) const;

  std::size_t memory_bytes() const noexcept;

 private:
  std::size_t row(int bin, int value) const noexcept {
    return (static_cast<std::size_t>(bin) * static_cast<std::size_t>(values_) + static_cast<std::size_t>(value)) *
           kBlock;
  }
  const std::uint32_t* block_table(int block) const noexcept { return table_.data() + block_size() * block; }
  std::size_t block_size() const noexcept { return 256 * static_cast<std::size_t>(values_) * kBlock; }

  int values_ = 0;
  int outputs_ = 0;
  int blocks_ = 0;
  bool counts_dropped_ = false;
  std::vector<std::uint32_t> counts_;  // same layout as table_
  std::vector<std::uint32_t> table_;   // [block][bin][value][16]
  std::vector<std::uint64_t> self_;    // padded_outputs()
};

}  // namespace centrist::kernels
