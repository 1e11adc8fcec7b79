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
#include "core/patch_variance.hpp"
#include "core/random.hpp"
#include "kernels/argmin.hpp"

namespace centrist::codebook {
namespace {

constexpr int kLanes = 16;
constexpr std::int32_t kPadDistance = std::numeric_limits<std::int32_t>::max() / 2;

// Window geometry for a patch of side p: pixel x is valid when its window
// [x - p/2, x - p/2 + p) lies within image columns [1, W - 1), the pixels
// that have a census value.
struct Window {
  int p, half;
  int first(int) const { return core::kCensusBorder + half; }
  int last(int side) const { return side - core::kCensusBorder - p + half; }  // inclusive
};

// The distinct preprocessed values a window's bin can take, and for each
// count h in [0, area] the index of its value among them. preprocess_patch
// is per bin once the total is fixed, so a two-bin histogram {h, area - h}
// gives each value exactly as assignment computes it.
struct ValueLevels {
  std::vector<int> distinct;     // ascending, distinct[0] = 0
  std::vector<int> index_of;     // count h -> index into distinct
};

ValueLevels value_levels(int area, const PatchParams& pp) {
  std::vector<int> value_of(static_cast<std::size_t>(area) + 1, 0);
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
  ValueLevels levels;
  levels.distinct = value_of;
  std::sort(levels.distinct.begin(), levels.distinct.end());
  levels.distinct.erase(std::unique(levels.distinct.begin(), levels.distinct.end()), levels.distinct.end());
  if (levels.distinct.front() != 0) levels.distinct.insert(levels.distinct.begin(), 0);
  levels.index_of.resize(value_of.size());
  for (std::size_t h = 0; h < value_of.size(); ++h)
    levels.index_of[h] = static_cast<int>(std::lower_bound(levels.distinct.begin(), levels.distinct.end(), value_of[h]) -
                                          levels.distinct.begin());
  return levels;
}

// g_j(b, v) = d({b: v}, j) - d({}, j) for every value index v of bin b
// (V x K, row 0 zero): the codebook's own distances, so that the mapper
// never re-implements a kernel.
void distance_rows(const Codebook& cb, int b, const std::vector<int>& distinct, const std::vector<double>& base,
                   std::vector<double>& rows) {
  const std::size_t K = base.size();
  rows.assign(distinct.size() * K, 0.0);
  const auto bin = static_cast<std::uint8_t>(b);
  for (std::size_t vi = 1; vi < distinct.size(); ++vi) {
    const auto value = static_cast<std::uint16_t>(distinct[vi]);
    double* row = rows.data() + vi * K;
    cb.distances(&bin, &value, 1, row);
    for (std::size_t j = 0; j < K; ++j) row[j] -= base[j];
  }
}

// The fixed-point scale exponent s. A window's distance is A_j plus one
// entry per bin, and its counts sum to the window area, so
// |d_j| <= max_j |A_j| + max over count vectors (sum = area) of
// sum_b M_b(h_b), M_b(h) = max_j |g_j(b, value(h))|: a small knapsack,
// solved exactly by dynamic programming over the bins. (Intermediate sums
// during an update may exceed it: uint32 arithmetic wraps exactly, only the
// final distances must fit.) The rows are computed here and again for the
// table rather than kept: 256 V K doubles, 53 MB for K = 200, cost more in
// page faults than a second pass.
int scale_exponent(const Codebook& cb, const ValueLevels& levels, const std::vector<double>& base, int area) {
  const std::size_t V = levels.distinct.size(), K = base.size();
  std::vector<double> max_abs(static_cast<std::size_t>(kPatchDims) * V, 0.0);
  tbb::parallel_for(0, kPatchDims, [&](int b) {
    std::vector<double> rows;
    distance_rows(cb, b, levels.distinct, base, rows);
    for (std::size_t vi = 0; vi < V; ++vi) {
      double m = 0.0;
      for (std::size_t j = 0; j < K; ++j) m = std::max(m, std::abs(rows[vi * K + j]));
      max_abs[static_cast<std::size_t>(b) * V + vi] = m;
    }
  });
  std::vector<double> best(static_cast<std::size_t>(area) + 1, 0.0), next(best.size());
  if (area > 1024) {  // the knapsack would be slow: the looser sum of per-bin maxima
    double loose = 0.0;
    for (const double m : max_abs) loose = std::max(loose, m);
    best.back() = loose * kPatchDims;
  }
  for (int b = 0; b < kPatchDims && area <= 1024; ++b) {
    const double* m = max_abs.data() + static_cast<std::size_t>(b) * V;
    for (int c = 0; c <= area; ++c) {
      double v = best[static_cast<std::size_t>(c)];
      for (int h = 1; h <= c; ++h)
        v = std::max(v, best[static_cast<std::size_t>(c - h)] + m[levels.index_of[static_cast<std::size_t>(h)]]);
      next[static_cast<std::size_t>(c)] = v;
    }
    best.swap(next);
  }
  double max_base = 0.0;
  for (const double a : base) max_base = std::max(max_base, std::abs(a));
  const double bound = 1.0 + max_base + best.back();
  // Largest s with bound * 2^s <= 2^30 (int32 with a factor 2 to spare for
  // the rounding of the entries).
  return std::clamp(static_cast<int>(std::floor(30.0 - std::log2(bound))), -30, 30);
}

// The table is only right if the distances are additive over bins: checked
// on a few random sparse patches (deterministic) against the codebook.
// `entry(b, vi, j)` is the table's fixed-point g_j(b, value vi).
template <class Entry>
void check_additive(const Codebook& cb, const std::vector<int>& distinct, const std::vector<std::int32_t>& base,
                    double scale, const Entry& entry) {
  const auto V = static_cast<int>(distinct.size());
  core::Rng rng(20090929);
  std::vector<double> direct(static_cast<std::size_t>(cb.size()));
  for (int trial = 0; trial < 8; ++trial) {
    std::uint8_t bins[24];
    std::uint16_t values[24];
    int vis[24];
    int z = 0;
    for (int b = static_cast<int>(rng.below(11)); b < kPatchDims && z < 24; b += 1 + static_cast<int>(rng.below(20))) {
      const int vi = 1 + static_cast<int>(rng.below(static_cast<std::uint64_t>(std::max(1, V - 1))));
      if (vi >= V) continue;
      bins[z] = static_cast<std::uint8_t>(b);
      values[z] = static_cast<std::uint16_t>(distinct[static_cast<std::size_t>(vi)]);
      vis[z] = vi;
      ++z;
    }
    cb.distances(bins, values, z, direct.data());
    for (std::size_t j = 0; j < direct.size(); ++j) {
      double sum = base[j];
      for (int t = 0; t < z; ++t) sum += entry(bins[t], vis[t], j);
      if (std::abs(sum - direct[j] * scale) > 0.5 * (z + 1) + 1e-6 * std::abs(direct[j] * scale) + 1.0)
        throw std::invalid_argument("CodewordMapper: the codebook's distances are not additive over bins");
    }
  }
}

}  // namespace

CodewordMapper::CodewordMapper(const Codebook& codebook) : codebook_(codebook) {
  if (codebook_.empty()) throw std::invalid_argument("CodewordMapper: the codebook is empty");
  window_ = codebook_.dense_params().patch_size;
  k_ = codebook_.size();
  kpad_ = (k_ + kLanes - 1) / kLanes * kLanes;
  const int area = window_ * window_;
  const ValueLevels levels = value_levels(area, codebook_.patch_params());
  values_ = static_cast<int>(levels.distinct.size());
  value_index_ = levels.index_of;

  const auto K = static_cast<std::size_t>(k_), V = static_cast<std::size_t>(values_), kpad = static_cast<std::size_t>(kpad_);
  std::vector<double> base(K);
  codebook_.distances(nullptr, nullptr, 0, base.data());
  scale_bits_ = scale_exponent(codebook_, levels, base, area);
  const double scale = std::ldexp(1.0, scale_bits_);
  base_.assign(kpad, kPadDistance);
  for (std::size_t j = 0; j < K; ++j) base_[j] = static_cast<std::int32_t>(std::llround(base[j] * scale));
  // First g_j(b, v) itself (rounded to units of 2^-s) ...
  table_.assign(static_cast<std::size_t>(kPatchDims) * V * kpad, 0);
  tbb::parallel_for(0, kPatchDims, [&](int b) {
    std::vector<double> rows;
    distance_rows(codebook_, b, levels.distinct, base, rows);
    for (std::size_t vi = 1; vi < V; ++vi) {
      std::uint32_t* out = table_.data() + (static_cast<std::size_t>(b) * V + vi) * kpad;
      for (std::size_t j = 0; j < K; ++j)
        out[j] = static_cast<std::uint32_t>(static_cast<std::int32_t>(std::llround(rows[vi * K + j] * scale)));
    }
  });
  check_additive(codebook_, levels.distinct, base_, scale, [&](int b, int vi, std::size_t j) {
    return static_cast<std::int32_t>(table_[(static_cast<std::size_t>(b) * V + static_cast<std::size_t>(vi)) * kpad + j]);
  });
  // ... then, per bin, the steps between consecutive values: a count that
  // moves the value by one step adds or subtracts one row, and the rows of a
  // window telescope to exactly sum_b g(b, x_b) in fixed point.
  tbb::parallel_for(0, kPatchDims, [&](int b) {
    std::uint32_t* rows = table_.data() + static_cast<std::size_t>(b) * V * kpad;
    for (std::size_t vi = V - 1; vi >= 1; --vi)
      for (std::size_t j = 0; j < kpad; ++j) rows[vi * kpad + j] -= rows[(vi - 1) * kpad + j];
  });
  value_step_.assign(value_index_.size(), 0);
  for (std::size_t h = 1; h < value_index_.size(); ++h) {
    value_step_[h] = value_index_[h] != value_index_[h - 1] ? 1 : 0;
    if (value_index_[h] != value_index_[h - 1] && value_index_[h] != value_index_[h - 1] + 1)
      throw std::logic_error("CodewordMapper: the patch preprocessing is not monotone in the counts");
  }
}

namespace {

// The running distances of the window sliding along one row of a map: the
// window's histogram, its K fixed-point distances, and the table rows that
// move them (see the header).
class SlidingWindow {
 public:
  SlidingWindow(const std::uint32_t* steps, int values, int kpad, const int* value_index,
                const std::uint8_t* value_step, int p)
      : steps_(steps), values_(values), kpad_(kpad), value_index_(value_index), value_step_(value_step), p_(p),
        hist_(kPatchDims, 0), dist_(static_cast<std::size_t>(kpad)) {
    plus_.reserve(static_cast<std::size_t>(2 * p));
    minus_.reserve(static_cast<std::size_t>(2 * p));
  }

