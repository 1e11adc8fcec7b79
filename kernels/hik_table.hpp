// Lookup-table approximation of weighted HIK sums (Maji, Berg & Malik,
// CVPR 2008, section 4; SPEC 4a): each h_dm(s) = sum_j A(j, m) min(s, x_jd)
// is piecewise linear in s, so it is sampled at `knots` evenly spaced points
// between the smallest and largest x_jd and interpolated linearly. Outside
// that range h_dm is linear and is extended exactly. A query then costs O(1)
// per non-zero dimension and output (no search at all).
//
//   HikSumEvaluator exact(support_vectors, coefficients);
//   HikSumTable table(exact, 32);
//   table.evaluate(q, f.data());                       // ~f_m(q)
//   table.error_bound(q, bound.data());                // |error| <= bound[m]
//
// Integer data: when all of a dimension's values are integers spanning at
// most knots - 1, the knots are the integers themselves and the table is
// exact for every query (h_dm has no break point between consecutive
// integers). Bag-of-words counts, and libHIK's histograms scaled to 128,
// take this path.
//
// Error bound. On a knot interval of width w over which the slope of h_dm
// varies by V (the slope is sum of A over x_jd >= s, so V is at most the sum
// of |A(j, m)| over the x_jd inside the interval), linear interpolation is
// off by at most w V / 4 (the interpolant and h_dm share end points and
// their slopes differ by at most V). Each dimension d gets the bound
// e_dm = max over its intervals of (w V / 4 + 2^-23 max |table entry|), the
// second term covering the float storage of the table; then
//   |table f_m(q) - exact f_m(q)| <= sum over d with q_d != 0 of e_dm,
// which error_bound() returns per query and max_error_bound() for all d.
// The bound is tested on random data and measured in benchmarks/kernels.
//
// Memory: (sum over dimensions of their knot counts) x M floats, plus
// d x M doubles (slopes below the range) and d x M doubles (bounds): at most
// d (knots M 4 + M 16) bytes, 15 MB for d = 6200, M = 15 and 32 knots;
// 3.4 MB for bag-of-words counts, whose dimensions mostly take the integer
// path with a few knots. Building: O(d knots M log u).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "kernels/fast_hik.hpp"

namespace centrist::kernels {

class HikSumTable {
 public:
  HikSumTable() = default;
  /// @throws std::invalid_argument for knots < 2.
  HikSumTable(const HikSumEvaluator& exact, int knots);

  std::size_t dimension() const noexcept { return dims_.size(); }
  std::size_t outputs() const noexcept { return outputs_; }
  int knots() const noexcept { return knots_; }

  /// out[m] ~ f_m(q) for a dense query of dimension() floats.
  void evaluate(const float* q, double* out) const noexcept;
  /// out[m] = the bound on |evaluate(q)[m] - exact f_m(q)|.
  void error_bound(const float* q, double* out) const noexcept;
  /// Bound for any query: sum over all dimensions of e_dm.
  const std::vector<double>& max_error_bound() const noexcept { return max_bound_; }

  std::size_t memory_bytes() const noexcept;

 private:
  struct Dimension {
    float lo = 0;           // smallest and largest value (the knot range)
    float hi = 0;
    double step = 1;        // knot spacing (1 on the integer path)
    double inv_step = 1;
    std::uint32_t count = 0;  // knots of this dimension (>= 1)
    std::size_t row = 0;      // first row in table_
  };
  std::size_t outputs_ = 0;
  int knots_ = 0;
  std::vector<Dimension> dims_;
  std::vector<float> table_;          // row = knot: M values h_dm(knot) - h_dm(0)
  std::vector<double> slope_below_;   // d x M
  std::vector<double> bound_;         // d x M: e_dm
  std::vector<double> constant_;      // M: f_m(0)
  std::vector<double> max_bound_;     // M
};

}  // namespace centrist::kernels
