// Compact, lossless storage of the dense CENTRIST descriptors of many images
// in one contiguous buffer, so that a whole dataset stays in memory once and
// is re-encoded by every split's codebook (the experiment keeps all 4485
// 15-scene images, about 4.1M patches).
//
//   PackedDescriptors set;
//   for (const auto& d : images) set.append(d);                // or DescriptorCache::describe
//   core::DenseDescriptors scratch;
//   for (std::size_t i = 0; i < set.image_count(); ++i) { set.unpack(i, scratch); use(scratch); }
//
// Layout: a 16x16 CENTRIST patch histogram has 256 counts spread over ~75
// non-zero bins on 15-scene, so each patch is stored sparsely:
//   nnz_minus_one[p]       uint8   (1 <= nnz <= 256)
//   entries                uint16 per non-zero bin: bin | (count - 1) << 8
//   variances[p]           float   (pixel variance under the patch)
// with per-image geometry (size, grid, patch size, step) and offsets; patch
// centres are not stored, they follow from the grid (core/dense_grid.hpp).
// Counts above 256 cannot be stored: patches larger than 16x16 are refused.
//
// Memory: about 1 + 2 * nnz + 4 bytes per patch (155 bytes at nnz = 75,
// against 512 for the dense uint16 rows): ~0.65 GB for all of 15-scene.
// Cost: append is O(n * 256) per image; unpack is O(n * (256 + nnz)) (a
// zeroed row and a scatter per patch), about 75 us for a 900-patch image
// (3% of the assignment that follows it).
//
// Why not PatchSet or kernels::SparseRows: this store keeps the raw counts
// and variances of every patch, before any preprocessing, in half the bytes
// (count - 1 packed with the bin), so that one describe serves every
// codebook and preprocessing an experiment tries; PatchSet holds patches
// after preprocessing, SparseRows holds float feature rows.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/dense_grid.hpp"
#include "core/large_pages.hpp"

namespace centrist::codebook {

struct PackedImageInfo {
  int image_width = 0;
  int image_height = 0;
  int grid_cols = 0;
  int grid_rows = 0;
  int patch_size = 0;
  int step = 0;                     ///< grid spacing (0 when the grid has a single patch)
  std::size_t first_patch = 0;      ///< index of the image's first patch in the set
  std::size_t patch_count = 0;
  std::size_t first_entry = 0;      ///< index of the image's first sparse entry
  std::size_t entry_count = 0;
  bool operator==(const PackedImageInfo&) const = default;
};

class PackedDescriptors {
 public:
  /// Largest patch whose counts fit (16 x 16 = 256 pixels).
  static constexpr int kMaxPatchPixels = 256;

  /// Appends one image's descriptors (its grid step is read from the
  /// centres).
  /// @throws std::invalid_argument when the descriptors are inconsistent
  ///         (sizes, centres not on a regular grid) or patches exceed 256 pixels.
  void append(const core::DenseDescriptors& d);
  /// Appends every image of `other`, in order.
  void append(const PackedDescriptors& other);
  /// Reserves room for `images` images, `patches` patches and `entries` sparse entries.
  void reserve(std::size_t images, std::size_t patches, std::size_t entries);

  std::size_t image_count() const noexcept { return images_.size(); }
  std::size_t patch_count() const noexcept { return nnz_minus_one_.size(); }
  std::size_t entry_count() const noexcept { return entries_.size(); }
  bool empty() const noexcept { return images_.empty(); }
  /// @throws std::out_of_range
  const PackedImageInfo& image(std::size_t i) const;

  /// The image's descriptors, exactly as appended; `out`'s buffers are
  /// reused (no allocation once they have grown to the largest image).
  /// @throws std::out_of_range
  void unpack(std::size_t image, core::DenseDescriptors& out) const;
  core::DenseDescriptors unpack(std::size_t image) const;
  /// unpack without the histograms (left empty): sizes, centres, variances.
  /// @throws std::out_of_range
  void unpack_geometry(std::size_t image, core::DenseDescriptors& out) const;

  /// Bytes held by the buffers (capacity, not size).
  std::size_t memory_bytes() const noexcept;
  /// Releases spare capacity (after appends without a matching reserve).
  void shrink_to_fit();

  /// Raw views, for serialisation (descriptor_cache.cpp) and tests.
  const std::vector<PackedImageInfo>& images() const noexcept { return images_; }
  const std::vector<std::uint8_t>& nnz_minus_one() const noexcept { return nnz_minus_one_; }
  const core::LargeVector<std::uint16_t>& entries() const noexcept { return entries_; }
  const std::vector<float>& variances() const noexcept { return variances_; }
  /// Rebuilds a set from raw views (as written by the cache).
  /// @throws std::invalid_argument when the pieces are inconsistent.
  static PackedDescriptors from_parts(std::vector<PackedImageInfo> images, std::vector<std::uint8_t> nnz_minus_one,
                                      core::LargeVector<std::uint16_t> entries, std::vector<float> variances);

  bool operator==(const PackedDescriptors&) const = default;

 private:
  std::vector<PackedImageInfo> images_;
  std::vector<std::uint8_t> nnz_minus_one_;  ///< per patch
  core::LargeVector<std::uint16_t> entries_;  ///< per non-zero bin (most of the bytes: huge pages, a fault per 2 MiB)
  std::vector<float> variances_;             ///< per patch
};

}  // namespace centrist::codebook
