#include "codebook/codebook.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <numeric>
#include <stdexcept>

#include <boost/serialization/string.hpp>
#include <boost/serialization/vector.hpp>
#include <flann/flann.hpp>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "codebook/assign_kernels.hpp"

namespace centrist::codebook {

std::string to_string(CodebookKernel kernel) { return kernel == CodebookKernel::hik ? "hik" : "euclidean"; }

CodebookKernel codebook_kernel_from_string(std::string_view name) {
  if (name == "euclidean") return CodebookKernel::euclidean;
  if (name == "hik") return CodebookKernel::hik;
  throw std::invalid_argument("codebook kernel must be euclidean or hik, not '" + std::string(name) + "'");
}

std::string to_string(AssignMethod method) { return method == AssignMethod::flann ? "flann" : "exact"; }

AssignMethod assign_method_from_string(std::string_view name) {
  if (name == "exact") return AssignMethod::exact;
  if (name == "flann") return AssignMethod::flann;
  throw std::invalid_argument("assignment method must be exact or flann, not '" + std::string(name) + "'");
}

void AssignOptions::validate() const {
  if (checks < 1 || branching < 2 || candidates < 1)
    throw std::invalid_argument("AssignOptions: need checks >= 1, branching >= 2, candidates >= 1");
}

namespace detail {

// Search structures derived from a codebook's stored state (never archived).
struct AssignEngine {
  CodebookKernel kernel = CodebookKernel::euclidean;
  int k = 0;
  int kpad = 0;
  // euclidean: quantised centres, transposed (256 x kpad, exact integers as
  // floats) and row-major (K x 256), and their squared norms.
  std::vector<float> qt;
  std::vector<std::int32_t> q;
  std::vector<double> qq;
  int frac_bits = 0;
  double two_f = 2.0;   // 2^(F+1)
  double four_f = 1.0;  // 4^F
  double q_max = 0;
  // hik: tables 256 x stride_v x kpad, c_j = b_j / n_j, inv_n_j = 1 / n_j.
  int stride_v = 0;
  std::vector<std::uint32_t> table;
  std::vector<double> c, inv_n;
  double n_max = 0;
  // flann over the explicit centres, built on first use.
  std::vector<float> centres;
  mutable std::once_flag flann_once;
  mutable std::unique_ptr<flann::Index<flann::L2<float>>> flann;
  mutable int flann_branching = 0;

  // Exact distance of one sparse patch to codeword j (as assignment computes it).
  double distance2(const std::uint8_t* b, const std::uint16_t* v, int z, int j) const {
    if (kernel == CodebookKernel::euclidean) {
      double dot = 0, xx = 0;
      const std::int32_t* row = q.data() + static_cast<std::ptrdiff_t>(j) * kPatchDims;
      for (int t = 0; t < z; ++t) {
        dot += static_cast<double>(v[t]) * row[b[t]];
        xx += static_cast<double>(v[t]) * v[t];
      }
      return euclid_distance2_scaled(xx * four_f, dot, qq[static_cast<std::size_t>(j)], two_f) / four_f;
    }
    std::uint64_t a = 0, kxx = 0;
    for (int t = 0; t < z; ++t) {
      const int val = std::min<int>(v[t], stride_v - 1);
      a += table[(static_cast<std::size_t>(b[t]) * stride_v + val) * kpad + j];
      kxx += v[t];
    }
    return hik_distance2(static_cast<double>(kxx), static_cast<double>(a), c[static_cast<std::size_t>(j)],
                         inv_n[static_cast<std::size_t>(j)]);
  }

