#include "codebook/codebook.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include <boost/serialization/string.hpp>
#include <boost/serialization/vector.hpp>

#include "codebook/assign_engine.hpp"
#include "codebook/parallel_blocks.hpp"
#include "core/enum_names.hpp"
#include "core/serialization.hpp"

namespace centrist::codebook {

CENTRIST_ENUM_NAMES(CodebookKernel, codebook_kernel_from_string, "codebook kernel",
                    {CodebookKernel::euclidean, "euclidean"}, {CodebookKernel::hik, "hik"})

CENTRIST_ENUM_NAMES(AssignMethod, assign_method_from_string, "assignment method",
                    {AssignMethod::exact, "exact"}, {AssignMethod::flann, "flann"})

void AssignOptions::validate() const {
  if (checks < 1 || branching < 2 || candidates < 1)
    throw std::invalid_argument("AssignOptions: need checks >= 1, branching >= 2, candidates >= 1");
}

namespace {

// Patches per parallel task, scored as one batch (a larger batch reuses more
// of the HIK tables it brings into cache; an image of ~900 patches is one).
constexpr std::size_t kBlock = 512;

// Assigns the patches [begin, end) produced by `patch(i, bins, values)`
// (returns nnz, or -1 for a patch left out) to words[i], as one batch.
template <typename PatchFn>
void assign_block(const detail::AssignEngine& e, const AssignOptions& options, std::size_t begin, std::size_t end,
                  const PatchFn& patch, int* words) {
  detail::PatchBatch batch;
  batch.bins.reserve((end - begin) * 96);
  batch.values.reserve((end - begin) * 96);
  std::uint8_t b[kPatchDims];
  std::uint16_t v[kPatchDims];
  for (std::size_t i = begin; i < end; ++i) {
    const int z = patch(i, b, v);
    if (z < 0) {
      words[i] = -1;
    } else {
      batch.add(b, v, z, i);
    }
  }
  if (options.method == AssignMethod::exact || options.candidates >= e.k) {
    e.nearest(batch, words);
  } else {
    e.nearest_flann(batch, options, words);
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
  if (kernel_ == CodebookKernel::euclidean) {
    if (quantised_.size() != K * kPatchDims || frac_bits_ < 0 || frac_bits_ > 16)
      throw std::runtime_error("euclidean codebook with inconsistent quantised centres");
    engine_ = detail::euclidean_engine(quantised_, k_, frac_bits_, centres_);
    return;
  }
  if (cluster_sizes_.size() != K || hik_offsets_.size() != K + 1 || hik_offsets_.front() != 0 ||
      hik_offsets_.back() != hik_bins_.size() || hik_values_.size() != hik_bins_.size() ||
      hik_counts_.size() != hik_bins_.size())
    throw std::runtime_error("hik codebook with inconsistent cluster tables");
  for (std::size_t j = 0; j < K; ++j) {
    if (hik_offsets_[j] > hik_offsets_[j + 1]) throw std::runtime_error("hik codebook offsets decrease");
    std::uint64_t members = 0;
    for (std::uint64_t t = hik_offsets_[j]; t < hik_offsets_[j + 1]; ++t) {
      if (hik_values_[t] == 0 || hik_counts_[t] == 0) throw std::runtime_error("hik codebook with a zero entry");
      members += hik_counts_[t];
    }
    if (cluster_sizes_[j] == 0 || members > static_cast<std::uint64_t>(cluster_sizes_[j]) * kPatchDims)
      throw std::runtime_error("hik codebook cluster sizes do not match its tables");
  }
  engine_ = detail::hik_engine(hik_offsets_, hik_bins_, hik_values_, hik_counts_, cluster_sizes_, centres_);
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
  detail::parallel_blocks(n, kBlock, [&](std::size_t begin, std::size_t end) { assign_block(e, options, begin, end, patch, words.data()); });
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
  detail::parallel_blocks(n, kBlock, [&](std::size_t begin, std::size_t end) { assign_block(e, options, begin, end, patch, words.data()); });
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
  detail::parallel_blocks(patches.size(), kBlock,
             [&](std::size_t begin, std::size_t end) { assign_block(e, options, begin, end, patch, words.data()); });
}

int Codebook::nearest(const std::uint8_t* bins, const std::uint16_t* values, int nnz) const {
  const auto& e = engine();
  detail::PatchBatch batch;
  batch.add(bins, values, nnz, 0);
  int word = -1;
  e.nearest(batch, &word);
  return word;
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
  core::archive_named(ar, "kernel", kernel, "normalization", normalization);
  CENTRIST_ARCHIVE_FIELDS(ar, patch_params_, (scale)(min_variance));
  CENTRIST_ARCHIVE_FIELDS(ar, dense_params_, (patch_size)(step));
  CENTRIST_ARCHIVE_FIELDS(ar, info_, (seed)(patches)(iterations)(objective)(converged));
  core::archive_named(ar, "k", k_, "centres", centres_, "quantised", quantised_, "frac_bits", frac_bits_,
                      "cluster_sizes", cluster_sizes_, "hik_offsets", hik_offsets_, "hik_bins", hik_bins_,
                      "hik_values", hik_values_, "hik_counts", hik_counts_);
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

CENTRIST_INSTANTIATE_SERIALIZE(Codebook)

}  // namespace centrist::codebook
