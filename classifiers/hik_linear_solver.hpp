// The solver behind HikLinearSvm (hik_linear_svm.hpp): dual coordinate
// descent (dual_coordinate_descent.hpp, LIBLINEAR's method with its
// shrinking) of up to kLanes binary problems on the same samples at once.
// Each visit of a sample maps its sparse row once (hik_feature_map.hpp) and
// serves every problem ("lane"): the kLanes decision values are one pass
// over the mapped row against weights stored lane-interleaved (kLanes
// doubles per mapped dimension, one SIMD vector of AVX-512), and so are the
// updates. One-vs-rest problems share all their samples, so mapping and
// memory traffic are paid once per sample instead of once per problem.
//
//   MappedRowCache rows(S, map, 1ull << 30);        // mapped once, within 1 GiB
//   std::vector<LaneProblem> lanes = ...;           // y and C of each sample, per lane
//   JointDcdResult r = solve_joint_dcd(rows, lanes, DcdSettings{...}, seed);
//   double w = r.weights[k * kLanes + lane];          // mapped dimension k (k == output_dimension(): bias)
//
// Per lane the algorithm is LIBLINEAR's: random order per epoch (here one
// shared order, core::Rng(seed)), shrinking of bounded coordinates, stop
// when the projected-gradient gap is below the tolerance on all samples; a
// lane that converged stops. The lanes' arithmetic is independent and in a
// fixed order, so results do not depend on threads or on the instruction
// set the loops run with (the file is compiled without FMA contraction).
// Cost per epoch: O(nnz width kLanes) over the samples still active in some
// lane; memory: D width kLanes floats of working weights (float: the loops
// are bound by the memory they stream; every product and sum is in double),
// 2 kLanes doubles and one byte per sample, and the MappedRowCache.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "classifiers/dual_coordinate_descent.hpp"
#include "classifiers/hik_feature_map.hpp"
#include "kernels/sparse_rows.hpp"

namespace centrist::classifiers {

/// Problems solved together (8 doubles: one AVX-512 register).
inline constexpr std::size_t kLanes = 8;

/// One binary problem on all samples: labels y_i = +1 / -1 (0: the sample is
/// not part of the problem) and bounds C_i.
struct LaneProblem {
  std::vector<std::int8_t> y;
  std::vector<double> C;
};

struct JointDcdResult {
  /// (output_dimension + 1) x kLanes, lane-interleaved: the weight of mapped
  /// dimension k in lane t at [k * kLanes + t]; row output_dimension holds
  /// the bias weight (times nothing: multiply by the bias feature B).
  std::vector<double> weights;
  std::vector<int> epochs;      ///< per lane: epochs until it converged
  std::vector<bool> converged;  ///< per lane
};

/// The mapped rows of S: those that fit `budget_bytes` (8 bytes per output,
/// the first rows in order) are mapped once, in parallel, when the cache is
/// built; the others each time they are asked for. The values are the same
/// either way (HikFeatureMap::map_row), so the budget changes time, not results.
class MappedRowCache {
 public:
  /// S and map must outlive the cache.
  MappedRowCache(const kernels::SparseRows& S, const HikFeatureMap& map, std::size_t budget_bytes);

  const kernels::SparseRows& rows() const noexcept { return S_; }
  const HikFeatureMap& map() const noexcept { return map_; }
  std::size_t cached_rows() const noexcept { return start_.size() - 1; }
  std::size_t bytes() const noexcept { return index_.size() * (sizeof(std::uint32_t) + sizeof(float)); }

  /// The outputs of row i: n indices and values, from the cache or mapped into `buffer`.
  void get(std::size_t i, MappedRow& buffer, const std::uint32_t*& index, const float*& values, std::size_t& n) const;

 private:
  const kernels::SparseRows& S_;
  const HikFeatureMap& map_;
  std::vector<std::size_t> start_{0};
  std::vector<std::uint32_t> index_;
  std::vector<float> values_;
};

/// Solves up to kLanes problems on the mapped rows (every problem's y and C
/// have one entry per row).
/// @throws std::invalid_argument for more than kLanes problems or sizes that differ.
JointDcdResult solve_joint_dcd(const MappedRowCache& rows, const std::vector<LaneProblem>& problems,
                               const DcdSettings& settings, std::uint64_t seed);

}  // namespace centrist::classifiers
