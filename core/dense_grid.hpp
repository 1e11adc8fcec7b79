// Dense CENTRIST patch descriptors: every patch_size x patch_size window of
// the census-transform image on a regular grid with spacing `step` (Wu & Rehg
// section IV-E, following Lazebnik et al.: 16x16 patches every 8 pixels).
//
//   DenseDescriptors d = dense_centrist(gray, DenseParams{});
//   for (std::size_t i = 0; i < d.count(); ++i) use(d.row(i), d.centres[i]);
//
// Geometry: patches tile the CT image (H-2) x (W-2) from its top-left corner,
// patch (r, c) covers CT pixels [c*step, c*step + patch) x [r*step, ...), i.e.
// image pixels shifted by one (the CT border). Its centre in image coordinates
// is (1 + c*step + patch/2, 1 + r*step + patch/2), so the patch is the window
// [x-8, x+8) x [y-8, y+8) of SPEC 4 around its centre. Every patch holds
// exactly patch*patch CT values.
//
// Layout: `histograms` is count() x 256, one patch per row, row-major,
// uint16 counts (a 16x16 patch has at most 256 in one bin).
//
// Cost: one pass over the CT image into cell x cell histograms
// (cell = gcd(patch, step), 8 by default), then each patch is the sum of
// (patch/cell)^2 cell histograms, added as separable row and column sums:
// O(W H + N * 256 * 2 patch/cell) instead of O(N * patch^2) scattered
// increments, where N = number of patches. Memory: the output plus about
// (1 + patch/cell) rows of 8-bit cell counts (~30 KB for a 300 px wide image).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "core/census_transform.hpp"
#include "core/centrist.hpp"

namespace centrist::core {

struct DenseParams {
  int patch_size = 16;  ///< Wu & Rehg IV-E (after Lazebnik et al. 2006): 16x16 patches
  int step = 8;         ///< ... sampled every 8 pixels
  /// @throws std::invalid_argument unless 2 <= patch_size <= 255 and 1 <= step.
  void validate() const;
  bool operator==(const DenseParams&) const = default;
};

struct DenseDescriptors {
  int image_width = 0;   ///< of the gray image the patches come from
  int image_height = 0;
  int grid_cols = 0;     ///< patches per row
  int grid_rows = 0;     ///< patches per column
  int patch_size = 0;
  std::vector<std::uint16_t> histograms;  ///< count() x 256, row-major
  std::vector<cv::Point> centres;         ///< image coordinates, row-major grid order
  std::vector<float> variances;           ///< pixel variance of the image pixels under each patch

  std::size_t count() const noexcept { return centres.size(); }
  const std::uint16_t* row(std::size_t i) const noexcept { return histograms.data() + i * kCentristBins; }
};

/// Smallest image side with one patch: the patch plus the census border on each side.
inline int min_image_side(const DenseParams& params) noexcept { return params.patch_size + 2 * kCensusBorder; }

/// Number of patch positions along a side of `image_side` pixels (0 when
/// the image is too small for one patch).
int patches_along(int image_side, const DenseParams& params);

/// Dense descriptors of a gray image (computes the census transform).
/// @throws std::invalid_argument when the image is smaller than one patch
///         plus the census border.
DenseDescriptors dense_centrist(const cv::Mat1b& gray, const DenseParams& params = {});

/// Same result, computed the plain way (a histogram per patch by a loop over
/// its pixels): the reference for tests and benchmarks.
DenseDescriptors dense_centrist_naive(const cv::Mat1b& gray, const DenseParams& params = {});

}  // namespace centrist::core
