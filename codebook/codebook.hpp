// A trained visual-word codebook (SPEC 4): K codewords over preprocessed
// CENTRIST patches (patch_set.hpp), under the Euclidean distance or in the
// feature space of the histogram intersection kernel (HIK, Wu, Tan & Rehg,
// ICCV 2009; SPEC 4a), and the nearest-codeword assignment that encoding and
// codeword maps use.
//
//   Codebook cb = Codebook::load("words.cnt");            // or train_codebook(...)
//   std::vector<int> words;
//   cb.assign(descriptors, words);                        // -1: patch left out
//   cb.assign(descriptors, words, {AssignMethod::flann}); // approximate, large K
//
// Codewords:
//  - euclidean: K centres with coordinates quantised to multiples of
//    2^-frac_bits (frac_bits >= 5 for 16x16 patches, i.e. 1/32 of a count or
//    finer). The quantisation makes every distance an exact integer computed
//    identically on every machine and SIMD width; see kmeans.hpp.
//  - hik: each codeword is the implicit mean, in the HIK feature space, of
//    its training cluster; stored as the cluster's per-bin value counts.
//    d^2(x, j) = k(x,x) - (2/n_j) sum_{i in j} k(x, x_i) + (1/n_j^2) sum_{i,i' in j} k(x_i, x_i'),
//    the middle sum being sum_d T_jd[x_d] with T_jd[v] = sum_{i in j} min(v, x_id).
//
// Exact assignment cost, per patch with z non-zero bins (z ~ 75 on 15-scene):
//  - euclidean: z*K multiply-adds (||c||^2 - 2 x.c over x's non-zero bins,
//    codebook stored transposed so the loop over the K codewords vectorises,
//    register-blocked for each instruction-set level: kernels/sparse_dot.hpp)
//    + K for the arg-min. Tables: 256*K floats (200 KB for K = 200).
//  - hik: z*K integer additions of table entries T_j[d][x_d]
//    (kernels/hik_tables.hpp: uint32, 256*(v_max+1)*K entries, 26 MB for
//    K = 200, v_max = 128, laid out in blocks of 16 codewords). A batch of
//    patches is scored block by block: the lines of one block that a batch
//    reads (a few hundred KB) stay in L2 while all its patches use them,
//    instead of every patch streaming its rows from the whole table.
// Approximate assignment (AssignMethod::flann) queries a FLANN hierarchical
// k-means tree over the K explicit centres (the cluster means) for a few
// candidates and re-scores them exactly; see AssignOptions for the measured
// agreement with exact assignment (99.9% at K = 200, 68-90% at K = 4000).
// Speed per instruction-set level: benchmarks/README.md ("Nearest-codeword
// assignment"); every level assigns the same words.
//
// Thread safety: const methods may be called concurrently. Assignment of
// many patches runs in parallel with TBB; its result does not depend on the
// number of threads.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <boost/serialization/version.hpp>

#include "codebook/cache_packed_descriptors.hpp"
#include "codebook/patch_set.hpp"
#include "core/dense_grid.hpp"
#include "core/model_file.hpp"
#include "core/working_resolution.hpp"

namespace centrist::codebook {

enum class CodebookKernel { euclidean, hik };
std::string to_string(CodebookKernel kernel);
/// @throws std::invalid_argument for a name other than euclidean, hik.
CodebookKernel codebook_kernel_from_string(std::string_view name);

enum class AssignMethod { exact, flann };
std::string to_string(AssignMethod method);
/// @throws std::invalid_argument for a name other than exact, flann.
AssignMethod assign_method_from_string(std::string_view name);

/// How patches are matched to codewords.
///
/// flann: a hierarchical k-means tree (FLANN KMeansIndex, k-means++ seeds
/// from a fixed seed, so the same tree every run; FLANN's randomised
/// kd-forest shuffles from std::random_device and is not reproducible) over
/// the K cluster means returns `candidates` approximate nearest means after
/// `checks` distance evaluations; they are re-scored exactly under the
/// codebook's kernel and the best is taken. Worth it only for large K
/// (thousands); for K = 200 exact assignment is 12x faster.
/// Measured agreement with exact assignment on 50,000 15-scene patches
/// (bench_assign, benchmarks/README.md, "Nearest-codeword assignment"), default candidates = 4:
///   K = 200,  checks 64: 99.9% (euclidean), 94.8% (hik);
///   K = 1000, checks 64: 88.7%;
///   K = 4000, checks 32 / 64 / 128: 68% / 80% / 90%, at 0.5x / 0.8x / 1.3x
///   the time of exact assignment.
struct AssignOptions {
  AssignMethod method = AssignMethod::exact;
  int checks = 64;      ///< FLANN leaves visited per query (our choice)
  int branching = 16;   ///< FLANN k-means tree branching factor (our choice for K ~ 200..4000)
  int candidates = 4;   ///< approximate neighbours re-scored exactly (our choice)
  /// @throws std::invalid_argument unless checks >= 1, branching >= 2, candidates >= 1.
  void validate() const;
};

/// What training did, kept in the file for `model info` and reproducibility.
struct TrainingInfo {
  std::uint64_t seed = 0;
  std::uint64_t patches = 0;   ///< patches clustered
  int iterations = 0;
  double objective = 0.0;      ///< final k-means objective (mean per patch)
  bool converged = false;
  bool operator==(const TrainingInfo&) const = default;
};

namespace detail {
struct AssignEngine;  // derived search tables (codebook.cpp)
}

class Codebook {
 public:
  /// An empty codebook (size() == 0); assigning with it throws.
  Codebook();