  // Scores for the arg-min over all codewords (monotone in the distance:
  // euclidean drops 4^F ||x||^2, hik drops k(x,x)); `dist` gets K values.
  // Scratch: facc (kpad floats), uacc (kpad uint32).
  void scores(const std::uint8_t* b, const std::uint16_t* v, int z, double* dist, float* facc,
              std::uint32_t* uacc) const {
    std::uint64_t sum = 0;
    for (int t = 0; t < z; ++t) sum += v[t];
    if (kernel == CodebookKernel::euclidean) {
      if (static_cast<double>(sum) * q_max < 16777216.0) {
        dot_float(b, v, z, qt.data(), kpad, facc);
        for (int j = 0; j < k; ++j) dist[j] = euclid_distance2_scaled(0.0, facc[j], qq[static_cast<std::size_t>(j)], two_f);
      } else {  // too large for exact float sums: exact in double, slowly
        for (int j = 0; j < k; ++j) {
          double dot = 0;
          const std::int32_t* row = q.data() + static_cast<std::ptrdiff_t>(j) * kPatchDims;
          for (int t = 0; t < z; ++t) dot += static_cast<double>(v[t]) * row[b[t]];
          dist[j] = euclid_distance2_scaled(0.0, dot, qq[static_cast<std::size_t>(j)], two_f);
        }
      }
      return;
    }
    bool clamp = false;
    for (int t = 0; t < z; ++t) clamp |= v[t] >= stride_v;
    if (!clamp && static_cast<double>(sum) * n_max < 4294967295.0) {
      table_sum_u32(b, v, z, table.data(), stride_v, kpad, uacc);
      for (int j = 0; j < k; ++j)
        dist[j] = hik_distance2(0.0, static_cast<double>(uacc[j]), c[static_cast<std::size_t>(j)], inv_n[static_cast<std::size_t>(j)]);
    } else {
      for (int j = 0; j < k; ++j) dist[j] = distance2(b, v, z, j) - static_cast<double>(sum);
    }
  }

  const flann::Index<flann::L2<float>>& flann_index(int branching) const {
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
};

}  // namespace detail

namespace {

constexpr std::size_t kBlock = 256;  // patches per parallel task

// Runs body(begin, end) over [0, n) in parallel blocks (serially when small).
template <typename Body>
void for_blocks(std::size_t n, const Body& body) {
  if (n <= 2 * kBlock) {
    body(std::size_t{0}, n);
    return;
  }
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, kBlock),
                    [&](const tbb::blocked_range<std::size_t>& r) { body(r.begin(), r.end()); });
}

// Assigns a block of patches produced by `patch(i, bins, values)` (returns
// nnz or -1 when left out) to words[i].
template <typename PatchFn>
void assign_block(const detail::AssignEngine& e, const AssignOptions& options, std::size_t begin, std::size_t end,
                  const PatchFn& patch, int* words) {
  std::vector<float> facc(static_cast<std::size_t>(e.kpad));
  std::vector<std::uint32_t> uacc(static_cast<std::size_t>(e.kpad));
  std::vector<double> dist(static_cast<std::size_t>(e.k));
  std::uint8_t b[kPatchDims];
  std::uint16_t v[kPatchDims];
  if (options.method == AssignMethod::exact || options.candidates >= e.k) {
    for (std::size_t i = begin; i < end; ++i) {
      const int z = patch(i, b, v);
      if (z < 0) {
        words[i] = -1;
        continue;
      }
      e.scores(b, v, z, dist.data(), facc.data(), uacc.data());
      words[i] = detail::argmin(dist.data(), e.k);
    }
    return;
  }
  const auto& index = e.flann_index(options.branching);
  const std::size_t n = end - begin;
  const auto nn = static_cast<std::size_t>(options.candidates);
  std::vector<float> query(n * kPatchDims, 0.0f);
  std::vector<int> z(n);
  std::vector<std::uint8_t> bins(n * kPatchDims);
  std::vector<std::uint16_t> vals(n * kPatchDims);
  for (std::size_t i = 0; i < n; ++i) {
    z[i] = patch(begin + i, bins.data() + i * kPatchDims, vals.data() + i * kPatchDims);
    for (int t = 0; t < z[i]; ++t) query[i * kPatchDims + bins[i * kPatchDims + t]] = vals[i * kPatchDims + t];
  }
  std::vector<int> idx(n * nn);
  std::vector<float> d2(n * nn);
  flann::Matrix<float> q(query.data(), n, kPatchDims);
  flann::Matrix<int> mi(idx.data(), n, nn);
  flann::Matrix<float> md(d2.data(), n, nn);
  flann::SearchParams sp(options.checks);
  sp.cores = 1;
  index.knnSearch(q, mi, md, nn, sp);
  for (std::size_t i = 0; i < n; ++i) {
    if (z[i] < 0) {
      words[begin + i] = -1;
      continue;
    }
    int best = -1;
    double best_d = std::numeric_limits<double>::infinity();
    for (std::size_t c = 0; c < nn; ++c) {
      const int j = idx[i * nn + c];
      if (j < 0 || j >= e.k) continue;
      const double dj = e.distance2(bins.data() + i * kPatchDims, vals.data() + i * kPatchDims, z[i], j);
      if (dj < best_d || (dj == best_d && j < best)) {
        best_d = dj;
        best = j;
      }
    }
    words[begin + i] = best >= 0 ? best : 0;
  }
}

}  // namespace

