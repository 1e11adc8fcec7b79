// Bag-of-visual-words encoder (Wu & Rehg section VI, SPEC 4): an image's
// dense CENTRIST patches are assigned to their nearest codewords (Codebook,
// Euclidean or HIK, exact or FLANN) and counted in the spatial pyramid of
// bow_pyramid.hpp: K x 31 values for a level-2 pyramid (6200 for K = 200).
//
//   const Codebook codebook = Codebook::load("words.cnt");
//   const BowEncoder encoder(codebook, BowParams{});        // level 2, per-level L1, spm weights
//   std::vector<float> v = encoder.encode(core::dense_centrist(gray, codebook.dense_params()));
//   RowMatrixXf all = encoder.encode_all(packed_set, progress);   // one image per row, parallel
//
// Layout: one image per row, float, block-major inside a row (v[b*K + k]);
// see bow_pyramid.hpp for the block order and the normalisations.
//
// Cost per image with n patches: the codebook's assignment (O(n z K), z ~ 75
// non-zero bins per patch; see codebook.hpp) plus the pyramid, O(n * 5) adds
// and O(K * 31) for the normalisation: the pyramid is well under 1% of the
// assignment. encode_all runs one TBB task per image and reuses per-thread
// scratch (the unpacked descriptors: 0.5 MB, the words); rows do not depend on
// the number of threads. Memory: the result, rows x dimension() floats
// (111 MB for 4485 images at 6200 dimensions).
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include <opencv2/core.hpp>

#include "codebook/bow_pyramid.hpp"
#include "codebook/cache_packed_descriptors.hpp"
#include "codebook/codebook.hpp"
#include "codebook/descriptor_store.hpp"
#include "codebook/feature_matrix.hpp"
#include "core/dense_grid.hpp"
#include "core/progress.hpp"

namespace centrist::codebook {

class BowEncoder {
 public:
  /// Keeps a copy of the codebook (cheap: its tables are shared).
  /// @throws std::invalid_argument for invalid params or options, or an empty codebook.
  BowEncoder(const Codebook& codebook, const BowParams& params = {}, const AssignOptions& assign = {});

  const Codebook& codebook() const noexcept { return codebook_; }
  const BowParams& params() const noexcept { return params_; }
  const AssignOptions& assign_options() const noexcept { return assign_; }
  int words() const noexcept { return codebook_.size(); }
  /// K * pyramid_block_count(levels).
  std::size_t dimension() const noexcept { return dimension_; }

  /// Encodes one image's descriptors into `out` (dimension() floats,
  /// overwritten). `words` is scratch (resized as needed).
  /// @throws std::invalid_argument when the descriptors were computed with
  ///         another patch size than the codebook's, or have no patch.
  void encode(const core::DenseDescriptors& d, float* out, std::vector<int>& words) const;
  std::vector<float> encode(const core::DenseDescriptors& d) const;

  /// The pyramid of already assigned words (-1: left out) of patches
  /// centred at `centres` on a width x height image, into `out`.
  void encode_words(const std::vector<int>& words, const std::vector<cv::Point>& centres, int width, int height,
                    float* out) const;

  /// Dense descriptors with the codebook's grid (codebook().dense_params()),
  /// then encode().
  /// @throws std::invalid_argument when the image is smaller than one patch.
  std::vector<float> encode_image(const cv::Mat1b& gray) const;

  /// Every image of `set`, in parallel: row i encodes set image i.
  /// Cancelled from `progress` propagates.
  RowMatrixXf encode_all(const PackedDescriptors& set, Progress& progress = no_progress()) const;

  /// The images `images` of `set` (indices into it), in parallel: row r
  /// encodes set image images[r]. Cancelled from `progress` propagates.
  /// @throws std::out_of_range for an index past the set.
  RowMatrixXf encode_images(const PackedDescriptors& set, const std::vector<std::size_t>& images,
                            Progress& progress = no_progress()) const;

  /// Called with each encoded batch: rows.row(k) encodes image images[first + k].
  using EncodedBatchFn = std::function<void(const RowMatrixXf& rows, std::size_t first)>;
  /// encode_images for the images `images` of a store (possibly on disk),
  /// read and encoded in batches of at most batch_bytes of descriptors; fn
  /// receives each batch's rows in order. Memory: one batch and its rows.
  /// @throws as encode_images; InputError when the store's file cannot be read.
  void encode_stored_batches(const DescriptorStore& store, const std::vector<std::size_t>& images,
                             std::uint64_t batch_bytes, const EncodedBatchFn& fn,
                             Progress& progress = no_progress()) const;
  /// The same into one matrix (row r encodes images[r]): encode_images' values.
  RowMatrixXf encode_stored(const DescriptorStore& store, const std::vector<std::size_t>& images,
                            std::uint64_t batch_bytes, Progress& progress = no_progress()) const;

 private:
  void encode_rows(const PackedDescriptors& set, const std::vector<std::size_t>& images, RowMatrixXf& out,
                   ProgressTask& task) const;
  /// @throws std::invalid_argument unless patch_size is the codebook's.
  void check_patch_size(int patch_size) const;
  Codebook codebook_;
  BowParams params_;
  AssignOptions assign_;
  std::size_t dimension_ = 0;
};

}  // namespace centrist::codebook
