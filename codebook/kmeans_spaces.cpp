#include "codebook/kmeans_spaces.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "codebook/codeword_distance.hpp"
#include "core/random.hpp"
#include "kernels/sparse_dot.hpp"

namespace centrist::codebook::detail {
namespace {

__extension__ using int128 = __int128;

// Rounding directions for the bounds: a value that is certainly >= / <= the
// exact one despite one rounding error.
inline double up(double x) { return x * (1.0 + 0x1.0p-50); }

}  // namespace

void SlotLayout::build(int k_in, const std::function<double(int, int)>& dist2) {
  k = k_in;
  kpad = padded(k);
  groups = kpad / kLanes;
  centre_of_slot.assign(static_cast<std::size_t>(kpad), -1);
  slot_of.assign(static_cast<std::size_t>(k), -1);
  std::vector<bool> placed(static_cast<std::size_t>(k), false);
  std::vector<std::pair<double, int>> near;
  int slot = 0;
  for (int lead = 0; lead < k; ++lead) {
    if (placed[static_cast<std::size_t>(lead)]) continue;
    near.clear();
    for (int j = 0; j < k; ++j)
      if (!placed[static_cast<std::size_t>(j)] && j != lead) near.emplace_back(dist2(lead, j), j);
    const std::size_t take = std::min<std::size_t>(near.size(), kLanes - 1);
    std::partial_sort(near.begin(), near.begin() + static_cast<std::ptrdiff_t>(take), near.end());
    std::vector<int> members{lead};
    for (std::size_t t = 0; t < take; ++t) members.push_back(near[t].second);
    std::sort(members.begin(), members.end());
    for (int j : members) {
      placed[static_cast<std::size_t>(j)] = true;
      centre_of_slot[static_cast<std::size_t>(slot)] = j;
      slot_of[static_cast<std::size_t>(j)] = slot++;
    }
  }
}

// ---- Euclidean -------------------------------------------------------------

EuclideanSpace::EuclideanSpace(const PatchSet& data, int k, const std::vector<std::size_t>& seeds)
    : data_(data), k_(k), kpad_(padded(k)) {
  layout_.build(k, [&](int a, int b) {
    std::uint16_t x[kPatchDims], y[kPatchDims];
    data.dense_row(seeds[static_cast<std::size_t>(a)], x);
    data.dense_row(seeds[static_cast<std::size_t>(b)], y);
    double d2 = 0;
    for (int d = 0; d < kPatchDims; ++d) d2 += (double(x[d]) - y[d]) * (double(x[d]) - y[d]);
    return d2;
  });
  // Largest F with max_row_sum * max_value * 2^F < 2^24: then every dot
  // product x . q (q <= 2^F max_value) and its partial sums are exact floats.
  const double bound = static_cast<double>(data.max_row_sum()) * std::max<int>(data.max_value(), 1);
  frac_bits_ = -1;
  for (int f = 16; f >= 0; --f) {
    if (std::ldexp(bound, f) < 16777216.0) {
      frac_bits_ = f;
      break;
    }
  }
  if (frac_bits_ < 0)
    throw std::invalid_argument("kmeans: patch values too large for exact arithmetic (max row sum " +
                                std::to_string(data.max_row_sum()) + " x max value " +
                                std::to_string(data.max_value()) + " >= 2^24); normalise the patches");
  two_f_ = std::ldexp(1.0, frac_bits_ + 1);
  const double four_f = std::ldexp(1.0, 2 * frac_bits_);
  const std::size_t n = data.size();
  xx4_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::int64_t xx = 0;
    const std::uint16_t* v = data.values(i);
    for (int t = 0; t < data.nnz(i); ++t) xx += static_cast<std::int64_t>(v[t]) * v[t];
    xx4_[i] = static_cast<double>(xx) * four_f;
  }
  const auto K = static_cast<std::size_t>(k);
  q_.assign(K * kPatchDims, 0);
  qt_.assign(kPatchDims * static_cast<std::size_t>(kpad_), 0.0f);
  // Padding slots: an infinite norm makes their distances +inf.
  qq_.assign(static_cast<std::size_t>(kpad_), std::numeric_limits<double>::infinity());
  own_.sum.assign(K * kPatchDims, 0);
  own_.sumxx.assign(K, 0);
  own_.n.assign(K, 0);
  std::vector<std::int32_t> q(kPatchDims);
  std::vector<std::uint16_t> dense(kPatchDims);
  for (std::size_t j = 0; j < K; ++j) {
    data.dense_row(seeds[j], dense.data());
    for (int d = 0; d < kPatchDims; ++d) q[static_cast<std::size_t>(d)] = static_cast<std::int32_t>(dense[static_cast<std::size_t>(d)]) << frac_bits_;
    set_centre(static_cast<int>(j), q.data());
  }
}