  /// Euclidean codebook from centres quantised to multiples of
  /// 2^-frac_bits: `quantised` holds K x 256 integers, row-major
  /// (centre value = quantised / 2^frac_bits).
  /// @throws std::invalid_argument for K < 1, a size mismatch, negative
  ///         values or frac_bits outside [0, 16].
  static Codebook euclidean(const PatchParams& params, std::vector<std::int32_t> quantised, int K, int frac_bits);

  /// HIK codebook of the clusters `labels` (values in [0, K), -1 ignored)
  /// of `patches`. Every cluster must be non-empty.
  /// @throws std::invalid_argument on a size mismatch, a label out of
  ///         range or an empty cluster.
  static Codebook hik(const PatchParams& params, const PatchSet& patches, const std::vector<int>& labels, int K);

  bool empty() const noexcept { return k_ == 0; }
  int size() const noexcept { return k_; }
  static constexpr int dims() noexcept { return kPatchDims; }
  CodebookKernel kernel() const noexcept { return kernel_; }
  const PatchParams& patch_params() const noexcept { return patch_params_; }

  /// The dense grid the training patches came from (encoders should use
  /// the same); default DenseParams unless set_dense_params was called.
  const core::DenseParams& dense_params() const noexcept { return dense_params_; }
  void set_dense_params(const core::DenseParams& params);
  /// The working resolution its training images were described at (images
  /// to encode or map with it are brought to the same); native unless set,
  /// and for files of version 0.
  const core::WorkingResolution& resolution() const noexcept { return resolution_; }
  /// @throws std::invalid_argument for an invalid resolution.
  void set_resolution(const core::WorkingResolution& resolution);
  const TrainingInfo& training_info() const noexcept { return info_; }
  void set_training_info(const TrainingInfo& info) { info_ = info; }

  /// Explicit centres, K x 256 floats row-major, in preprocessed units:
  /// the Euclidean centres, or for HIK the means of the clusters (HIK
  /// assignment does not use them; FLANN and visualisations do).
  const std::vector<float>& centres() const noexcept { return centres_; }
  /// Euclidean only: the quantised centres and their fractional bits.
  const std::vector<std::int32_t>& quantised_centres() const noexcept { return quantised_; }
  int frac_bits() const noexcept { return frac_bits_; }
  /// HIK only: members per cluster.
  const std::vector<std::uint32_t>& cluster_sizes() const noexcept { return cluster_sizes_; }

  /// Nearest codeword of each patch of `d` (preprocessed with
  /// patch_params()); -1 for patches left out (low variance).
  /// @throws std::logic_error on an empty codebook.
  void assign(const core::DenseDescriptors& d, std::vector<int>& words, const AssignOptions& options = {}) const;

  /// Same for n raw 256-bin histograms (n x 256 uint16, row-major), e.g.
  /// the per-pixel windows of a codeword map. `variances` (n values) may be
  /// null: then only all-zero rows are left out.
  void assign_histograms(const std::uint16_t* rows, std::size_t n, std::vector<int>& words,
                         const float* variances = nullptr, const AssignOptions& options = {}) const;

  /// Same for the patches of image `image` of a packed set, read from its
  /// sparse entries (no dense 256-bin detour): the words of
  /// assign(set.unpack(image)).
  /// @throws std::out_of_range for a bad image index.
  void assign_packed(const PackedDescriptors& set, std::size_t image, std::vector<int>& words,
                     const AssignOptions& options = {}) const;

  /// Same for already preprocessed patches (no patch is left out).
  void assign(const PatchSet& patches, std::vector<int>& words, const AssignOptions& options = {}) const;

  /// Nearest codeword of one preprocessed sparse patch (exact).
  int nearest(const std::uint8_t* bins, const std::uint16_t* values, int nnz) const;

  /// Squared distances (euclidean: in preprocessed units; hik: in the
  /// kernel's feature space) from one preprocessed patch to all K
  /// codewords, computed exactly as assignment compares them.
  void distances(const std::uint8_t* bins, const std::uint16_t* values, int nnz, double* out) const;

  /// Writes the codebook atomically (kind "codebook", core/model_file.hpp).
  /// @throws std::logic_error on an empty codebook; ModelFileError on I/O errors.
  void save(const std::filesystem::path& file, core::ArchiveFormat format = core::ArchiveFormat::binary) const;
  /// @throws ModelFileError naming the file when it is missing, truncated,
  ///         corrupt, of another kind or inconsistent.
  static Codebook load(const std::filesystem::path& file);

  template <class Archive>
  void serialize(Archive& ar, unsigned int version);

 private:
  void finish();  // validates the state and builds the engine
  const detail::AssignEngine& engine() const;

  CodebookKernel kernel_ = CodebookKernel::euclidean;
  PatchParams patch_params_;
  core::DenseParams dense_params_;
  core::WorkingResolution resolution_;
  TrainingInfo info_;
  int k_ = 0;
  std::vector<float> centres_;            // K x 256
  // euclidean
  std::vector<std::int32_t> quantised_;   // K x 256
  int frac_bits_ = 0;
  // hik: per cluster, per bin, the counts of each value, sparse:
  // entries (bin, value, count) grouped by cluster in ascending (bin, value).
  std::vector<std::uint32_t> cluster_sizes_;
  std::vector<std::uint64_t> hik_offsets_;   // K + 1
  std::vector<std::uint8_t> hik_bins_;
  std::vector<std::uint16_t> hik_values_;
  std::vector<std::uint32_t> hik_counts_;
  std::shared_ptr<const detail::AssignEngine> engine_;
};

}  // namespace centrist::codebook

// 1: the working resolution.
BOOST_CLASS_VERSION(centrist::codebook::Codebook, 1)