Codebook::Codebook() = default;

Codebook Codebook::euclidean(const PatchParams& params, std::vector<std::int32_t> quantised, int K, int frac_bits) {
  params.validate();
  if (K < 1) throw std::invalid_argument("Codebook::euclidean: K must be >= 1");
  if (quantised.size() != static_cast<std::size_t>(K) * kPatchDims)
    throw std::invalid_argument("Codebook::euclidean: expected K x 256 quantised values");
  if (frac_bits < 0 || frac_bits > 16) throw std::invalid_argument("Codebook::euclidean: frac_bits must be in [0, 16]");
  Codebook cb;
  cb.kernel_ = CodebookKernel::euclidean;
  cb.patch_params_ = params;
  cb.k_ = K;
  cb.frac_bits_ = frac_bits;
  cb.quantised_ = std::move(quantised);
  cb.centres_.resize(cb.quantised_.size());
  for (std::size_t i = 0; i < cb.quantised_.size(); ++i)
    cb.centres_[i] = static_cast<float>(std::ldexp(static_cast<double>(cb.quantised_[i]), -frac_bits));
  cb.finish();
  return cb;
}

Codebook Codebook::hik(const PatchParams& params, const PatchSet& patches, const std::vector<int>& labels, int K) {
  params.validate();
  if (K < 1) throw std::invalid_argument("Codebook::hik: K must be >= 1");
  if (labels.size() != patches.size()) throw std::invalid_argument("Codebook::hik: one label per patch expected");
  Codebook cb;
  cb.kernel_ = CodebookKernel::hik;
  cb.patch_params_ = params;
  cb.k_ = K;
  // Per cluster, the (bin, value) pairs of its members, counted.
  std::vector<std::vector<std::uint32_t>> keys(static_cast<std::size_t>(K));
  std::vector<double> sums(static_cast<std::size_t>(K) * kPatchDims, 0.0);
  cb.cluster_sizes_.assign(static_cast<std::size_t>(K), 0);
  for (std::size_t i = 0; i < patches.size(); ++i) {
    const int l = labels[i];
    if (l < 0) continue;
    if (l >= K) throw std::invalid_argument("Codebook::hik: label out of range");
    const auto lj = static_cast<std::size_t>(l);
    ++cb.cluster_sizes_[lj];
    const std::uint8_t* b = patches.bins(i);
    const std::uint16_t* v = patches.values(i);
    for (int t = 0; t < patches.nnz(i); ++t) {
      keys[lj].push_back(static_cast<std::uint32_t>(b[t]) << 16 | v[t]);
      sums[lj * kPatchDims + b[t]] += v[t];
    }
  }
  cb.hik_offsets_.assign(1, 0);
  for (std::size_t j = 0; j < keys.size(); ++j) {
    if (cb.cluster_sizes_[j] == 0) throw std::invalid_argument("Codebook::hik: cluster " + std::to_string(j) + " is empty");
    auto& kj = keys[j];
    std::sort(kj.begin(), kj.end());
    for (std::size_t s = 0; s < kj.size();) {
      std::size_t e = s;
      while (e < kj.size() && kj[e] == kj[s]) ++e;
      cb.hik_bins_.push_back(static_cast<std::uint8_t>(kj[s] >> 16));
      cb.hik_values_.push_back(static_cast<std::uint16_t>(kj[s] & 0xFFFF));
      cb.hik_counts_.push_back(static_cast<std::uint32_t>(e - s));
      s = e;
    }
    cb.hik_offsets_.push_back(cb.hik_bins_.size());
    std::vector<std::uint32_t>().swap(kj);
  }
  cb.centres_.resize(sums.size());
  for (std::size_t i = 0; i < sums.size(); ++i)
    cb.centres_[i] = static_cast<float>(sums[i] / cb.cluster_sizes_[i / kPatchDims]);
  cb.finish();
  return cb;
}

