// CENTRIST (CENsus TRansform hISTogram, Wu & Rehg): the 256-bin histogram of
// the census-transform values of a region, and the Sobel-magnitude image that
// the Sobel variant feeds through the same pipeline (SPEC 1).
//
//   cv::Mat1b ct = census_transform(gray);
//   Histogram256 h = centrist_histogram(ct, cv::Rect(0, 0, ct.cols, ct.rows));
//   // sum(h) == ct.total() == (H - 2) * (W - 2)
//
// Cost: O(area) per rectangle. For many rectangles on a grid use
// dense_grid.hpp, which shares work between overlapping patches.
#pragma once

#include <array>
#include <cstdint>

#include <opencv2/core.hpp>

namespace centrist::core {

inline constexpr int kCentristBins = 256;
using Histogram256 = std::array<std::uint32_t, kCentristBins>;

/// Histogram of ct over `rect` (CT coordinates; clipped to the image).
Histogram256 centrist_histogram(const cv::Mat1b& ct, cv::Rect rect);

/// Sobel gradient magnitude sqrt(gx^2 + gy^2) of a gray image (3x3 Sobel,
/// replicated border), linearly rescaled so that its maximum is 255 (an
/// all-flat image gives all zeros), as the Sobel variant of SPEC 1 expects.
cv::Mat1b sobel_magnitude(const cv::Mat1b& gray);

}  // namespace centrist::core