void EuclideanSpace::set_centre(int j, const std::int32_t* q) {
  const auto J = static_cast<std::size_t>(j);
  const auto slot = static_cast<std::size_t>(layout_.slot_of[J]);
  double qq = 0;
  for (std::size_t d = 0; d < kPatchDims; ++d) {
    q_[J * kPatchDims + d] = q[d];
    qt_[d * static_cast<std::size_t>(kpad_) + slot] = static_cast<float>(q[d]);
    qq += static_cast<double>(q[d]) * q[d];
  }
  qq_[slot] = qq;
}

void EuclideanSpace::all(std::size_t i, Scratch& s, double* dist) const {
  kernels::sparse_dot(data_.bins(i), data_.values(i), data_.nnz(i), qt_.data(), kpad_, s.acc.data());
  const double xx4 = xx4_[i];
  for (std::size_t t = 0; t < static_cast<std::size_t>(kpad_); ++t)
    dist[t] = euclid_distance2_scaled(xx4, s.acc[t], qq_[t], two_f_);
}

void EuclideanSpace::group(std::size_t i, int g, double* dist) const {
  float acc[kLanes];
  const int col = g * kLanes;
  kernels::sparse_dot_block(data_.bins(i), data_.values(i), data_.nnz(i), qt_.data(), kpad_, g, acc);
  const double xx4 = xx4_[i];
  const double* qq = qq_.data() + col;
  for (int t = 0; t < kLanes; ++t) dist[t] = euclid_distance2_scaled(xx4, acc[t], qq[t], two_f_);
}

void EuclideanSpace::groups(const std::size_t* points, std::size_t n, int g, double* out) const {
  for (std::size_t p = 0; p < n; ++p) group(points[p], g, out + p * kLanes);
}

double EuclideanSpace::one(std::size_t i, int j) const {
  const std::int32_t* q = q_.data() + static_cast<std::size_t>(j) * kPatchDims;
  const std::uint8_t* b = data_.bins(i);
  const std::uint16_t* v = data_.values(i);
  std::int64_t dot = 0;
  for (int t = 0; t < data_.nnz(i); ++t) dot += static_cast<std::int64_t>(v[t]) * q[b[t]];
  return euclid_distance2_scaled(xx4_[i], static_cast<double>(dot),
                                 qq_[static_cast<std::size_t>(layout_.slot_of[static_cast<std::size_t>(j)])], two_f_);
}

void EuclideanSpace::apply(Members& members, const Move& m) const {
  const std::uint8_t* b = data_.bins(m.point);
  const std::uint16_t* v = data_.values(m.point);
  const int z = data_.nnz(m.point);
  std::int64_t xx = 0;
  for (int t = 0; t < z; ++t) xx += static_cast<std::int64_t>(v[t]) * v[t];
  if (m.from >= 0) {
    const auto f = static_cast<std::size_t>(m.from);
    for (int t = 0; t < z; ++t) members.sum[f * kPatchDims + b[t]] -= v[t];
    members.sumxx[f] -= xx;
    --members.n[f];
  }
  const auto to = static_cast<std::size_t>(m.to);
  for (int t = 0; t < z; ++t) members.sum[to * kPatchDims + b[t]] += v[t];
  members.sumxx[to] += xx;
  ++members.n[to];
}

void EuclideanSpace::move(const Move& m) { apply(own_, m); }

void EuclideanSpace::move_everywhere(const Move& m, bool mine) {
  if (mine) apply(own_, m);
  if (combined_) apply(all_, m);
}

void EuclideanSpace::combine(core::Collective& world, std::span<std::int64_t> extra) {
  if (!world.distributed()) return;
  const std::size_t K = own_.n.size(), sums = K * kPatchDims;
  message_.resize(sums + 2 * K + extra.size());
  std::copy(own_.sum.begin(), own_.sum.end(), message_.begin());
  std::copy(own_.sumxx.begin(), own_.sumxx.end(), message_.begin() + static_cast<std::ptrdiff_t>(sums));
  std::copy(own_.n.begin(), own_.n.end(), message_.begin() + static_cast<std::ptrdiff_t>(sums + K));
  std::copy(extra.begin(), extra.end(), message_.begin() + static_cast<std::ptrdiff_t>(sums + 2 * K));
  world.sum(message_);
  const auto at = [&](std::size_t i) { return message_.begin() + static_cast<std::ptrdiff_t>(i); };
  all_.sum.assign(at(0), at(sums));
  all_.sumxx.assign(at(sums), at(sums + K));
  all_.n.assign(at(sums + K), at(sums + 2 * K));
  std::copy(at(sums + 2 * K), message_.end(), extra.begin());
  combined_ = true;
}

