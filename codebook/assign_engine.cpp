#include "codebook/assign_engine.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "codebook/codeword_distance.hpp"
#include "kernels/argmin.hpp"
#include "kernels/sparse_dot.hpp"

namespace centrist::codebook::detail {

namespace {
// Dots per group of patches (128 KB of floats, within L2) and the largest
// group: the larger the group, the more queries read each L1-sized part of
// the table it brings in (bench_assign, 15-scene patches, K = 200, AVX2:
// 32 -> 128 patches 1.80 -> 1.85-1.87 M patches/s; 256 and 512 no faster).
constexpr std::size_t kDotGroupFloats = 32768;
constexpr std::size_t kMaxGroup = 128;
static_assert(kernels::HikCountTables::kBlock % kernels::kDotBlock == 0, "kpad is whole blocks of sparse_dot_many");
}  // namespace

void PatchBatch::clear() {
  bins.clear();
  values.clear();
  offsets.assign(1, 0);
  index.clear();
}

void PatchBatch::add(const std::uint8_t* b, const std::uint16_t* v, int nnz, std::size_t at) {
  bins.insert(bins.end(), b, b + nnz);
  values.insert(values.end(), v, v + nnz);
  offsets.push_back(static_cast<std::uint32_t>(bins.size()));
  index.push_back(at);
}

double AssignEngine::distance2(const std::uint8_t* b, const std::uint16_t* v, int z, int j) const {
  if (kernel == CodebookKernel::euclidean) {
    double dot = 0, xx = 0;
    const std::int32_t* row = q.data() + static_cast<std::ptrdiff_t>(j) * kPatchDims;
    for (int t = 0; t < z; ++t) {
      dot += static_cast<double>(v[t]) * row[b[t]];
      xx += static_cast<double>(v[t]) * v[t];
    }
    return euclid_distance2_scaled(xx * four_f, dot, qq[static_cast<std::size_t>(j)], two_f) / four_f;
  }
  const int top = tables.values_per_bin() - 1;
  std::uint64_t a = 0, kxx = 0;
  for (int t = 0; t < z; ++t) {
    const auto val = static_cast<std::uint16_t>(std::min<int>(v[t], top));  // T[v] is constant above the largest value
    a += tables.sum(b + t, &val, 1, j);
    kxx += v[t];
  }
  return hik_distance2(static_cast<double>(kxx), static_cast<double>(a), c[static_cast<std::size_t>(j)],
                       inv_n[static_cast<std::size_t>(j)]);
}

int AssignEngine::nearest_by_distances(const std::uint8_t* b, const std::uint16_t* v, int z) const {
  std::vector<double> dist(static_cast<std::size_t>(k));
  if (kernel == CodebookKernel::euclidean) {
    // Exact in double; the same score as the float path (which drops 4^F ||x||^2).
    for (int j = 0; j < k; ++j) {
      double dot = 0;
      const std::int32_t* row = q.data() + static_cast<std::ptrdiff_t>(j) * kPatchDims;
      for (int t = 0; t < z; ++t) dot += static_cast<double>(v[t]) * row[b[t]];
      dist[static_cast<std::size_t>(j)] = euclid_distance2_scaled(0.0, dot, qq[static_cast<std::size_t>(j)], two_f);
    }
  } else {
    for (int j = 0; j < k; ++j) dist[static_cast<std::size_t>(j)] = distance2(b, v, z, j);
  }
  return kernels::argmin(dist.data(), k);
}

void AssignEngine::nearest(const PatchBatch& batch, int* words) const {
  if (kernel == CodebookKernel::euclidean) {
    nearest_euclidean(batch, words);
  } else {
    nearest_hik(batch, words);
  }
}

void AssignEngine::nearest_euclidean(const PatchBatch& batch, int* words) const {
  // Groups of patches whose dots (group x kpad floats) stay in L2 beside
  // the table: sparse_dot_many reuses each L1-sized part of the table
  // across the group; their values as floats once for all the passes.
  const std::size_t group = std::clamp<std::size_t>(kDotGroupFloats / static_cast<std::size_t>(kpad), 1, kMaxGroup);
  core::AlignedVector<float> dots(group * static_cast<std::size_t>(kpad));  // aligned rows for the kernel's stores
  std::vector<float> values;
  std::vector<std::uint32_t> offsets;
  for (std::size_t first = 0; first < batch.size(); first += group) {
    const std::size_t n = std::min(group, batch.size() - first);
    const std::uint32_t begin = batch.offsets[first];
    values.assign(batch.values.begin() + begin, batch.values.begin() + batch.offsets[first + n]);
    offsets.resize(n + 1);
    for (std::size_t i = 0; i <= n; ++i) offsets[i] = batch.offsets[first + i] - begin;
    const kernels::DotQueries queries{batch.bins.data() + begin, values.data(), offsets.data(), n};
    kernels::sparse_dot_many(queries, qb.data(), kpad / kernels::kDotBlock, dots.data());
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t p = first + i;
      const std::uint16_t* v = batch.values_of(p);
      const int z = batch.nnz(p);
      std::uint64_t sum = 0;
      for (int t = 0; t < z; ++t) sum += v[t];
      int& word = words[batch.index[p]];
      if (static_cast<double>(sum) * q_max < 16777216.0) {  // every float partial sum exact
        double best = 0;
        word = kernels::nearest_scaled(dots.data() + i * static_cast<std::size_t>(kpad), qq.data(), qq_rounded.data(), two_f,
                                      k, &best);
      } else {
        word = nearest_by_distances(batch.bins_of(p), v, z);
      }
    }
  }
}

