#include "kernels/hik_table.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace centrist::kernels {
namespace {

// Relative precision of a float table entry (round to nearest: 2^-24), with
// a factor 2 of margin for the interpolation's own rounding.
constexpr double kStorageError = 0x1p-23;

}  // namespace

HikSumTable::HikSumTable(const HikSumEvaluator& exact, int knots) : outputs_(exact.outputs()), knots_(knots) {
  if (knots < 2) throw std::invalid_argument("HikSumTable: knots must be >= 2, got " + std::to_string(knots));
  const std::size_t D = exact.dimension();
  const std::size_t M = outputs_;
  dims_.assign(D, Dimension{});
  // Knot layout first (serial, cheap), then the values (parallel).
  std::size_t rows = 0;
  for (std::size_t d = 0; d < D; ++d) {
    std::size_t count = 0;
    const float* u = exact.dimension_values(d, &count);
    Dimension& dim = dims_[d];
    dim.lo = u[0];
    dim.hi = u[count - 1];
    const double span = static_cast<double>(dim.hi) - static_cast<double>(dim.lo);
    const bool integers = std::all_of(u, u + count, [](float v) { return std::floor(v) == v; });
    if (span == 0.0) {
      dim.count = 1;
    } else if (integers && span <= knots - 1) {
      dim.count = static_cast<std::uint32_t>(span) + 1;
      dim.step = 1.0;
    } else {
      dim.count = static_cast<std::uint32_t>(knots);
      dim.step = span / (knots - 1);
    }
    dim.inv_step = 1.0 / dim.step;
    dim.row = rows;
    rows += dim.count;
  }
  table_.assign(rows * M, 0.0f);
  slope_below_.assign(D * M, 0.0);
  bound_.assign(D * M, 0.0);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, D, 64), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t d = r.begin(); d < r.end(); ++d) {
      const Dimension& dim = dims_[d];
      std::size_t count = 0;
      const float* u = exact.dimension_values(d, &count);
      const auto knot = [&](std::size_t k) {
        return k + 1 == dim.count ? static_cast<double>(dim.hi) : static_cast<double>(dim.lo) + static_cast<double>(k) * dim.step;
      };
      float* T = table_.data() + dim.row * M;
      for (std::size_t k = 0; k < dim.count; ++k) {
        const double s = knot(k);
        for (std::size_t m = 0; m < M; ++m) T[k * M + m] = static_cast<float>(exact.dimension_term(d, m, s));
      }
      for (std::size_t m = 0; m < M; ++m) {
        slope_below_[d * M + m] = exact.slope(d, m, 0);
        double e = kStorageError * std::abs(static_cast<double>(T[m]));
        for (std::size_t k = 0; k + 1 < dim.count; ++k) {
          const double a = knot(k);
          const double b = knot(k + 1);
          // Slopes met strictly inside (a, b): indices upper_bound(a) ..
          // lower_bound(b) of the exact evaluator's slope list.
          const auto g_lo = static_cast<std::size_t>(
              std::upper_bound(u, u + count, a, [](double x, float v) { return x < static_cast<double>(v); }) - u);
          const auto g_hi = static_cast<std::size_t>(
              std::lower_bound(u, u + count, b, [](float v, double x) { return static_cast<double>(v) < x; }) - u);
          double smin = exact.slope(d, m, g_lo);
          double smax = smin;
          for (std::size_t g = g_lo + 1; g <= g_hi; ++g) {
            const double sl = exact.slope(d, m, g);
            smin = std::min(smin, sl);
            smax = std::max(smax, sl);
          }
          const double stored = std::max(std::abs(static_cast<double>(T[k * M + m])),
                                         std::abs(static_cast<double>(T[(k + 1) * M + m])));
          e = std::max(e, (b - a) * (smax - smin) / 4.0 + kStorageError * stored);
        }
        bound_[d * M + m] = e;
      }
    }
  });
  constant_.assign(M, 0.0);
  max_bound_.assign(M, 0.0);
  for (std::size_t m = 0; m < M; ++m) constant_[m] = exact.constant(m);
  for (std::size_t d = 0; d < D; ++d)
    for (std::size_t m = 0; m < M; ++m) max_bound_[m] += bound_[d * M + m];
}

// As HikSumEvaluator::evaluate: locate and prefetch the rows of a chunk of
// non-zero dimensions, then add them in dimension order.
void HikSumTable::evaluate(const float* q, double* out) const noexcept {
  constexpr std::size_t kChunk = 64;
  const std::size_t M = outputs_;
  for (std::size_t m = 0; m < M; ++m) out[m] = constant_[m];
  struct Step {
    const float* a;     // first row (knot k, or the end point)
    const double* sl;   // slope below the range, or nullptr
    double f;           // interpolation weight of the next row, or q - lo below the range
  };
  Step steps[kChunk];
  std::uint32_t idx[kChunk];
  float val[kChunk];
  const std::size_t D = dims_.size();
  for (std::size_t begin = 0; begin < D; begin += kChunk) {
    const std::size_t count = gather_nonzeros(q, begin, std::min(D, begin + kChunk), idx, val);
    for (std::size_t c = 0; c < count; ++c) {
      const std::size_t d = idx[c];
      const float s = val[c];
      const Dimension& dim = dims_[d];
      const float* T = table_.data() + dim.row * M;
      Step& st = steps[c];
      if (s <= dim.lo) {
        // Below the smallest value h is linear with the full slope.
        st = {T, slope_below_.data() + d * M, static_cast<double>(s) - static_cast<double>(dim.lo)};
      } else if (s >= dim.hi) {
        st = {T + (dim.count - 1) * M, nullptr, 0.0};
      } else {
        const double t = (static_cast<double>(s) - static_cast<double>(dim.lo)) * dim.inv_step;
        std::size_t k = static_cast<std::size_t>(t);
        if (k + 1 >= dim.count) k = dim.count - 2;
        st = {T + k * M, nullptr, t - static_cast<double>(k)};
      }
      __builtin_prefetch(st.a);
      __builtin_prefetch(st.a + 2 * M - 1);
    }
    for (std::size_t c = 0; c < count; ++c) {
      const Step& st = steps[c];
      if (st.sl != nullptr) {
        for (std::size_t m = 0; m < M; ++m) out[m] += static_cast<double>(st.a[m]) + st.f * st.sl[m];
      } else if (st.f == 0.0) {
        for (std::size_t m = 0; m < M; ++m) out[m] += static_cast<double>(st.a[m]);
      } else {
        const float* b = st.a + M;
        for (std::size_t m = 0; m < M; ++m) {
          const double va = st.a[m];
          out[m] += va + st.f * (static_cast<double>(b[m]) - va);
        }
      }
    }
  }
}

void HikSumTable::error_bound(const float* q, double* out) const noexcept {
  const std::size_t M = outputs_;
  for (std::size_t m = 0; m < M; ++m) out[m] = 0.0;
  for (std::size_t d = 0; d < dims_.size(); ++d) {
    if (q[d] == 0.0f) continue;
    for (std::size_t m = 0; m < M; ++m) out[m] += bound_[d * M + m];
  }
}

std::size_t HikSumTable::memory_bytes() const noexcept {
  return dims_.size() * sizeof(Dimension) + table_.size() * sizeof(float) +
         (slope_below_.size() + bound_.size() + constant_.size() + max_bound_.size()) * sizeof(double);
}

}  // namespace centrist::kernels
