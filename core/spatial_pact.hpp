// Spatial PACT (Principal component Analysis of Census Transform
// histograms; Wu & Rehg section IV-A, SPEC 3): the paper's strongest scene
// descriptor and the project's baseline encoder, beside bag of words.
//
// For every block of the spatial pyramid (31 blocks for L = 2, on resized
// level images, see core/pact_levels.hpp for the exact geometry and border
// handling): CENTRIST without bins 0 and 255 (254 dims), zero mean and unit
// norm, projected on the first 40 eigenvectors of a PCA without mean
// subtraction (core/pca.hpp), then the block's pixel mean and standard
// deviation (both / 255) when block_stats is on (for SVMs; off for 1-NN).
// With the Sobel variant the same features are computed on the Sobel
// magnitude image (core/centrist.hpp sobel_magnitude, on the whole input
// image, then cropped like it) with a PCA basis of their own, and
// concatenated after the intensity features.
//
//   PactParams params;                                   // L = 2, 40 components
//   SpatialPact pact = SpatialPact::train(pca_images, params, progress);
//   RowMatrixF features = pact.describe_all(images, progress);  // n x 1302
//   pact.save("scene15.pact");                           // kind "pact"
//   SpatialPact same = SpatialPact::load("scene15.pact"); // bit-identical features
//
// Layout of one feature vector (floats): channel-major (intensity, then
// Sobel), then block-major in pyramid order (level 0, 1, ..., L; regular
// blocks row-major, then shifted blocks row-major), and per block
// [components PCA coordinates, mean, stddev]. Dimension:
// channels x pyramid_block_count(L) x (components + 2 * block_stats):
// 1302 for the defaults, 1240 without block stats, 2604 with Sobel.
// Feature matrices hold one image per row (row-major).
//
// PCA training (paper IV-C: "the first 100 images in each category were
// used to perform PCA"): train() uses every image it is given, each
// contributing all its blocks (all levels) to the second-moment matrix;
// pca_training_indices() picks the first pca_images_per_class of each class
// among candidate images. The second-moment matrix is accumulated in double
// with tbb::parallel_deterministic_reduce (fixed split tree over images, so
// the basis does not depend on the number of threads).
//
// Cost: describe is O(W H) for the levels and histograms plus
// O(blocks x 254 x components) for the projection (about 0.3 M multiply-adds
// for L = 2): about 0.1 ms for a 270 x 250 image on one core, half a JPEG
// decode (benchmarks/README.md, section "Spatial PACT extraction"); Sobel doubles it and adds the
// Sobel filter. train is describe's block stage per image plus O(blocks x 254^2)
// per image for the moments, then an O(254^3) eigensolve (about 25 ms).
// Memory: the basis (components x 254 floats per channel, 40 KB); describe
// uses O(W H) scratch; describe_all returns n x dimension() floats.
#pragma once

#include <cstddef>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include <boost/serialization/nvp.hpp>
#include <boost/serialization/version.hpp>
#include <opencv2/core.hpp>

#include "core/dataset.hpp"
#include "core/model_file.hpp"
#include "core/pact_levels.hpp"
#include "core/pca.hpp"
#include "core/progress.hpp"
#include "core/serialization.hpp"

namespace centrist::core {

/// The model-file kind of a saved SpatialPact.
inline constexpr std::string_view kPactKind = "pact";

struct PactParams {
  int levels = 2;           ///< pyramid levels 0..L; paper IV-A/Table III: L = 2 (L = 0..3 studied)
  int components = 40;      ///< PCA eigenvectors kept per block; paper IV-A: 40
  bool sobel = false;       ///< also describe the Sobel image (paper IV-C, "with Sobel image")
  bool block_stats = true;  ///< append block pixel mean and stddev; paper IV-A: yes for SVM, no for 1-NN
  int pca_images_per_class = 100;  ///< images per class for PCA; paper IV-C: first 100 (15-scene)

  /// @throws std::invalid_argument unless 0 <= levels <= 6,
  ///         1 <= components <= 253 and pca_images_per_class >= 1.
  void validate() const;
  bool operator==(const PactParams&) const = default;

  template <class Archive>
  void serialize(Archive& ar, const unsigned int /*version*/) {
    CENTRIST_ARCHIVE_FIELDS(ar, (*this), (levels)(components)(sobel)(block_stats)(pca_images_per_class));
  }
};

/// Everything describe() computes from the pixels before the PCA
/// projection, for every channel: the blocks of the image and, with the
/// Sobel variant, of its Sobel image. An experiment computes them once per
/// image and refits the PCA on each split's training images without going
/// back to the pixels (about 32 KB per channel per image for L = 2).
struct PactImageBlocks {
  PactBlocks gray;
  PactBlocks sobel;  ///< count 0 when made without the Sobel channel
};

/// @throws std::invalid_argument for an empty image or one smaller than
///         pact_min_image_side(levels).
PactImageBlocks pact_image_blocks(const cv::Mat1b& gray, int levels, bool sobel);

class SpatialPact {
 public:
  /// An untrained encoder (what load fills); describe and save throw on it.
  SpatialPact() = default;