  // The first window (CT columns [col, col + p) of `rows`), from scratch:
  // every step up to each bin's value.
  void start(const std::vector<const std::uint8_t*>& rows, int col, const std::vector<std::int32_t>& base) {
    for (const std::uint8_t* r : rows)
      for (int k = 0; k < p_; ++k) ++hist_[r[col + k]];
    for (std::size_t j = 0; j < dist_.size(); ++j) dist_[j] = static_cast<std::uint32_t>(base[j]);
    nonzero_ = 0;
    plus_.clear();
    for (int b = 0; b < kPatchDims; ++b) {
      const int top = value_index_[hist_[static_cast<std::size_t>(b)]];
      nonzero_ += top > 0 ? 1 : 0;
      for (int vi = 1; vi <= top; ++vi) plus_.push_back(step(b, vi));
    }
    best_ = kernels::add_rows_min(dist_.data(), plus_.data(), static_cast<int>(plus_.size()), nullptr, 0, kpad_);
  }

  // One column right: CT column out_col leaves, out_col + p enters. Each
  // unit change of a count moves its bin's value by at most one step: one
  // row to add or subtract (a bin that loses and gains in the same slide
  // gets both, which cancel exactly). Returns whether the distances changed.
  bool slide(const std::vector<const std::uint8_t*>& rows, int out_col) {
    plus_.clear();
    minus_.clear();
    for (const std::uint8_t* c : rows) {
      const int a = c[out_col];
      const int b = c[out_col + p_];
      if (a == b) continue;
      const int ha = hist_[static_cast<std::size_t>(a)];
      if (value_step_[ha]) {
        minus_.push_back(step(a, value_index_[ha]));
        nonzero_ -= value_index_[ha] == 1 ? 1 : 0;
      }
      hist_[static_cast<std::size_t>(a)] = static_cast<std::uint16_t>(ha - 1);
      const int hb = hist_[static_cast<std::size_t>(b)] + 1;
      if (value_step_[hb]) {
        plus_.push_back(step(b, value_index_[hb]));
        nonzero_ += value_index_[hb] == 1 ? 1 : 0;
      }
      hist_[static_cast<std::size_t>(b)] = static_cast<std::uint16_t>(hb);
    }
    if (plus_.empty() && minus_.empty()) return false;
    best_ = kernels::add_rows_min(dist_.data(), plus_.data(), static_cast<int>(plus_.size()), minus_.data(),
                                  static_cast<int>(minus_.size()), kpad_);
    return true;
  }

