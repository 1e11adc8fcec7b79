#include "codebook/patch_set.hpp"

#include <cmath>
#include <stdexcept>

#include "core/enum_names.hpp"

namespace centrist::codebook {

CENTRIST_ENUM_NAMES(PatchNormalization, patch_normalization_from_string, "patch normalization",
                    {PatchNormalization::none, "none"}, {PatchNormalization::l1, "l1"},
                    {PatchNormalization::sqrt, "sqrt"})

void PatchParams::validate() const {
  if (scale < 1 || scale > 4096)
    throw std::invalid_argument("PatchParams: scale must be in [1, 4096], got " + std::to_string(scale));
  if (!(min_variance >= 0.0f))
    throw std::invalid_argument("PatchParams: min_variance must be >= 0, got " + std::to_string(min_variance));
}

namespace {

// The normalised value of a count h > 0 in a patch whose counts sum to `sum`.
std::uint16_t normalised_value(std::uint32_t h, std::uint32_t sum, const PatchParams& params) {
  switch (params.normalization) {
    case PatchNormalization::none: return static_cast<std::uint16_t>(h);
    case PatchNormalization::l1: {
      // round(scale * h / sum), halves up: floor((2 scale h + sum) / (2 sum)).
      // In double with a reciprocal: the quotient q <= 4096.5 comes out with
      // an error below 2^-39; adding 2^-30 lifts an integer q that came out
      // just below itself, and cannot reach the next integer from a
      // non-integer q, which is at least 1 / (2 sum) >= 2^-25 away from it:
      // the floor is exact.
      const double s = static_cast<double>(sum);
      return static_cast<std::uint16_t>((2.0 * params.scale * h + s) * (1.0 / (2.0 * s)) + 0x1.0p-30);
    }
    case PatchNormalization::sqrt:
      // IEEE sqrt and division are correctly rounded: the same values on every machine.
      return static_cast<std::uint16_t>(
          std::floor(params.scale * std::sqrt(h * (1.0 / static_cast<double>(sum))) + 0.5));
  }
  return 0;
}

// The non-zero bins of raw, compacted without branches (the pattern of
// zeros is too irregular for the branch predictor); their count, or -1 for
// a patch left out. `sum` receives the counts' total.
int nonzero_bins(const std::uint16_t* raw, float variance, const PatchParams& params, std::uint8_t* bins,
                 std::uint16_t* values, std::uint32_t& sum) {
  if (variance >= 0.0f && variance < params.min_variance) return -1;
  sum = 0;
  for (int d = 0; d < kPatchDims; ++d) sum += raw[d];
  if (sum == 0) return -1;
  int m = 0;
  for (int d = 0; d < kPatchDims; ++d) {
    bins[m] = static_cast<std::uint8_t>(d);
    values[m] = raw[d];
    m += raw[d] != 0;
  }
  return m;
}

// Drops the bins whose value rounded to zero.
int drop_zero_values(std::uint8_t* bins, std::uint16_t* values, int m) {
  int n = 0;
  for (int t = 0; t < m; ++t) {
    bins[n] = bins[t];
    values[n] = values[t];
    n += values[t] != 0;
  }
  return n > 0 ? n : -1;
}

}  // namespace

int preprocess_patch(const std::uint16_t* raw, float variance, const PatchParams& params, std::uint8_t* bins,
                     std::uint16_t* values) {
  std::uint32_t sum = 0;
  const int m = nonzero_bins(raw, variance, params, bins, values, sum);
  if (m < 0 || params.normalization == PatchNormalization::none) return m;
  for (int t = 0; t < m; ++t) values[t] = normalised_value(values[t], sum, params);
  return drop_zero_values(bins, values, m);
}

PatchValueTable::PatchValueTable(const PatchParams& params, std::uint32_t sum) : sum_(sum) {
  value_[0] = 0;
  for (std::uint32_t h = 1; h <= 256; ++h) value_[h] = sum > 0 ? normalised_value(h, sum, params) : 0;
}

namespace {

// The normalisation of m non-zero counts summing to `sum`, in place.
int normalise_counts(std::uint8_t* bins, std::uint16_t* values, int m, std::uint32_t sum, const PatchParams& params,
                     const PatchValueTable& table) {
  if (params.normalization == PatchNormalization::none) return m;
  if (sum != table.sum()) {
    for (int t = 0; t < m; ++t) values[t] = normalised_value(values[t], sum, params);
  } else {
    // Counts are at most 256 (a patch has at most 256 pixels).
    for (int t = 0; t < m; ++t) values[t] = values[t] <= 256 ? table[values[t]] : normalised_value(values[t], sum, params);
  }
  return drop_zero_values(bins, values, m);
}

}  // namespace

int preprocess_patch(const std::uint16_t* raw, float variance, const PatchParams& params, std::uint8_t* bins,
                     std::uint16_t* values, const PatchValueTable& table) {
  std::uint32_t sum = 0;
  const int m = nonzero_bins(raw, variance, params, bins, values, sum);
  if (m < 0) return m;
  return normalise_counts(bins, values, m, sum, params, table);
}

int preprocess_sparse_patch(std::uint8_t* bins, std::uint16_t* values, int nnz, float variance,
                            const PatchParams& params, const PatchValueTable& table) {
  if (variance >= 0.0f && variance < params.min_variance) return -1;
  std::uint32_t sum = 0;
  for (int t = 0; t < nnz; ++t) sum += values[t];
  if (sum == 0) return -1;
  return normalise_counts(bins, values, nnz, sum, params, table);
}

std::uint32_t PatchSet::row_sum(std::size_t i) const noexcept {
  std::uint32_t s = 0;
  const std::uint16_t* v = values(i);
  for (int k = 0, n = nnz(i); k < n; ++k) s += v[k];
  return s;
}

void PatchSet::push_back(const std::uint8_t* bins, const std::uint16_t* values, int nnz) {
  if (nnz < 0 || nnz > kPatchDims) throw std::invalid_argument("PatchSet::push_back: bad number of bins");
  std::uint32_t sum = 0;
  for (int k = 0; k < nnz; ++k) {
    if (values[k] == 0 || (k > 0 && bins[k] <= bins[k - 1]))
      throw std::invalid_argument("PatchSet::push_back: bins must ascend and values be positive");
    bins_.push_back(bins[k]);
    values_.push_back(values[k]);
    sum += values[k];
    if (values[k] > max_value_) max_value_ = values[k];
  }
  if (sum > max_row_sum_) max_row_sum_ = sum;
  offsets_.push_back(bins_.size());
}

void PatchSet::push_back_dense(const std::uint16_t* row) {
  std::uint8_t b[kPatchDims];
  std::uint16_t v[kPatchDims];
  int n = 0;
  for (int d = 0; d < kPatchDims; ++d) {
    if (row[d] == 0) continue;
    b[n] = static_cast<std::uint8_t>(d);
    v[n++] = row[d];
  }
  push_back(b, v, n);
}

void PatchSet::dense_row(std::size_t i, std::uint16_t* out) const {
  for (int d = 0; d < kPatchDims; ++d) out[d] = 0;
  const std::uint8_t* b = bins(i);
  const std::uint16_t* v = values(i);
  for (int k = 0, n = nnz(i); k < n; ++k) out[b[k]] = v[k];
}

void PatchSet::reserve(std::size_t rows, std::size_t nnz) {
  offsets_.reserve(rows + 1);
  bins_.reserve(nnz);
  values_.reserve(nnz);
}

std::size_t PatchSet::bytes() const noexcept {
  return offsets_.capacity() * sizeof(std::uint64_t) + bins_.capacity() + values_.capacity() * sizeof(std::uint16_t);
}

std::size_t append_patches(const core::DenseDescriptors& d, const PatchParams& params, PatchSet& out,
                           std::vector<bool>* kept) {
  params.validate();
  const bool has_var = d.variances.size() == d.count();
  std::uint8_t b[kPatchDims];
  std::uint16_t v[kPatchDims];
  std::size_t added = 0;
  if (kept) kept->assign(d.count(), false);
  for (std::size_t i = 0; i < d.count(); ++i) {
    const int n = preprocess_patch(d.row(i), has_var ? d.variances[i] : -1.0f, params, b, v);
    if (n < 0) continue;
    out.push_back(b, v, n);
    ++added;
    if (kept) (*kept)[i] = true;
  }
  return added;
}

}  // namespace centrist::codebook
