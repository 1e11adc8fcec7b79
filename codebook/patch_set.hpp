// Patch preprocessing shared by codebook training and encoding, and the
// compact sparse store of preprocessed patches that k-means runs on.
//
// A dense CENTRIST patch is a 256-bin histogram of census-transform values
// (core/dense_grid.hpp). Before clustering or assignment each patch is
//  1. flagged and left out when its pixel variance is below `min_variance`
//     (libHIK leaves out nearly uniform patches, variance < 5: SPEC 4);
//  2. normalised to small integers (PatchNormalization):
//       none : the raw counts (a 16x16 patch sums to 256);
//       l1   : round(scale * h_d / sum(h)), half up: sums to about `scale`
//              (libHIK: about 128, so HIK tables need 129 entries);
//       sqrt : round(scale * sqrt(h_d / sum(h))): the square-rooted
//              (Hellinger) histogram, unit L2 norm times `scale`.
// Values stay integers so that the HIK tables are small and every distance
// of k-means is computed exactly (see kmeans.hpp).
//
//   PatchParams pp;                                       // sqrt, 128, variance >= 5
//   PatchSet set;
//   append_patches(descriptors, pp, set);                 // keeps the valid patches
//   for (std::size_t i = 0; i < set.size(); ++i) use(set.bins(i), set.values(i), set.nnz(i));
//
// Layout: CSR, one patch per row: for row i, nnz(i) non-zero bins in
// ascending order (`bins`, uint8) and their values (`values`, uint16).
// CENTRIST patches have ~75 non-zero bins of 256 on 15-scene, so a row costs
// ~230 bytes instead of 512 for a dense uint16 row. Preprocessing costs
// O(256) per patch.
//
// Why not PackedDescriptors: k-means and assignment read each patch many
// times, so the values are stored ready to use (normalised, low-variance
// patches left out, bins and values in separate arrays for the vector
// loops) rather than packed as raw counts.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "core/dense_grid.hpp"

namespace centrist::codebook {

enum class PatchNormalization { none, l1, sqrt };
std::string to_string(PatchNormalization n);
/// @throws std::invalid_argument for a name other than none, l1, sqrt.
PatchNormalization patch_normalization_from_string(std::string_view name);

struct PatchParams {
  /// Our choice: square-rooted histograms (SPEC 4 notes they add accuracy;
  /// the Euclidean distance of square roots is the Hellinger distance,
  /// which suits histograms). Evidence: docs/experiments.md.
  PatchNormalization normalization = PatchNormalization::sqrt;
  int scale = 128;             ///< l1: target sum; sqrt: target L2 norm (libHIK: ~128)
  float min_variance = 5.0f;   ///< patches with pixel variance below are left out (libHIK); 0 keeps all
  /// @throws std::invalid_argument unless 1 <= scale <= 4096 and min_variance >= 0.
  void validate() const;
  bool operator==(const PatchParams&) const = default;
};

inline constexpr int kPatchDims = core::kCentristBins;  // 256

/// Preprocesses one raw 256-bin histogram. Writes the non-zero bins
/// (ascending) and values to `bins`/`values` (each of room for 256) and
/// returns their count, or -1 when the patch is left out (variance below
/// params.min_variance, or an all-zero histogram). `variance` < 0 means
/// unknown: the variance test is skipped.
int preprocess_patch(const std::uint16_t* raw, float variance, const PatchParams& params, std::uint8_t* bins,
                     std::uint16_t* values);

/// The normalised value of every count 0..256 for patches whose counts sum
/// to `sum` (the value of a bin depends only on its count and the sum, and
/// every patch of one size has the same sum: its pixel count). Built once
/// per batch of patches, it turns preprocess_patch's square root (or
/// division) per bin into a lookup; the values are the same numbers.
class PatchValueTable {
 public:
  PatchValueTable(const PatchParams& params, std::uint32_t sum);
  std::uint32_t sum() const noexcept { return sum_; }
  std::uint16_t operator[](std::uint16_t count) const noexcept { return value_[count]; }

 private:
  std::uint32_t sum_;
  std::uint16_t value_[257];
};

/// preprocess_patch of a patch given by its non-zero counts (bins ascending,
/// nnz of them), in place: the same bins and values as preprocess_patch of
/// the dense histogram, without scanning its 256 bins.
int preprocess_sparse_patch(std::uint8_t* bins, std::uint16_t* values, int nnz, float variance,
                            const PatchParams& params, const PatchValueTable& table);

/// preprocess_patch, with the values of patches that sum to table.sum() looked
/// up in `table` (made with the same params); others are computed.
int preprocess_patch(const std::uint16_t* raw, float variance, const PatchParams& params, std::uint8_t* bins,
                     std::uint16_t* values, const PatchValueTable& table);

/// Sparse store of preprocessed patches (see the file comment).
class PatchSet {
 public:
  std::size_t size() const noexcept { return offsets_.size() - 1; }
  bool empty() const noexcept { return size() == 0; }
  int nnz(std::size_t i) const noexcept { return static_cast<int>(offsets_[i + 1] - offsets_[i]); }
  const std::uint8_t* bins(std::size_t i) const noexcept { return bins_.data() + offsets_[i]; }
  const std::uint16_t* values(std::size_t i) const noexcept { return values_.data() + offsets_[i]; }
  /// Sum of the values of row i (the HIK self-similarity k(x, x)).
  std::uint32_t row_sum(std::size_t i) const noexcept;
  /// Largest value of any row (0 when empty).
  std::uint16_t max_value() const noexcept { return max_value_; }
  /// Largest row sum (0 when empty).
  std::uint32_t max_row_sum() const noexcept { return max_row_sum_; }
  std::size_t total_nnz() const noexcept { return bins_.size(); }

  /// Appends a sparse row (bins strictly ascending, values > 0).
  void push_back(const std::uint8_t* bins, const std::uint16_t* values, int nnz);
  /// Appends a dense 256-value row as it is (zeros dropped, no preprocessing).
  void push_back_dense(const std::uint16_t* row);
  /// The dense 256 values of row i.
  void dense_row(std::size_t i, std::uint16_t* out) const;
  void reserve(std::size_t rows, std::size_t nnz);
  /// Memory held, in bytes.
  std::size_t bytes() const noexcept;

 private:
  std::vector<std::uint64_t> offsets_{0};
  std::vector<std::uint8_t> bins_;
  std::vector<std::uint16_t> values_;
  std::uint16_t max_value_ = 0;
  std::uint32_t max_row_sum_ = 0;
};

/// Preprocesses every patch of `d` and appends the kept ones to `out`.
/// @param kept when not null, receives for each patch of d whether it was kept.
/// @return the number of patches appended.
std::size_t append_patches(const core::DenseDescriptors& d, const PatchParams& params, PatchSet& out,
                           std::vector<bool>* kept = nullptr);

}  // namespace centrist::codebook