void AssignEngine::nearest_hik(const PatchBatch& batch, int* words) const {
  // The patches within the uint32 bounds and the table's value range go
  // through the tables a batch at a time; the others (values above any
  // training value, or sums that could overflow) per codeword.
  PatchBatch fast;
  const int top = tables.values_per_bin() - 1;
  for (std::size_t p = 0; p < batch.size(); ++p) {
    const std::uint16_t* v = batch.values_of(p);
    const int z = batch.nnz(p);
    std::uint64_t sum = 0;
    bool clamp = false;
    for (int t = 0; t < z; ++t) {
      sum += v[t];
      clamp |= v[t] > top;
    }
    if (!clamp && static_cast<double>(sum) * n_max < 4294967295.0) {
      fast.add(batch.bins_of(p), v, z, batch.index[p]);
    } else {
      words[batch.index[p]] = nearest_by_distances(batch.bins_of(p), v, z);
    }
  }
  if (fast.size() == 0) return;
  std::vector<kernels::SparseQuery> queries(fast.size());
  for (std::size_t p = 0; p < fast.size(); ++p) queries[p] = {fast.bins_of(p), fast.values_of(p), fast.nnz(p)};
  std::vector<double> best(fast.size());
  std::vector<int> best_index(fast.size());
  tables.nearest(queries.data(), queries.size(), c.data(), inv_n.data(), best.data(), best_index.data());
  for (std::size_t p = 0; p < fast.size(); ++p) words[fast.index[p]] = best_index[p];
}

const flann::Index<flann::L2<float>>& AssignEngine::flann_index(int branching) const {
  std::call_once(flann_once, [&] {
    // FLANN's k-means++ seeding draws from std::rand: seed it, under a lock,
    // so that the tree (and every approximate assignment) is reproducible.
    static std::mutex rand_mutex;
    std::lock_guard<std::mutex> lock(rand_mutex);
    flann::seed_random(20090929u);
    flann::Matrix<float> data(const_cast<float*>(centres.data()), static_cast<std::size_t>(k), kPatchDims);
    flann = std::make_unique<flann::Index<flann::L2<float>>>(
        data, flann::KMeansIndexParams(branching, 11, flann::FLANN_CENTERS_KMEANSPP, 0.2f));
    flann->buildIndex();
    flann_branching = branching;
  });
  if (flann_branching != branching)
    throw std::invalid_argument("Codebook::assign: the FLANN index of this codebook was built with branching " +
                                std::to_string(flann_branching));
  return *flann;
}