  // The nearest codeword, or -1 when the fixed-point distances cannot tell:
  // each table entry and the base are off by at most 1/2 unit, so a
  // distance is within (nonzero + 1) / 2 units of its exact value (the
  // codebook's own double rounding is far below one unit), and codewords
  // within nonzero + 2 units of the minimum may be in either order.
  int nearest() const {
    int first = 0;
    const auto* d = reinterpret_cast<const std::int32_t*>(dist_.data());
    return kernels::count_at_most(d, kpad_, best_, best_ + nonzero_ + 2, &first) == 1 ? first : -1;
  }

  const std::uint16_t* histogram() const { return hist_.data(); }

 private:
  // Row of the step from value index vi - 1 to vi of `bin`.
  const std::uint32_t* step(int bin, int vi) const {
    return steps_ + (static_cast<std::size_t>(bin) * static_cast<std::size_t>(values_) + static_cast<std::size_t>(vi)) *
                        static_cast<std::size_t>(kpad_);
  }

  const std::uint32_t* steps_;
  int values_, kpad_;
  const int* value_index_;
  const std::uint8_t* value_step_;
  int p_;
  std::vector<std::uint16_t> hist_;
  std::vector<std::uint32_t> dist_;
  std::vector<const std::uint32_t*> plus_, minus_;
  int nonzero_ = 0;  // bins with a non-zero preprocessed value: the rounding error bound
  std::int32_t best_ = 0;
};

}  // namespace

void CodewordMapper::map_row(const cv::Mat1b& gray, const cv::Mat1b& ct, const cv::Mat1i& sums,
                             const cv::Mat1d& squares, int y, cv::Mat1i& out, CodewordMapStats& stats) const {
  const Window w{window_, window_ / 2};
  const int x_first = w.first(gray.cols);
  const int x_last = w.last(gray.cols);
  const int p = window_;
  const int y0 = y - w.half;  // first image row of the window
  const float min_variance = codebook_.patch_params().min_variance;
  const double area = static_cast<double>(p) * p;
  std::vector<const std::uint8_t*> ct_rows(static_cast<std::size_t>(p));
  for (int r = 0; r < p; ++r) ct_rows[static_cast<std::size_t>(r)] = ct.ptr(y0 - core::kCensusBorder + r);
  SlidingWindow window(table_.data(), values_, kpad_, value_index_.data(), value_step_.data(), p);
  window.start(ct_rows, x_first - w.half - core::kCensusBorder, base_);
  int decided = kMapOutside;  // the codeword of the last window whose distances were compared
  bool changed = true;        // the distances changed since
  int* line = out.ptr<int>(y);
  std::uint8_t bins[kPatchDims];
  std::uint16_t values[kPatchDims];
  for (int x = x_first; x <= x_last; ++x) {
    if (x > x_first) changed |= window.slide(ct_rows, x - 1 - w.half - core::kCensusBorder);
    ++stats.windows;
    if (min_variance > 0.0f) {
      const int x0 = x - w.half;
      const double s = static_cast<double>(sums(y0 + p, x0 + p)) - sums(y0, x0 + p) - sums(y0 + p, x0) + sums(y0, x0);
      const double q = squares(y0 + p, x0 + p) - squares(y0, x0 + p) - squares(y0 + p, x0) + squares(y0, x0);
      if (core::patch_variance(s, q, area) < min_variance) {
        line[x] = kMapExcluded;
        ++stats.excluded;
        continue;
      }
    }
    if (changed) {  // else the same preprocessed window as the last one compared: the same codeword
      changed = false;
      decided = window.nearest();
      if (decided < 0) {
        ++stats.fallbacks;
        const int z = preprocess_patch(window.histogram(), -1.0f, codebook_.patch_params(), bins, values);
        decided = z < 0 ? kMapExcluded : codebook_.nearest(bins, values, z);
      }
    }
    line[x] = decided;
  }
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
  const float variance = core::patch_variance(sum, sum_sq, static_cast<double>(side) * side);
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
