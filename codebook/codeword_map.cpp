#include "codebook/codeword_map.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

#include <opencv2/imgproc.hpp>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "core/census_transform.hpp"
#include "core/random.hpp"
#include "kernels/argmin.hpp"

namespace centrist::codebook {
namespace {

constexpr int kLanes = 16;
constexpr std::int32_t kPadDistance = std::numeric_limits<std::int32_t>::max() / 2;

// Variance of `count` pixels from exact integer sums, written exactly as
// core/dense_grid.cpp computes patch variances (so the low-variance test
// agrees bit for bit).
float variance_of(double sum, double sum_sq, double count) {
  const double mean = sum / count;
  return static_cast<float>(std::max(0.0, sum_sq / count - mean * mean));
}

// Window geometry for a patch of side p: pixel x is valid when its window
// [x - p/2, x - p/2 + p) lies within image columns [1, W - 1), the pixels
// that have a census value.
struct Window {
  int p, half;
  int first(int) const { return core::kCensusBorder + half; }
  int last(int side) const { return side - core::kCensusBorder - p + half; }  // inclusive
};

}  // namespace

CodewordMapper::CodewordMapper(const Codebook& codebook) : codebook_(codebook) {
  if (codebook_.empty()) throw std::invalid_argument("CodewordMapper: the codebook is empty");
  window_ = codebook_.dense_params().patch_size;
  k_ = codebook_.size();
  kpad_ = (k_ + kLanes - 1) / kLanes * kLanes;
  const int area = window_ * window_;
  const PatchParams& pp = codebook_.patch_params();

  // Preprocessed value of a bin holding h of the window's `area` counts:
  // preprocess_patch is per bin once the total is fixed, so a two-bin
  // histogram {h, area - h} gives it exactly as assignment computes it.
  std::vector<int> value_of(static_cast<std::size_t>(area) + 1, 0);
  {
    std::uint16_t raw[kPatchDims] = {};
    std::uint8_t bins[kPatchDims];
    std::uint16_t values[kPatchDims];
    for (int h = 1; h <= area; ++h) {
      raw[0] = static_cast<std::uint16_t>(h);
      raw[1] = static_cast<std::uint16_t>(area - h);
      const int z = preprocess_patch(raw, -1.0f, pp, bins, values);
      for (int t = 0; t < z; ++t)
        if (bins[t] == 0) value_of[static_cast<std::size_t>(h)] = values[t];
    }
  }
  std::vector<int> distinct(value_of.begin(), value_of.end());
  std::sort(distinct.begin(), distinct.end());
  distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
  if (distinct.front() != 0) distinct.insert(distinct.begin(), 0);
  values_ = static_cast<int>(distinct.size());
  value_index_.resize(value_of.size());
  for (std::size_t h = 0; h < value_of.size(); ++h) {
    value_index_[h] = static_cast<int>(std::lower_bound(distinct.begin(), distinct.end(), value_of[h]) - distinct.begin());
  }

  // g_j(b, v) = d({b: v}, j) - d({}, j): the codebook's own distances.
  const auto K = static_cast<std::size_t>(k_);
  std::vector<double> base(K);
  codebook_.distances(nullptr, nullptr, 0, base.data());
  auto bin_rows = [&](int b, std::vector<double>& rows) {  // (V x K) for bin b; row 0 is zero
    rows.assign(static_cast<std::size_t>(values_) * K, 0.0);
    const auto bin = static_cast<std::uint8_t>(b);
    for (int vi = 1; vi < values_; ++vi) {
      const auto value = static_cast<std::uint16_t>(distinct[static_cast<std::size_t>(vi)]);
      double* row = rows.data() + static_cast<std::size_t>(vi) * K;
      codebook_.distances(&bin, &value, 1, row);
      for (std::size_t j = 0; j < K; ++j) row[j] -= base[j];
    }
  };
  // Pass 1: the fixed-point scale. A window's distance is A_j plus one
  // entry per bin, and its counts sum to the window area, so
  // |d_j| <= max_j |A_j| + max over count vectors (sum = area) of
  // sum_b M_b(h_b), M_b(h) = max_j |g_j(b, value(h))|: a small knapsack,
  // solved exactly by dynamic programming over the bins. (Intermediate sums
  // during an update may exceed it: uint32 arithmetic wraps exactly, only
  // the final distances must fit.)
  // (The rows are computed twice rather than kept: 256 V K doubles, 53 MB
  // for K = 200, cost more in page faults than a second pass.)
  std::vector<double> max_abs(static_cast<std::size_t>(kPatchDims) * static_cast<std::size_t>(values_), 0.0);
  tbb::parallel_for(0, kPatchDims, [&](int b) {
    std::vector<double> rows;
    bin_rows(b, rows);
    for (int vi = 0; vi < values_; ++vi) {
      double m = 0.0;
      for (std::size_t j = 0; j < K; ++j) m = std::max(m, std::abs(rows[static_cast<std::size_t>(vi) * K + j]));
      max_abs[static_cast<std::size_t>(b) * static_cast<std::size_t>(values_) + static_cast<std::size_t>(vi)] = m;
    }
  });
  std::vector<double> best(static_cast<std::size_t>(area) + 1, 0.0), next(best.size());
  if (area > 1024) {  // the knapsack would be slow: the looser sum of per-bin maxima
    double loose = 0.0;
    for (const double m : max_abs) loose = std::max(loose, m);
    best.back() = loose * kPatchDims;
  }
  for (int b = 0; b < kPatchDims && area <= 1024; ++b) {
    const double* m = max_abs.data() + static_cast<std::size_t>(b) * static_cast<std::size_t>(values_);
    for (int c = 0; c <= area; ++c) {
      double v = best[static_cast<std::size_t>(c)];
      for (int h = 1; h <= c; ++h) {
        v = std::max(v, best[static_cast<std::size_t>(c - h)] + m[value_index_[static_cast<std::size_t>(h)]]);
      }
      next[static_cast<std::size_t>(c)] = v;
    }
    best.swap(next);
  }
  double max_base = 0.0;
  for (const double a : base) max_base = std::max(max_base, std::abs(a));
  const double bound = 1.0 + max_base + best.back();
  // Largest s with bound * 2^s <= 2^30 (int32 with a factor 2 to spare for
  // the rounding of the entries).
  scale_bits_ = static_cast<int>(std::floor(30.0 - std::log2(bound)));
  scale_bits_ = std::clamp(scale_bits_, -30, 30);
  const double scale = std::ldexp(1.0, scale_bits_);

  base_.assign(static_cast<std::size_t>(kpad_), kPadDistance);
  for (std::size_t j = 0; j < K; ++j) base_[j] = static_cast<std::int32_t>(std::llround(base[j] * scale));
  // First g_j(b, v) itself (rounded to units of 2^-s) ...
  table_.assign(static_cast<std::size_t>(kPatchDims) * static_cast<std::size_t>(values_) * static_cast<std::size_t>(kpad_), 0);
  tbb::parallel_for(0, kPatchDims, [&](int b) {
    std::vector<double> rows;
    bin_rows(b, rows);
    for (int vi = 1; vi < values_; ++vi) {
      std::uint32_t* out = table_.data() + (static_cast<std::size_t>(b) * static_cast<std::size_t>(values_) +
                                             static_cast<std::size_t>(vi)) * static_cast<std::size_t>(kpad_);
      const double* row = rows.data() + static_cast<std::size_t>(vi) * K;
      for (std::size_t j = 0; j < K; ++j) out[j] = static_cast<std::uint32_t>(static_cast<std::int32_t>(std::llround(row[j] * scale)));
    }
  });

  // The table is only right if the distances are additive over bins: check
  // it on a few random sparse patches (deterministic) against the codebook.
  core::Rng rng(20090929);
  std::vector<double> direct(K);
  for (int trial = 0; trial < 8; ++trial) {
    std::uint8_t bins[24];
    std::uint16_t values[24];
    int z = 0;
    for (int b = static_cast<int>(rng.below(11)); b < kPatchDims && z < 24; b += 1 + static_cast<int>(rng.below(20))) {
      const int vi = 1 + static_cast<int>(rng.below(static_cast<std::uint64_t>(std::max(1, values_ - 1))));
      if (vi >= values_) continue;
      bins[z] = static_cast<std::uint8_t>(b);
      values[z] = static_cast<std::uint16_t>(distinct[static_cast<std::size_t>(vi)]);
      ++z;
    }
    codebook_.distances(bins, values, z, direct.data());
    for (std::size_t j = 0; j < K; ++j) {
      double sum = base_[j];
      for (int t = 0; t < z; ++t) {
        const int vi = static_cast<int>(std::lower_bound(distinct.begin(), distinct.end(), values[t]) - distinct.begin());
        sum += static_cast<std::int32_t>(table_[(static_cast<std::size_t>(bins[t]) * static_cast<std::size_t>(values_) +
                                                 static_cast<std::size_t>(vi)) * static_cast<std::size_t>(kpad_) + j]);
      }
      if (std::abs(sum - direct[j] * scale) > 0.5 * (z + 1) + 1e-6 * std::abs(direct[j] * scale) + 1.0) {
        throw std::invalid_argument("CodewordMapper: the codebook's distances are not additive over bins");
      }
    }
  }

  // ... then, per bin, the steps between consecutive values: a count that
  // moves the value by one step adds or subtracts one row, and the rows of a
  // window telescope to exactly sum_b g(b, x_b) in fixed point.
  tbb::parallel_for(0, kPatchDims, [&](int b) {
    std::uint32_t* rows = table_.data() + static_cast<std::size_t>(b) * static_cast<std::size_t>(values_) * static_cast<std::size_t>(kpad_);
    for (int vi = values_ - 1; vi >= 1; --vi) {
      std::uint32_t* hi = rows + static_cast<std::size_t>(vi) * static_cast<std::size_t>(kpad_);
      const std::uint32_t* lo = hi - kpad_;
      for (int j = 0; j < kpad_; ++j) hi[j] -= lo[j];
    }
  });
  value_step_.assign(value_index_.size(), 0);
  for (std::size_t h = 1; h < value_index_.size(); ++h) {
    value_step_[h] = value_index_[h] != value_index_[h - 1] ? 1 : 0;
    if (value_index_[h] != value_index_[h - 1] && value_index_[h] != value_index_[h - 1] + 1) {
      throw std::logic_error("CodewordMapper: the patch preprocessing is not monotone in the counts");
    }
  }
}

void CodewordMapper::map_row(const cv::Mat1b& gray, const cv::Mat1b& ct, const cv::Mat1i& sums,
                             const cv::Mat1d& squares, int y, cv::Mat1i& out, CodewordMapStats& stats) const {
  const Window w{window_, window_ / 2};
  const int x_first = w.first(gray.cols);
  const int x_last = w.last(gray.cols);
  const int p = window_;
  const int cy0 = y - w.half - core::kCensusBorder;  // first CT row of the window
  const int y0 = y - w.half;                          // first image row of the window
  const float min_variance = codebook_.patch_params().min_variance;
  const double area = static_cast<double>(p) * p;
  const auto V = static_cast<std::size_t>(values_);
  const auto kpad = static_cast<std::size_t>(kpad_);
  // Row of the step from value index vi - 1 to vi of `bin`.
  auto step_row = [&](int bin, int vi) {
    return table_.data() + (static_cast<std::size_t>(bin) * V + static_cast<std::size_t>(vi)) * kpad;
  };
  const int* value_index = value_index_.data();
  const std::uint8_t* value_step = value_step_.data();

  std::vector<std::uint16_t> hist(kPatchDims, 0);
  std::vector<const std::uint8_t*> ct_rows(static_cast<std::size_t>(p));
  for (int r = 0; r < p; ++r) ct_rows[static_cast<std::size_t>(r)] = ct.ptr(cy0 + r);
  std::vector<const std::uint32_t*> plus, minus;
  plus.reserve(static_cast<std::size_t>(2 * p));
  minus.reserve(static_cast<std::size_t>(2 * p));
  std::vector<std::uint32_t> dist(kpad);
  std::uint8_t bins[kPatchDims];
  std::uint16_t values[kPatchDims];
  int* line = out.ptr<int>(y);

  // The first window of the row, from scratch: every step up to each bin's value.
  for (int r = 0; r < p; ++r) {
    const std::uint8_t* c = ct_rows[static_cast<std::size_t>(r)] + (x_first - w.half - core::kCensusBorder);
    for (int k = 0; k < p; ++k) ++hist[c[k]];
  }
  for (std::size_t j = 0; j < kpad; ++j) dist[j] = static_cast<std::uint32_t>(base_[j]);
  int nonzero = 0;  // bins with a non-zero preprocessed value: the rounding error bound
  for (int b = 0; b < kPatchDims; ++b) {
    const int top = value_index[hist[static_cast<std::size_t>(b)]];
    nonzero += top > 0 ? 1 : 0;
    for (int vi = 1; vi <= top; ++vi) plus.push_back(step_row(b, vi));
  }
  std::int32_t best = kernels::add_rows_min(dist.data(), plus.data(), static_cast<int>(plus.size()), nullptr, 0, kpad_);
  int decided = kMapOutside;  // the codeword of the last window whose distances were compared
  bool changed = true;        // the distances changed since

  std::size_t windows = 0, excluded = 0, fallbacks = 0;
  for (int x = x_first; x <= x_last; ++x) {
    if (x > x_first) {
      // Slide right: CT column out_col leaves the window, in_col enters.
      // Each unit change of a count moves its bin's value by at most one
      // step: one row to add or subtract (a bin that loses and gains in the
      // same slide gets both, which cancel exactly).
      const int out_col = x - 1 - w.half - core::kCensusBorder;
      const int in_col = out_col + p;
      plus.clear();
      minus.clear();
      for (int r = 0; r < p; ++r) {
        const std::uint8_t* c = ct_rows[static_cast<std::size_t>(r)];
        const int a = c[out_col];
        const int b = c[in_col];
        if (a == b) continue;
        const int ha = hist[static_cast<std::size_t>(a)];
        if (value_step[ha]) {
          const int vi = value_index[ha];
          minus.push_back(step_row(a, vi));
          nonzero -= vi == 1 ? 1 : 0;
        }
        hist[static_cast<std::size_t>(a)] = static_cast<std::uint16_t>(ha - 1);
        const int hb = hist[static_cast<std::size_t>(b)] + 1;
        if (value_step[hb]) {
          const int vi = value_index[hb];
          plus.push_back(step_row(b, vi));
          nonzero += vi == 1 ? 1 : 0;
        }
        hist[static_cast<std::size_t>(b)] = static_cast<std::uint16_t>(hb);
      }
      if (!plus.empty() || !minus.empty()) {
        best = kernels::add_rows_min(dist.data(), plus.data(), static_cast<int>(plus.size()), minus.data(),
                             static_cast<int>(minus.size()), kpad_);
        changed = true;
      }
    }
    ++windows;
    if (min_variance > 0.0f) {
      const int x0 = x - w.half;
      const double s = static_cast<double>(sums(y0 + p, x0 + p)) - sums(y0, x0 + p) - sums(y0 + p, x0) + sums(y0, x0);
      const double q = squares(y0 + p, x0 + p) - squares(y0, x0 + p) - squares(y0 + p, x0) + squares(y0, x0);
      if (variance_of(s, q, area) < min_variance) {
        line[x] = kMapExcluded;
        ++excluded;
        continue;
      }
    }
    if (!changed) {  // the same preprocessed window as the last one compared: the same codeword
      line[x] = decided;
      continue;
    }
    changed = false;
    const auto* d = reinterpret_cast<const std::int32_t*>(dist.data());
    // Each table entry and the base are off by at most 1/2 unit: a distance
    // is within (nonzero + 1) / 2 units of its exact value (the codebook's
    // own double rounding is far below one unit), so codewords within
    // nonzero + 2 units of the minimum may be in either order.
    int first = 0;
    if (kernels::count_at_most(d, kpad_, best, best + nonzero + 2, &first) == 1) {
      decided = first;
    } else {
      ++fallbacks;
      const int z = preprocess_patch(hist.data(), -1.0f, codebook_.patch_params(), bins, values);
      decided = z < 0 ? kMapExcluded : codebook_.nearest(bins, values, z);
    }
    line[x] = decided;
  }
  stats.windows += windows;
  stats.excluded += excluded;
  stats.fallbacks += fallbacks;
}

cv::Mat1i CodewordMapper::map(const cv::Mat1b& gray, CodewordMapStats* stats) const {
  cv::Mat1i out(gray.rows, gray.cols, kMapOutside);
  CodewordMapStats total;
  const Window w{window_, window_ / 2};
  if (gray.rows < window_ + 2 * core::kCensusBorder || gray.cols < window_ + 2 * core::kCensusBorder) {
    if (stats) *stats = total;
    return out;  // no pixel has a full window
  }
  const cv::Mat1b ct = core::census_transform(gray);
  cv::Mat1i sums;
  cv::Mat1d squares;
  if (codebook_.patch_params().min_variance > 0.0f) cv::integral(gray, sums, squares, CV_32S, CV_64F);
  const int y_first = w.first(gray.rows);
  const int y_last = w.last(gray.rows);
  std::atomic<std::size_t> windows{0}, excluded{0}, fallbacks{0};
  tbb::parallel_for(tbb::blocked_range<int>(y_first, y_last + 1, 4), [&](const tbb::blocked_range<int>& r) {
    CodewordMapStats local;
    for (int y = r.begin(); y != r.end(); ++y) map_row(gray, ct, sums, squares, y, out, local);
    windows += local.windows;
    excluded += local.excluded;
    fallbacks += local.fallbacks;
  });
  total.windows = windows;
  total.excluded = excluded;
  total.fallbacks = fallbacks;
  if (stats) *stats = total;
  return out;
}

int codeword_at(const Codebook& codebook, const cv::Mat1b& gray, const cv::Mat1b& ct, cv::Point p) {
  const int side = codebook.dense_params().patch_size;
  const Window w{side, side / 2};
  if (p.x < w.first(gray.cols) || p.x > w.last(gray.cols) || p.y < w.first(gray.rows) || p.y > w.last(gray.rows)) {
    return kMapOutside;
  }
  std::uint16_t hist[kPatchDims] = {};
  double sum = 0.0, sum_sq = 0.0;
  for (int r = 0; r < side; ++r) {
    for (int c = 0; c < side; ++c) {
      const int y = p.y - w.half + r;
      const int x = p.x - w.half + c;
      ++hist[ct(y - core::kCensusBorder, x - core::kCensusBorder)];
      const double v = gray(y, x);
      sum += v;
      sum_sq += v * v;
    }
  }
  const float variance = variance_of(sum, sum_sq, static_cast<double>(side) * side);
  std::vector<int> words;
  codebook.assign_histograms(hist, 1, words, &variance);
  return words[0] < 0 ? kMapExcluded : words[0];
}

cv::Mat1i codeword_map_naive(const Codebook& codebook, const cv::Mat1b& gray) {
  cv::Mat1i out(gray.rows, gray.cols, kMapOutside);
  if (gray.rows < 3 || gray.cols < 3) return out;
  const cv::Mat1b ct = core::census_transform(gray);
  tbb::parallel_for(0, gray.rows, [&](int y) {
    for (int x = 0; x < gray.cols; ++x) out(y, x) = codeword_at(codebook, gray, ct, {x, y});
  });
  return out;
}

}  // namespace centrist::codebook