  /// Fits the PCA basis (and the Sobel one) on `images` (8-bit gray).
  /// @throws std::invalid_argument for invalid params, no images, or an
  ///         image smaller than pact_min_image_side(levels) (named by index).
  ///         Cancelled from `progress` propagates.
  static SpatialPact train(const std::vector<cv::Mat1b>& images, const PactParams& params,
                           Progress& progress = no_progress());

  /// The same from precomputed blocks (pact_image_blocks with params.levels,
  /// and the Sobel channel when params.sobel): the same basis as train() on
  /// the images they came from.
  /// @throws std::invalid_argument for no blocks or blocks of another shape.
  static SpatialPact train_from_blocks(const std::vector<const PactImageBlocks*>& blocks, const PactParams& params,
                                       Progress& progress = no_progress());

  /// Feature length for `params` (1302 for the defaults).
  static int dimension_for(const PactParams& params);

  bool trained() const noexcept { return !basis_.empty(); }
  const PactParams& params() const noexcept { return params_; }
  int dimension() const { return dimension_for(params_); }
  /// Blocks per channel: pyramid_block_count(levels).
  int block_count() const;
  /// Floats per block: components + 2 with block stats, else components.
  int block_dimension() const noexcept { return params_.components + (params_.block_stats ? 2 : 0); }
  /// Basis of the intensity channel.
  const PcaBasis& basis() const noexcept { return basis_; }
  /// Basis of the Sobel channel (empty without the Sobel variant).
  const PcaBasis& sobel_basis() const noexcept { return sobel_basis_; }

  /// Writes the features of one gray image to out[0 .. dimension()).
  /// @throws std::invalid_argument for an untrained encoder, an empty image
  ///         or one smaller than pact_min_image_side(levels).
  void describe(const cv::Mat1b& gray, float* out) const;
  std::vector<float> describe(const cv::Mat1b& gray) const;

  /// Features of many images, one per row, in parallel over images (TBB);
  /// the result does not depend on the number of threads.
  /// @throws std::invalid_argument as describe, naming the image index.
  RowMatrixF describe_all(const std::vector<cv::Mat1b>& images, Progress& progress = no_progress()) const;

  /// describe() from precomputed blocks (see train): the same features.
  /// @throws std::invalid_argument for blocks of another shape.
  void describe(const PactImageBlocks& blocks, float* out) const;
  /// One row per entry of `blocks`, in parallel.
  RowMatrixF describe_all_blocks(const std::vector<const PactImageBlocks*>& blocks,
                                 Progress& progress = no_progress()) const;

  /// save_object under kPactKind (atomic write).
  /// @throws std::invalid_argument when untrained; InputError when the file cannot be written.
  void save(const std::filesystem::path& file, ArchiveFormat archive = ArchiveFormat::binary) const;
  /// @throws ModelFileError naming the file on any problem.
  static SpatialPact load(const std::filesystem::path& file);

  template <class Archive>
  void serialize(Archive& ar, const unsigned int version);

 private:
  void check_loaded() const;
  /// The bases from the summed second moments of the blocks (sobel: 0 x 0 without Sobel).
  static SpatialPact fit(const Eigen::MatrixXd& gray_moments, const Eigen::MatrixXd& sobel_moments,
                         const PactParams& params, Progress& progress);
  void project_channel(const PactBlocks& blocks, const PcaBasis& basis, float* out) const;
  void check_blocks(const PactImageBlocks& blocks, const char* where) const;

  PactParams params_;
  PcaBasis basis_;
  PcaBasis sobel_basis_;
};

/// The first `per_class` candidates (ascending index, i.e. by file name) of
/// each class: the PCA training images. Pass the training split to keep the
/// test images out of the PCA, or every index for the paper's literal
/// "first 100 images in each category". Classes with fewer give all theirs.
/// @throws std::invalid_argument for an index outside data.images or per_class == 0.
std::vector<std::size_t> pca_training_indices(const Dataset& data, const std::vector<std::size_t>& candidates,
                                              std::size_t per_class);

template <class Archive>
void SpatialPact::serialize(Archive& ar, const unsigned int /*version*/) {
  if constexpr (Archive::is_saving::value) {
    if (!trained()) throw std::invalid_argument("SpatialPact: cannot save an untrained encoder");
  }
  archive_named(ar, "params", params_, "basis", basis_, "sobel_basis", sobel_basis_);
  if constexpr (Archive::is_loading::value) check_loaded();
}

}  // namespace centrist::core

BOOST_CLASS_VERSION(centrist::core::PactParams, 0)
BOOST_CLASS_VERSION(centrist::core::SpatialPact, 0)