void EuclideanSpace::update(std::vector<double>& movement) {
  movement.assign(static_cast<std::size_t>(k_), 0.0);
  const Members& members = totals();
  std::vector<std::int32_t> q(kPatchDims);
  for (int j = 0; j < k_; ++j) {
    const auto J = static_cast<std::size_t>(j);
    const std::int64_t n = members.n[J];
    if (n == 0) continue;  // repaired by the caller before; keep the old centre
    std::int64_t moved2 = 0;
    bool same = true;
    for (std::size_t d = 0; d < kPatchDims; ++d) {
      // round(2^F sum / n), halves up, exactly.
      const std::int64_t num = (members.sum[J * kPatchDims + d] << (frac_bits_ + 1)) + n;
      q[d] = static_cast<std::int32_t>(num / (2 * n));
      const std::int64_t diff = q[d] - q_[J * kPatchDims + d];
      moved2 += diff * diff;
      same &= diff == 0;
    }
    if (same) continue;
    set_centre(j, q.data());
    movement[J] = up(std::sqrt(static_cast<double>(moved2)));
  }
}

double EuclideanSpace::objective() const {
  // sum_j [4^F sum ||x||^2 - 2^(F+1) q_j . S_j + n_j ||q_j||^2], exactly.
  const Members& members = totals();
  int128 total = 0;
  for (std::size_t j = 0; j < static_cast<std::size_t>(k_); ++j) {
    int128 qs = 0, qq = 0;
    for (std::size_t d = 0; d < kPatchDims; ++d) {
      const int128 q = q_[j * kPatchDims + d];
      qs += q * members.sum[j * kPatchDims + d];
      qq += q * q;
    }
    total += (static_cast<int128>(members.sumxx[j]) << (2 * frac_bits_)) - (qs << (frac_bits_ + 1)) +
             static_cast<int128>(members.n[j]) * qq;
  }
  return std::ldexp(static_cast<double>(total), -2 * frac_bits_) / static_cast<double>(data_.size());  // once per iteration
}

Codebook EuclideanSpace::make_codebook(const PatchParams& params) const {
  return Codebook::euclidean(params, q_, k_, frac_bits_);
}

// ---- HIK ----------------------------------------------------------------

HikSpace::HikSpace(const PatchSet& data, int k, const std::vector<std::size_t>& seeds)
    : data_(data), k_(k), kpad_(padded(k)), seeds_(seeds) {
  if (static_cast<double>(data.size()) * data.max_row_sum() >= 4294967295.0)
    throw std::invalid_argument("kmeans (hik): N x max row sum must stay below 2^32 for the exact uint32 tables (" +
                                std::to_string(data.size()) + " patches of sum up to " +
                                std::to_string(data.max_row_sum()) + "); cluster a smaller sample");
  for (std::size_t i = 0; i < data.size(); ++i) total_kxx_ += data.row_sum(i);
  eps2_ = 1e-11 * (static_cast<double>(data.max_row_sum()) + 1.0);
  layout_.build(k, [&](int a, int b) {
    std::uint16_t x[kPatchDims], y[kPatchDims];
    data.dense_row(seeds[static_cast<std::size_t>(a)], x);
    data.dense_row(seeds[static_cast<std::size_t>(b)], y);
    double d2 = 0;
    for (int d = 0; d < kPatchDims; ++d) d2 += double(x[d]) + y[d] - 2.0 * std::min(x[d], y[d]);
    return d2;
  });
  const auto K = static_cast<std::size_t>(k);
  tables_ = kernels::HikCountTables(static_cast<int>(data.max_value()) + 1, kpad_);
  n_.assign(K, 0);
  // Initial centres: the seed points themselves (clusters of one).
  for (std::size_t j = 0; j < K; ++j) {
    const std::size_t i = seeds[j];
    tables_.add(data.bins(i), data.values(i), data.nnz(i), layout_.slot_of[j]);
    n_[j] = 1;
  }
  finish_tables();
  n_old_ = n_;
  b_old_ = b_;
  // The first moves rebuild the clusters from nothing.
  tables_.clear_counts();
  std::fill(n_.begin(), n_.end(), 0u);
}

void HikSpace::finish_tables() {
  tables_.build();
  b_.assign(static_cast<std::size_t>(k_), 0);
  // Padding slots: c = +inf makes their distances +inf.
  c_.assign(static_cast<std::size_t>(kpad_), std::numeric_limits<double>::infinity());
  inv_n_.assign(static_cast<std::size_t>(kpad_), 1.0);
  for (std::size_t j = 0; j < static_cast<std::size_t>(k_); ++j) {
    const auto slot = static_cast<std::size_t>(layout_.slot_of[j]);
    b_[j] = tables_.self_sum(static_cast<int>(slot));
    c_[slot] = 0.0;
    if (n_[j] == 0) continue;
    const double n = n_[j];
    c_[slot] = static_cast<double>(b_[j]) / n;
    inv_n_[slot] = 1.0 / n;
  }
}

