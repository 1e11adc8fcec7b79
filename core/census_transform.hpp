// Census transform (Zabih & Woodfill 1994) as used by CENTRIST (Wu & Rehg,
// SPEC 1). For every interior pixel p the 8 neighbours q are compared, bit = 1
// when I(p) >= I(q), most significant bit first, left to right, top to bottom:
//
//   0x80 0x40 0x20
//   0x10  p   0x08
//   0x04 0x02 0x01
//
// Layout: the result has (H - 2) x (W - 2) pixels; result(y, x) is the CT
// value of input pixel (y + 1, x + 1). Border pixels have no value.
//
//   cv::Mat1b ct = centrist::core::census_transform(gray);  // 214 for the paper's example
//
// Cost: O(W H), one branch-free pass, 8 compares per pixel, 16, 32 or 64
// pixels at a time (SSE, AVX2 or AVX-512, chosen at run time). Memory: the output only.
#pragma once

#include <opencv2/core.hpp>

namespace centrist::core {

/// Offset between CT coordinates and image coordinates (one border pixel).
inline constexpr int kCensusBorder = 1;

/// @throws std::invalid_argument when the image is smaller than 3x3.
cv::Mat1b census_transform(const cv::Mat1b& gray);

/// Census value of the 3x3 window centred on gray(y, x): the definition,
/// written plainly, for tests and for single pixels. 1 <= x < W-1, 1 <= y < H-1.
unsigned char census_at(const cv::Mat1b& gray, int y, int x);

}  // namespace centrist::core
