// The one path from an image, as a file or as pixels in memory, to the gray
// image that the encoders describe: decode (any format OpenCV reads, with
// the EXIF orientation applied), 8-bit gray (core/image.hpp), the size
// checks, and the working resolution (core/working_resolution.hpp). Every
// command, the training pipeline and Model::predict go through it, so a
// model treats a user's photo exactly as it treated its training images.
//
//   ImageParams params{WorkingResolution{256}, pact_min_image_side(2)};
//   cv::Mat1b gray = read_image("photo.jpg", params);            // throws InputError
//   cv::Mat1b same = prepare_image(cv::imread("photo.jpg"), params, "photo.jpg");
//   std::vector<ImageFailure> failed = for_each_image(files, params, "describing",
//       [&](std::size_t i, const cv::Mat1b& gray) { out[i] = dense_centrist(gray); }, progress);
//
// Sizes: an image is refused when either side is below params.min_side
// (what the encoder needs: one patch plus the census border, or a level-2
// PACT pyramid), as it arrives or at the working resolution (a panorama
// shrunk to the working area can lose its short side).
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include <opencv2/core.hpp>

#include "core/image.hpp"
#include "core/progress.hpp"
#include "core/working_resolution.hpp"

namespace centrist::core {

struct ImageParams {
  WorkingResolution resolution;   ///< native unless set (a model stores its own)
  int min_side = kMinImageSide;   ///< smallest side, as read and at the working resolution
  /// @throws std::invalid_argument for an invalid resolution or min_side < 3.
  void validate() const;
  bool operator==(const ImageParams&) const = default;
};

/// Any 1/3/4-channel image of depth 8U/16U/32F (core::to_gray8) as the gray
/// image at the working resolution.
/// @throws InputError naming `name` for an empty image, an unsupported type
///         or a size below the limits of the file comment.
cv::Mat1b prepare_image(const cv::Mat& image, const ImageParams& params, const std::filesystem::path& name);

/// load_gray(file), then prepare_image. @throws InputError naming the file.
cv::Mat1b read_image(const std::filesystem::path& file, const ImageParams& params);

/// The working resolution of a training set: WorkingResolution::median_of
/// the sizes of `files` (read from their headers in parallel; files whose
/// size cannot be read are left out, the reading of the images reports them).
/// @throws InputError naming the first file when no size can be read at all.
WorkingResolution median_resolution(const std::vector<std::filesystem::path>& files);

/// How training sets the working resolution (`--image-size`): the median
/// of its training images (automatic, the default), or a given one (side 0:
/// native, no resizing, as model files of older versions).
struct ResolutionChoice {
  bool automatic = true;
  WorkingResolution fixed;  ///< when not automatic

  /// "auto", "native" or a side in pixels. @throws std::invalid_argument otherwise.
  static ResolutionChoice parse(std::string_view text);
  std::string to_string() const;
  /// The resolution for a training set of `files` (median_resolution when automatic).
  WorkingResolution resolve(const std::vector<std::filesystem::path>& files) const;
  void validate() const { fixed.validate(); }
  bool operator==(const ResolutionChoice&) const = default;
};

/// An image that could not be used: its index in the input list, the
/// message (naming the file and the problem) and the problem alone.
struct ImageFailure {
  std::size_t index = 0;
  std::string message;
  std::string problem;
};

/// Runs work(i) for i in [0, n) in parallel (TBB, one task per item) and
/// collects the InputErrors it throws instead of propagating them: the
/// failures come back in ascending index order. The error policy of every
/// loop over images. Cancelled from `progress` propagates. `task` names the
/// progress task.
std::vector<ImageFailure> for_each_input(std::size_t n, std::string_view task,
                                         const std::function<void(std::size_t)>& work,
                                         Progress& progress = no_progress());

/// Reads every file with read_image in parallel (TBB, one task per image)
/// and calls use(i, gray) for each readable one, from any thread. An
/// InputError from reading or from `use` is collected, not thrown: the
/// failures come back in ascending index order. Cancelled from `progress`
/// propagates. `task` names the progress task.
std::vector<ImageFailure> for_each_image(const std::vector<std::filesystem::path>& files, const ImageParams& params,
                                         std::string_view task,
                                         const std::function<void(std::size_t, const cv::Mat1b&)>& use,
                                         Progress& progress = no_progress());

}  // namespace centrist::core
