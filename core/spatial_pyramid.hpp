// Spatial pyramid layout of CENTRIST (Wu & Rehg section III-F, SPEC 2): level
// l splits the image into a 2^l x 2^l grid plus the same-size grid shifted by
// half a block, (2^l - 1)^2 more blocks. Levels 0..2 give 1 + 5 + 25 = 31
// blocks; levels 0..3 give 144.
//
//   auto blocks = pyramid_blocks(2, 273, 245);   // 31 blocks
//   for (int b = 0; b < 31; ++b) if (blocks[b].rect.contains({x, y})) hist[b * K + word] += 1;
// (codebook/bow_pyramid.hpp finds a point's blocks with two bit masks for encoding.)
//
// Order: level 0 first, then level 1, then level 2; inside a level the regular
// blocks row-major, then the shifted blocks row-major.
//
// Coordinates are integer pixels. Along a side of S pixels level l has
// half-block boundaries b_k = floor(k * S / 2^(l+1)), k = 0..2^(l+1): regular
// block i spans [b_2i, b_2i+2), shifted block i spans [b_2i+1, b_2i+3). Blocks
// are half-open, so a pixel belongs to exactly one regular block per level.
#pragma once

#include <vector>

#include <opencv2/core.hpp>

namespace centrist::core {

struct PyramidBlock {
  int level = 0;
  bool shifted = false;
  cv::Rect rect;  ///< image pixels, half-open
};

/// Number of blocks of levels 0..max_level (31 for 2).
int pyramid_block_count(int max_level);

/// Blocks of levels 0..max_level on a width x height image.
/// @throws std::invalid_argument for max_level outside [0, 6] or a size
///         smaller than 2^max_level pixels.
std::vector<PyramidBlock> pyramid_blocks(int max_level, int width, int height);

}  // namespace centrist::core