void Codebook::set_resolution(const core::WorkingResolution& resolution) {
  resolution.validate();
  resolution_ = resolution;
}

void Codebook::set_dense_params(const core::DenseParams& params) {
  params.validate();
  dense_params_ = params;
}

void Codebook::finish() {
  const auto K = static_cast<std::size_t>(k_);
  if (k_ < 1) throw std::runtime_error("codebook with no codewords");
  if (centres_.size() != K * kPatchDims) throw std::runtime_error("codebook centres do not match K");
  auto e = std::make_shared<detail::AssignEngine>();
  e->kernel = kernel_;
  e->k = k_;
  e->kpad = detail::padded(k_);
  e->centres = centres_;  // the engine owns copies: copies of a Codebook share it
  const auto kpad = static_cast<std::size_t>(e->kpad);
  if (kernel_ == CodebookKernel::euclidean) {
    if (quantised_.size() != K * kPatchDims || frac_bits_ < 0 || frac_bits_ > 16)
      throw std::runtime_error("euclidean codebook with inconsistent quantised centres");
    e->frac_bits = frac_bits_;
    e->two_f = std::ldexp(1.0, frac_bits_ + 1);
    e->four_f = std::ldexp(1.0, 2 * frac_bits_);
    e->q = quantised_;
    e->qt.assign(kPatchDims * kpad, 0.0f);
    e->qq.assign(K, 0.0);
    for (std::size_t j = 0; j < K; ++j) {
      for (std::size_t d = 0; d < kPatchDims; ++d) {
        const std::int32_t v = quantised_[j * kPatchDims + d];
        if (v < 0 || v > (1 << 24)) throw std::runtime_error("euclidean codebook value out of range");
        e->qt[d * kpad + j] = static_cast<float>(v);
        e->qq[j] += static_cast<double>(v) * v;
        e->q_max = std::max(e->q_max, static_cast<double>(v));
      }
    }
  } else {
    if (cluster_sizes_.size() != K || hik_offsets_.size() != K + 1 || hik_offsets_.front() != 0 ||
        hik_offsets_.back() != hik_bins_.size() || hik_values_.size() != hik_bins_.size() ||
        hik_counts_.size() != hik_bins_.size())
      throw std::runtime_error("hik codebook with inconsistent cluster tables");
    int vmax = 0;
    for (std::size_t j = 0; j < K; ++j) {
      if (hik_offsets_[j] > hik_offsets_[j + 1]) throw std::runtime_error("hik codebook offsets decrease");
      std::uint64_t members = 0;
      for (std::uint64_t t = hik_offsets_[j]; t < hik_offsets_[j + 1]; ++t) {
        if (hik_values_[t] == 0 || hik_counts_[t] == 0) throw std::runtime_error("hik codebook with a zero entry");
        vmax = std::max<int>(vmax, hik_values_[t]);
        members += hik_counts_[t];
      }
      if (cluster_sizes_[j] == 0 || members > static_cast<std::uint64_t>(cluster_sizes_[j]) * kPatchDims)
        throw std::runtime_error("hik codebook cluster sizes do not match its tables");
      e->n_max = std::max(e->n_max, static_cast<double>(cluster_sizes_[j]));
    }
    e->stride_v = vmax + 1;
    const std::size_t entries = kPatchDims * static_cast<std::size_t>(e->stride_v) * kpad;
    std::vector<std::uint32_t> counts(entries, 0);
    for (std::size_t j = 0; j < K; ++j)
      for (std::uint64_t t = hik_offsets_[j]; t < hik_offsets_[j + 1]; ++t)
        counts[(static_cast<std::size_t>(hik_bins_[t]) * e->stride_v + hik_values_[t]) * kpad + j] += hik_counts_[t];
    e->table.resize(entries);
    std::vector<std::uint64_t> b(kpad);
    detail::hik_tables_and_sums(counts.data(), e->stride_v, e->kpad, e->table.data(), b.data());
    e->c.resize(K);
    e->inv_n.resize(K);
    for (std::size_t j = 0; j < K; ++j) {
      const double n = cluster_sizes_[j];
      e->c[j] = static_cast<double>(b[j]) / n;
      e->inv_n[j] = 1.0 / n;
    }
  }
  engine_ = std::move(e);
}

