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
//   std::vector<LaneProblem> lanes = ...;           // y and C of each sample, per lane
//   JointDcdResult r = solve_joint_dcd(S, map, lanes, DcdSettings{...}, seed);
//   double w = r.weights[k * kLanes + lane];          // mapped dimension k (k == output_dimension(): bias)
//
// Per lane the algorithm is LIBLINEAR's: random order per epoch (here one
// shared order, core::Rng(seed)), shrinking of bounded coordinates, stop
// when the projected-gradient gap is below the tolerance on all samples; a
// lane that converged stops. The lanes' arithmetic is independent and in a
// fixed order, so results do not depend on threads or on the instruction
// set the loops run with (the file is compiled without FMA contraction).
// Cost per epoch: O(nnz width kLanes) over the samples still active in some
// lane; memory: (D width + 1) kLanes doubles of weights plus 2 kLanes
// doubles and one byte per sample.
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

/// Solves up to kLanes problems on the rows of S mapped by `map` (every
/// problem's y and C have S.rows() entries).
/// @throws std::invalid_argument for more than kLanes problems or sizes that differ.
JointDcdResult solve_joint_dcd(const kernels::SparseRows& S, const HikFeatureMap& map,
                               const std::vector<LaneProblem>& problems, const DcdSettings& settings,
                               std::uint64_t seed);

}  // namespace centrist::classifiers
