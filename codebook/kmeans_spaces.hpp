// The two spaces k-means runs in (internal to the codebook library): each
// holds the current centres and cluster statistics and computes
// point-to-centre squared distances exactly as assignment compares them.
// kmeans.cpp drives them with one Lloyd / bounded loop.
//
// Centres are stored in "slots": groups of kLanes (16) centres that are
// close to each other (chosen greedily from the seeds), each group one SIMD
// block of the transposed tables, so that the distances to one group cost
// z vector operations. The bounds of kmeans.cpp are kept per group.
//
// Over several ranks, the Euclidean space keeps the member sums of this
// rank's points (move) and combines them with the other ranks' once per
// iteration (combine: one sum of (258 K + 2) int64); the HIK space's
// statistics are count tables of (max value + 1) x 256 x K entries, far
// more than the labels, so every rank applies every move there (the
// labels are exchanged instead).
// Not thread-safe except the const distance functions.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "codebook/codebook.hpp"
#include "codebook/patch_set.hpp"
#include "core/collective.hpp"
#include "core/aligned_vector.hpp"
#include "kernels/hik_tables.hpp"

namespace centrist::codebook::detail {

/// Centres per group: one block of the kernels' tables (16).
inline constexpr int kLanes = kernels::HikCountTables::kBlock;
constexpr int padded(int k) noexcept { return (k + kLanes - 1) / kLanes * kLanes; }

struct Move {
  std::size_t point;
  int from;  // -1 on the first iteration
  int to;
};

/// Centres (original indices 0..k) in slots 0..kpad, groups of kLanes slots.
struct SlotLayout {
  int k = 0, kpad = 0, groups = 0;
  std::vector<int> centre_of_slot;  // kpad entries, -1 for padding
  std::vector<int> slot_of;         // k entries
  int group_of(int j) const noexcept { return slot_of[static_cast<std::size_t>(j)] / kLanes; }
  /// Greedy grouping: the lowest unplaced centre and its kLanes - 1 nearest
  /// unplaced ones (by dist2, ties to the lower index) form the next group.
  void build(int k, const std::function<double(int, int)>& dist2);
};

/// Centres on the grid 2^-F; distances in units of 4^-F, exact integers.
class EuclideanSpace {
 public:
  struct Scratch {
    std::vector<float> acc;
  };
  EuclideanSpace(const PatchSet& data, int k, const std::vector<std::size_t>& seeds);
  const SlotLayout& layout() const noexcept { return layout_; }
  Scratch scratch() const { return Scratch{std::vector<float>(static_cast<std::size_t>(layout_.kpad))}; }
  /// Squared distances of point i to the centres of every slot (kpad values; padding unspecified).
  void all(std::size_t i, Scratch& s, double* dist) const;
  /// Squared distances to the kLanes slots of group g.
  void group(std::size_t i, int g, double* dist) const;
  /// group() for n points (out: n x kLanes).
  void groups(const std::size_t* points, std::size_t n, int g, double* out) const;
  /// Squared distance to centre j (original index).
  double one(std::size_t i, int j) const;
  /// Margin for the bounds (distances are exact: 0).
  double eps2() const noexcept { return 0.0; }
  /// Over several ranks, each applies the moves of its own points and combine() adds them up.
  static constexpr bool kPartialSums = true;
  /// Applies a move of one of this rank's points to its member sums.
  void move(const Move& m);
  /// The clusters' sums over every rank's points, with `extra` summed in the
  /// same message; every later size / update / objective sees them. One
  /// process: nothing to do.
  void combine(core::Collective& world, std::span<std::int64_t> extra);
  /// A move every rank makes (empty-cluster repair, after combine): to the
  /// combined sums, and to this rank's own when the point is `mine`.
  void move_everywhere(const Move& m, bool mine);
  std::uint32_t size(int j) const noexcept { return totals().n[static_cast<std::size_t>(j)]; }
  /// New centres from the current members; movement[j] >= how far centre j moved.
  void update(std::vector<double>& movement);
  /// J, mean squared distance per patch in the patches' units.
  double objective() const;
  int frac_bits() const noexcept { return frac_bits_; }
  Codebook make_codebook(const PatchParams& params) const;

 private:
  // Per cluster: the sums of its members' patches (K x 256), of their
  // squared norms, and their number.
  struct Members {
    std::vector<std::int64_t> sum, sumxx;
    std::vector<std::uint32_t> n;
  };
  void set_centre(int j, const std::int32_t* q);
  void apply(Members& m, const Move& move) const;
  const Members& totals() const noexcept { return combined_ ? all_ : own_; }
  const PatchSet& data_;
  SlotLayout layout_;
  int k_, kpad_, frac_bits_;
  double two_f_ = 2.0;  // 2^(F+1)
  std::vector<double> xx4_;          // per point: 4^F ||x||^2
  std::vector<std::int32_t> q_;      // K x 256, original order
  core::AlignedVector<float> qt_;     // 256 x kpad, slot order; rows of kpad floats start on cache lines
  std::vector<double> qq_;           // ||q_j||^2, slot order
  Members own_;                      // this rank's points (all points in one process)
  Members all_;                      // every rank's, once combined
  bool combined_ = false;
  std::vector<std::int64_t> message_;  // combine()'s buffer
};

/// Implicit centres in the HIK feature space; squared distances
/// k(x,x) - 2 a/n + b/n^2 with a, b exact integers (tables of uint32).
class HikSpace {
 public:
  struct Scratch {
    std::vector<std::uint32_t> acc;
  };
  HikSpace(const PatchSet& data, int k, const std::vector<std::size_t>& seeds);
  const SlotLayout& layout() const noexcept { return layout_; }
  Scratch scratch() const { return Scratch{std::vector<std::uint32_t>(static_cast<std::size_t>(layout_.kpad))}; }
  /// Squared distances of point i to the centres of every slot (kpad values; padding +inf).
  void all(std::size_t i, Scratch& s, double* dist) const;
  /// Squared distances of n points to the kLanes slots of group g (out: n x kLanes).
  void groups(const std::size_t* points, std::size_t n, int g, double* out) const;
  double one(std::size_t i, int j) const;
  /// Margin on squared distances, far above their rounding error.
  double eps2() const noexcept { return eps2_; }
  /// Every rank applies every move (the labels are exchanged).
  static constexpr bool kPartialSums = false;
  void move(const Move& m);
  std::uint32_t size(int j) const noexcept { return n_[static_cast<std::size_t>(j)]; }
  void update(std::vector<double>& movement);
  double objective() const;
  Codebook make_codebook(const PatchParams& params, const std::vector<int>& labels) const;

 private:
  std::uint64_t kernel_sum(std::size_t i, int j) const;  // sum_d T_jd[x_id]
  void finish_tables();  // tables, b, c, inv from the counts
  const PatchSet& data_;
  SlotLayout layout_;
  int k_, kpad_;
  std::vector<std::size_t> seeds_;
  bool first_ = true;
  double eps2_ = 0;
  std::uint64_t total_kxx_ = 0;
  kernels::HikCountTables tables_;      // outputs = slots
  // per centre, original order:
  std::vector<std::uint64_t> b_, b_old_;
  std::vector<std::uint32_t> n_, n_old_;
  // per slot:
  std::vector<double> c_, inv_n_;
  std::vector<Move> moves_;
};

}  // namespace centrist::codebook::detail
