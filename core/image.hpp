// Image decoding at the library boundary: any file OpenCV can decode becomes
// an 8-bit single-channel image (CENTRIST ignores colour, SPEC 1), upright:
// the EXIF orientation of a phone photo is applied, so that a portrait
// taken with the camera turned is described the way it is seen.
//
//   cv::Mat1b gray = centrist::core::load_gray("scene.jpg");
//
// 16-bit images are scaled to 8 bits, colour and alpha images are converted
// with OpenCV's luminance weights (the alpha channel is ignored). Size
// checks and the working resolution are the next step: core/image_input.hpp.
#pragma once

#include <filesystem>

#include <opencv2/core.hpp>

namespace centrist::core {

/// Smallest side of an image that can be described: one 16x16 patch plus
/// the one-pixel census-transform border on each side.
inline constexpr int kMinImageSide = 16 + 2 * 1;

/// Reads an image file, applies its EXIF orientation and converts it to 8-bit gray.
/// @throws InputError naming the file when it is missing, unreadable, empty
///         or not decodable (truncated, not an image).
cv::Mat1b load_gray(const std::filesystem::path& file);

/// Decodes an in-memory encoded image (the same steps and checks as
/// load_gray; `name` is used in error messages).
cv::Mat1b decode_gray(const std::vector<unsigned char>& bytes, const std::filesystem::path& name);

/// The pixel size of an image file (width x height as stored, before any
/// EXIF rotation, which does not change the area). JPEG and PNG sizes are
/// read from the file header (a few hundred bytes); other formats are
/// decoded.
/// @throws InputError naming the file when it cannot be read or decoded.
cv::Size read_image_size(const std::filesystem::path& file);

/// Converts any 1/3/4-channel image of depth 8U/16U/32F to 8-bit gray
/// (16-bit divided by 257, float assumed in [0, 1]).
/// @throws std::invalid_argument for other depths or channel counts.
cv::Mat1b to_gray8(const cv::Mat& image);

/// The left-right mirror image (what mirrored training adds to a training set).
cv::Mat1b mirror_image(const cv::Mat1b& gray);

/// `gray` shrunk by `factor` in (0, 1] with area interpolation (as a
/// smaller photo of the scene would be), each side kept at least
/// `min_side` pixels (never above its own): the training copies of
/// multi-scale training (pipeline::TrainParams::augment_scales).
/// @throws std::invalid_argument when factor is not in (0, 1].
cv::Mat1b scaled_copy(const cv::Mat1b& gray, double factor, int min_side);

}  // namespace centrist::core