std::uint64_t HikSpace::kernel_sum(std::size_t i, int j) const {
  return tables_.sum(data_.bins(i), data_.values(i), data_.nnz(i), layout_.slot_of[static_cast<std::size_t>(j)]);
}

void HikSpace::all(std::size_t i, Scratch& s, double* dist) const {
  tables_.sums(data_.bins(i), data_.values(i), data_.nnz(i), s.acc.data());
  const double kxx = data_.row_sum(i);
  for (std::size_t t = 0; t < static_cast<std::size_t>(kpad_); ++t)
    dist[t] = hik_distance2(kxx, static_cast<double>(s.acc[t]), c_[t], inv_n_[t]);
}

void HikSpace::groups(const std::size_t* points, std::size_t n, int g, double* out) const {
  std::vector<kernels::SparseQuery> queries(n);
  for (std::size_t p = 0; p < n; ++p) queries[p] = {data_.bins(points[p]), data_.values(points[p]), data_.nnz(points[p])};
  std::vector<std::uint32_t> acc(n * kLanes);
  tables_.block_sums(queries.data(), n, g, acc.data());
  const double* c = c_.data() + g * kLanes;
  const double* inv = inv_n_.data() + g * kLanes;
  for (std::size_t p = 0; p < n; ++p) {
    const double kxx = data_.row_sum(points[p]);
    for (int t = 0; t < kLanes; ++t)
      out[p * kLanes + static_cast<std::size_t>(t)] =
          hik_distance2(kxx, static_cast<double>(acc[p * kLanes + static_cast<std::size_t>(t)]), c[t], inv[t]);
  }
}

double HikSpace::one(std::size_t i, int j) const {
  const auto slot = static_cast<std::size_t>(layout_.slot_of[static_cast<std::size_t>(j)]);
  return hik_distance2(data_.row_sum(i), static_cast<double>(kernel_sum(i, j)), c_[slot], inv_n_[slot]);
}

void HikSpace::move(const Move& m) {
  const std::uint8_t* b = data_.bins(m.point);
  const std::uint16_t* v = data_.values(m.point);
  const int z = data_.nnz(m.point);
  if (m.from >= 0) {
    tables_.remove(b, v, z, layout_.slot_of[static_cast<std::size_t>(m.from)]);
    --n_[static_cast<std::size_t>(m.from)];
  }
  tables_.add(b, v, z, layout_.slot_of[static_cast<std::size_t>(m.to)]);
  ++n_[static_cast<std::size_t>(m.to)];
  if (!first_) moves_.push_back(m);
}

void HikSpace::update(std::vector<double>& movement) {
  const auto K = static_cast<std::size_t>(k_);
  finish_tables();
  // cross[j] = sum_{i in old j} sum_{i' in new j} k(x_i, x_i') with the new tables:
  // = b_new - sum_{i entered j} a_j(x_i) + sum_{i left j} a_j(x_i).
  std::vector<int128> cross(K);
  if (first_) {
    for (std::size_t j = 0; j < K; ++j) cross[j] = kernel_sum(seeds_[j], static_cast<int>(j));
  } else {
    for (std::size_t j = 0; j < K; ++j) cross[j] = b_[j];
    for (const Move& m : moves_) {
      cross[static_cast<std::size_t>(m.to)] -= kernel_sum(m.point, m.to);
      cross[static_cast<std::size_t>(m.from)] += kernel_sum(m.point, m.from);
    }
  }
  // ||m_new - m_old||^2 = b/n^2 + b'/n'^2 - 2 cross/(n n'), numerator exact.
  movement.assign(K, 0.0);
  for (std::size_t j = 0; j < K; ++j) {
    const int128 n = n_[j], no = n_old_[j];
    if (n == 0 || no == 0) continue;
    const int128 num = static_cast<int128>(b_[j]) * no * no + static_cast<int128>(b_old_[j]) * n * n - 2 * cross[j] * n * no;
    if (num <= 0) continue;
    const double den = static_cast<double>(n * n) * static_cast<double>(no * no);
    movement[j] = up(up(std::sqrt(static_cast<double>(num) / den)));
  }
  first_ = false;
  moves_.clear();
  n_old_ = n_;
  b_old_ = b_;
}

double HikSpace::objective() const {
  double within = 0;
  for (std::size_t j = 0; j < static_cast<std::size_t>(k_); ++j)
    if (n_[j] > 0) within += static_cast<double>(b_[j]) / n_[j];
  return (static_cast<double>(total_kxx_) - within) / static_cast<double>(data_.size());
}

Codebook HikSpace::make_codebook(const PatchParams& params, const std::vector<int>& labels) const {
  return Codebook::hik(params, data_, labels, k_);
}

}  // namespace centrist::codebook::detail
