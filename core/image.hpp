// Image loading at the library boundary: any file OpenCV can decode becomes
// an 8-bit single-channel image (CENTRIST ignores colour, SPEC 1).
//
//   cv::Mat1b gray = centrist::core::load_gray("scene.jpg");
//
// 16-bit images are scaled to 8 bits, colour and alpha images are converted
// with OpenCV's luminance weights.
#pragma once

#include <filesystem>

#include <opencv2/core.hpp>

namespace centrist::core {

/// Smallest side accepted by default: one 16x16 patch plus the one-pixel
/// census-transform border on each side.
inline constexpr int kMinImageSide = 18;

/// Reads an image file and converts it to 8-bit gray.
/// @param min_side images whose width or height is below it are rejected.
/// @throws InputError naming the file when it is missing, unreadable, empty,
///         not decodable (truncated, not an image) or too small.
cv::Mat1b load_gray(const std::filesystem::path& file, int min_side = kMinImageSide);

/// Decodes an in-memory encoded image (the same checks as load_gray; `name`
/// is used in error messages).
cv::Mat1b decode_gray(const std::vector<unsigned char>& bytes, const std::filesystem::path& name,
                      int min_side = kMinImageSide);

/// Converts any 1/3/4-channel image of depth 8U/16U/32F to 8-bit gray
/// (16-bit divided by 257, float assumed in [0, 1]).
/// @throws std::invalid_argument for other depths or channel counts.
cv::Mat1b to_gray8(const cv::Mat& image);

/// The left-right mirror image (what mirrored training adds to a training set).
cv::Mat1b mirror_image(const cv::Mat1b& gray);

}  // namespace centrist::core