const detail::AssignEngine& Codebook::engine() const {
  if (!engine_) throw std::logic_error("Codebook: the codebook is empty (train or load one first)");
  return *engine_;
}

void Codebook::assign(const core::DenseDescriptors& d, std::vector<int>& words, const AssignOptions& options) const {
  assign_histograms(d.histograms.data(), d.count(), words, d.variances.size() == d.count() ? d.variances.data() : nullptr,
                    options);
}

void Codebook::assign_histograms(const std::uint16_t* rows, std::size_t n, std::vector<int>& words,
                                 const float* variances, const AssignOptions& options) const {
  options.validate();
  const auto& e = engine();
  words.resize(n);
  const PatchParams& pp = patch_params_;
  // Every patch of one size sums to its pixel count: the first one's sum.
  std::uint32_t first_sum = 0;
  if (n > 0) first_sum = std::accumulate(rows, rows + kPatchDims, std::uint32_t{0});
  const PatchValueTable table(pp, first_sum);
  auto patch = [&](std::size_t i, std::uint8_t* b, std::uint16_t* v) {
    return preprocess_patch(rows + i * kPatchDims, variances ? variances[i] : -1.0f, pp, b, v, table);
  };
  for_blocks(n, [&](std::size_t begin, std::size_t end) { assign_block(e, options, begin, end, patch, words.data()); });
}

void Codebook::assign_packed(const PackedDescriptors& set, std::size_t image, std::vector<int>& words,
                             const AssignOptions& options) const {
  options.validate();
  const auto& e = engine();
  const PackedImageInfo& info = set.image(image);
  const std::size_t n = info.patch_count;
  words.resize(n);
  const std::uint8_t* nnz = set.nnz_minus_one().data() + info.first_patch;
  const float* variances = set.variances().data() + info.first_patch;
  std::vector<std::size_t> first(n + 1, info.first_entry);
  for (std::size_t p = 0; p < n; ++p) first[p + 1] = first[p] + nnz[p] + 1u;
  const std::uint16_t* entries = set.entries().data();
  const PatchParams& pp = patch_params_;
  const PatchValueTable table(pp, static_cast<std::uint32_t>(info.patch_size * info.patch_size));
  auto patch = [&](std::size_t i, std::uint8_t* b, std::uint16_t* v) {
    const auto z = static_cast<int>(first[i + 1] - first[i]);
    const std::uint16_t* entry = entries + first[i];
    for (int t = 0; t < z; ++t) {
      b[t] = static_cast<std::uint8_t>(entry[t] & 0xFFu);
      v[t] = static_cast<std::uint16_t>((entry[t] >> 8) + 1u);
    }
    return preprocess_sparse_patch(b, v, z, variances[i], pp, table);
  };
  for_blocks(n, [&](std::size_t begin, std::size_t end) { assign_block(e, options, begin, end, patch, words.data()); });
}