void AssignEngine::nearest_flann(const PatchBatch& batch, const AssignOptions& options, int* words) const {
  const auto& index = flann_index(options.branching);
  const std::size_t n = batch.size();
  if (n == 0) return;
  const auto nn = static_cast<std::size_t>(options.candidates);
  std::vector<float> query(n * kPatchDims, 0.0f);
  for (std::size_t p = 0; p < n; ++p)
    for (int t = 0; t < batch.nnz(p); ++t) query[p * kPatchDims + batch.bins_of(p)[t]] = batch.values_of(p)[t];
  std::vector<int> idx(n * nn);
  std::vector<float> d2(n * nn);
  flann::Matrix<float> qm(query.data(), n, kPatchDims);
  flann::Matrix<int> mi(idx.data(), n, nn);
  flann::Matrix<float> md(d2.data(), n, nn);
  flann::SearchParams sp(options.checks);
  sp.cores = 1;
  index.knnSearch(qm, mi, md, nn, sp);
  for (std::size_t p = 0; p < n; ++p) {
    int best = -1;
    double best_d = std::numeric_limits<double>::infinity();
    for (std::size_t c_i = 0; c_i < nn; ++c_i) {
      const int j = idx[p * nn + c_i];
      if (j < 0 || j >= k) continue;
      const double dj = distance2(batch.bins_of(p), batch.values_of(p), batch.nnz(p), j);
      if (dj < best_d || (dj == best_d && j < best)) {
        best_d = dj;
        best = j;
      }
    }
    words[batch.index[p]] = best >= 0 ? best : 0;
  }
}

std::shared_ptr<AssignEngine> euclidean_engine(const std::vector<std::int32_t>& quantised, int K, int frac_bits,
                                               const std::vector<float>& centres) {
  auto e = std::make_shared<AssignEngine>();
  e->kernel = CodebookKernel::euclidean;
  e->k = K;
  e->kpad = kernels::HikCountTables::kBlock * ((K + kernels::HikCountTables::kBlock - 1) / kernels::HikCountTables::kBlock);
  e->centres = centres;  // the engine owns copies: copies of a Codebook share it
  e->two_f = std::ldexp(1.0, frac_bits + 1);
  e->four_f = std::ldexp(1.0, 2 * frac_bits);
  e->q = quantised;
  const auto kpad = static_cast<std::size_t>(e->kpad);
  e->qb.assign(kPatchDims * kpad, 0.0f);
  e->qq.assign(static_cast<std::size_t>(K), 0.0);
  for (std::size_t j = 0; j < static_cast<std::size_t>(K); ++j) {
    for (std::size_t d = 0; d < kPatchDims; ++d) {
      const std::int32_t v = quantised[j * kPatchDims + d];
      if (v < 0 || v > (1 << 24)) throw std::runtime_error("euclidean codebook value out of range");
      e->qb[(j / kernels::kDotBlock * kPatchDims + d) * kernels::kDotBlock + j % kernels::kDotBlock] = static_cast<float>(v);
      e->qq[j] += static_cast<double>(v) * v;
      e->q_max = std::max(e->q_max, static_cast<double>(v));
    }
  }
  e->qq_rounded.assign(e->qq.begin(), e->qq.end());
  return e;
}

std::shared_ptr<AssignEngine> hik_engine(const std::vector<std::uint64_t>& offsets, const std::vector<std::uint8_t>& bins,
                                         const std::vector<std::uint16_t>& values,
                                         const std::vector<std::uint32_t>& counts,
                                         const std::vector<std::uint32_t>& cluster_sizes,
                                         const std::vector<float>& centres) {
  auto e = std::make_shared<AssignEngine>();
  e->kernel = CodebookKernel::hik;
  e->k = static_cast<int>(cluster_sizes.size());
  e->centres = centres;
  int vmax = 0;
  for (const std::uint16_t v : values) vmax = std::max<int>(vmax, v);
  e->tables = kernels::HikCountTables::from_sparse_counts(vmax + 1, e->k, offsets.data(), bins.data(), values.data(),
                                                          counts.data());
  e->kpad = e->tables.padded_outputs();
  for (const std::uint32_t n : cluster_sizes) e->n_max = std::max(e->n_max, static_cast<double>(n));
  const auto kpad = static_cast<std::size_t>(e->kpad);
  e->c.assign(kpad, std::numeric_limits<double>::infinity());  // padding never wins
  e->inv_n.assign(kpad, 1.0);
  for (std::size_t j = 0; j < cluster_sizes.size(); ++j) {
    const double n = cluster_sizes[j];
    e->c[j] = static_cast<double>(e->tables.self_sum(static_cast<int>(j))) / n;
    e->inv_n[j] = 1.0 / n;
  }
  return e;
}

}  // namespace centrist::codebook::detail
