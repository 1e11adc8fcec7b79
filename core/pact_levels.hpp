// The per-block part of spatial PACT (Wu & Rehg section IV-A, SPEC 2-3): the
// resized pyramid levels, and for every pyramid block its CENTRIST with bins
// 0 and 255 removed, normalised to zero mean and unit norm, plus the block's
// pixel mean and standard deviation. spatial_pact.hpp projects these on a
// PCA basis; this file knows nothing of PCA.
//
//   PactBlocks b = pact_blocks(gray, 2);           // 31 blocks
//   const float* x = b.row(5);                     // 254 floats, mean 0, norm 1
//   float m = b.mean[5], s = b.stddev[5];          // in [0, 1] (pixel values / 255)
//
// How "the image is resized between levels so that all blocks contain the
// same number of pixels" is read here (docs/pact.md gives the reasons):
//   - With L = `levels`, every block has bw x bh pixels at every level, where
//     bw = floor(W / 2^L), bh = floor(H / 2^L) (the size of a level-L block).
//   - Level L is the central 2^L bw x 2^L bh crop of the image (at most
//     2^L - 1 columns and rows are dropped, split between the two sides), so
//     the finest level is the original pixels, never interpolated.
//   - Level l < L is that crop shrunk by the exact integer factor 2^(L-l):
//     each pixel is the mean of a 2^(L-l) x 2^(L-l) box, rounded half up
//     (computed exactly from integer box sums). Its size is 2^l bw x 2^l bh,
//     so its 2^l x 2^l grid blocks, and the shifted blocks, are bw x bh.
//   - Blocks inside a level follow core/spatial_pyramid.hpp (pyramid_blocks on
//     the level image); the order is level 0, 1, ..., L, regular blocks
//     row-major, then shifted blocks row-major.
// Block borders: the census transform is computed once on each whole level
// image, so a pixel on a block border is compared with its neighbours in the
// adjacent block (the CT value of a pixel does not depend on the partition).
// Pixels on the border of the level image have no CT value (SPEC 1) and are
// not counted: blocks touching the image border count (bw - 1) or (bw - 2)
// CT values per row instead of bw. The unit-norm normalisation makes this
// irrelevant to the features. The pixel statistics use all bw x bh pixels.
//
// Normalisation: x_b = (h_b - mean(h)) / ||h - mean(h)|| over the 254 bins
// b = 1..254 (computed in double from the integer counts, stored as float).
// A block whose remaining bins are all equal (e.g. a flat block: every CT
// value is 255, which is removed) has no direction: its row is all zeros.
//
// Cost: O(W H) per level image (box sums, census transform, one histogram
// increment per CT pixel into half-block cells; each block is the sum of 4
// cells) plus O(blocks * 256). About 1.33 W H pixel visits in all for L = 2.
// Memory: the level images (4/3 of the crop at most), their CT images, and
// (2^(l+1))^2 x 1 KB of cell histograms for the finest level (64 KB for L = 2).
#pragma once

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "core/centrist.hpp"

namespace centrist::core {

/// CENTRIST bins kept by PACT: 1..254 (bins 0 and 255 removed, paper IV-A).
inline constexpr int kPactBins = 254;

/// Smallest accepted block side in pixels: a level-0 image of bw x bh must
/// still have a census-transform interior and half-block cells (our choice).
inline constexpr int kPactMinBlockSide = 4;

/// Sizes shared by all levels of one image.
struct PactGeometry {
  int levels = 0;
  cv::Size block;  ///< bw x bh: the size of every block at every level
  cv::Rect crop;   ///< the part of the input image that level `levels` is
  /// Size of the level-l image: 2^l bw x 2^l bh.
  cv::Size level_size(int level) const { return {block.width << level, block.height << level}; }
};

/// Geometry of a width x height image with levels 0..levels.
/// @throws std::invalid_argument when levels is outside [0, 6] or a block
///         would be smaller than kPactMinBlockSide on a side.
PactGeometry pact_geometry(cv::Size image, int levels);

/// Smallest image side that pact_geometry accepts for `levels`.
int pact_min_image_side(int levels);

/// The level images 0..levels: [l] is 2^l bw x 2^l bh; [levels] is a view
/// (ROI, no copy) of `gray`, the others are new images.
/// @throws std::invalid_argument as pact_geometry, or for an empty image.
std::vector<cv::Mat1b> pact_level_images(const cv::Mat1b& gray, int levels);

/// Per-block features of one image, blocks in the order described above.
struct PactBlocks {
  int count = 0;               ///< number of blocks, pyramid_block_count(levels)
  std::vector<float> centrist; ///< count x kPactBins, row-major, zero mean and unit norm (or all zero)
  std::vector<float> mean;     ///< pixel mean of each block / 255, in [0, 1]
  std::vector<float> stddev;   ///< pixel standard deviation (population) of each block / 255
  const float* row(int block) const noexcept { return centrist.data() + static_cast<std::size_t>(block) * kPactBins; }
};

/// Computes the blocks of `gray` into `out` (its buffers are reused).
/// @throws std::invalid_argument as pact_level_images.
void pact_blocks(const cv::Mat1b& gray, int levels, PactBlocks& out);
PactBlocks pact_blocks(const cv::Mat1b& gray, int levels);

/// The raw 256-bin CENTRIST of every block (CT values counted as described
/// above), same order: what pact_blocks normalises. For tests and inspection.
std::vector<Histogram256> pact_block_histograms(const cv::Mat1b& gray, int levels);

/// Normalises bins 1..254 of a histogram to zero mean and unit norm into
/// out[0..253]. @return false (and all zeros) when those bins are all equal.
bool pact_normalise(const std::uint32_t* histogram256, float* out);

}  // namespace centrist::core