void Codebook::assign(const PatchSet& patches, std::vector<int>& words, const AssignOptions& options) const {
  options.validate();
  const auto& e = engine();
  words.resize(patches.size());
  auto patch = [&](std::size_t i, std::uint8_t* b, std::uint16_t* v) {
    const int z = patches.nnz(i);
    std::copy_n(patches.bins(i), z, b);
    std::copy_n(patches.values(i), z, v);
    return z;
  };
  for_blocks(patches.size(),
             [&](std::size_t begin, std::size_t end) { assign_block(e, options, begin, end, patch, words.data()); });
}

int Codebook::nearest(const std::uint8_t* bins, const std::uint16_t* values, int nnz) const {
  const auto& e = engine();
  std::vector<float> facc(static_cast<std::size_t>(e.kpad));
  std::vector<std::uint32_t> uacc(static_cast<std::size_t>(e.kpad));
  std::vector<double> dist(static_cast<std::size_t>(e.k));
  e.scores(bins, values, nnz, dist.data(), facc.data(), uacc.data());
  return detail::argmin(dist.data(), e.k);
}

void Codebook::distances(const std::uint8_t* bins, const std::uint16_t* values, int nnz, double* out) const {
  const auto& e = engine();
  for (int j = 0; j < e.k; ++j) out[j] = e.distance2(bins, values, nnz, j);
}

void Codebook::save(const std::filesystem::path& file, core::ArchiveFormat format) const {
  if (empty()) throw std::logic_error("Codebook::save: the codebook is empty");
  core::save_object(file, "codebook", *this, format);
}

Codebook Codebook::load(const std::filesystem::path& file) { return core::load_object<Codebook>(file, "codebook"); }

template <class Archive>
void Codebook::serialize(Archive& ar, unsigned int version) {
  using boost::serialization::make_nvp;
  std::string kernel = to_string(kernel_);
  std::string normalization = to_string(patch_params_.normalization);
  ar& make_nvp("kernel", kernel);
  ar& make_nvp("normalization", normalization);
  ar& make_nvp("scale", patch_params_.scale);
  ar& make_nvp("min_variance", patch_params_.min_variance);
  ar& make_nvp("patch_size", dense_params_.patch_size);
  ar& make_nvp("step", dense_params_.step);
  ar& make_nvp("seed", info_.seed);
  ar& make_nvp("patches", info_.patches);
  ar& make_nvp("iterations", info_.iterations);
  ar& make_nvp("objective", info_.objective);
  ar& make_nvp("converged", info_.converged);
  ar& make_nvp("k", k_);
  ar& make_nvp("centres", centres_);
  ar& make_nvp("quantised", quantised_);
  ar& make_nvp("frac_bits", frac_bits_);
  ar& make_nvp("cluster_sizes", cluster_sizes_);
  ar& make_nvp("hik_offsets", hik_offsets_);
  ar& make_nvp("hik_bins", hik_bins_);
  ar& make_nvp("hik_values", hik_values_);
  ar& make_nvp("hik_counts", hik_counts_);
  if (version >= 1) ar& make_nvp("working_resolution", resolution_.side);
  if constexpr (Archive::is_loading::value) {
    resolution_.validate();
    kernel_ = codebook_kernel_from_string(kernel);
    patch_params_.normalization = patch_normalization_from_string(normalization);
    patch_params_.validate();
    dense_params_.validate();
    finish();
  }
}

template void Codebook::serialize(boost::archive::binary_oarchive&, unsigned int);
template void Codebook::serialize(boost::archive::binary_iarchive&, unsigned int);
template void Codebook::serialize(boost::archive::text_oarchive&, unsigned int);
template void Codebook::serialize(boost::archive::text_iarchive&, unsigned int);
template void Codebook::serialize(boost::archive::xml_oarchive&, unsigned int);
template void Codebook::serialize(boost::archive::xml_iarchive&, unsigned int);

}  // namespace centrist::codebook
