// The working resolution: the pixel scale every image is brought to before
// its census transform, so that a model sees a user's 4000x3000 phone photo
// or a 2x enlargement at the scale of its training images (no larger).
// CENTRIST counts local intensity orderings of neighbouring pixels, which
// change with the pixel scale: without it, a model trained on 15-scene
// (about 256x256) fails on the same images at twice the size or more
// (docs/robustness.md measures it).
//
//   WorkingResolution r{256};                          // sqrt(width * height) -> 256 px
//   cv::Mat1b working = r.apply(gray);                 // 4000x3000 -> 296x222
//   WorkingResolution chosen = WorkingResolution::median_of(training_sizes);
//
// The measure is the square root of the pixel area, so that every image at
// working resolution has about side^2 pixels whatever its aspect ratio (the
// cost of describing it is bounded, and a panorama is not enlarged to a
// huge image as a shorter-side rule would do). Larger images are shrunk
// with area interpolation (the average of the covered pixels, no
// aliasing); smaller ones are described as they are, never enlarged:
// interpolation cannot restore the detail, and the census transform of an
// interpolated image is a different texture (on a validation split inside
// the 15-scene training images, half- and three-quarter-size copies scored
// 48 and 74 points as they are, 31 and 49 enlarged: docs/robustness.md).
// An image at or below the working size is returned as it is. side = 0 is
// the native resolution (no resizing): what model files of older versions
// mean.
// Cost: one cv::resize, O(input pixels + output pixels).
#pragma once

#include <vector>

#include <opencv2/core.hpp>

namespace centrist::core {

struct WorkingResolution {
  /// Target square root of width x height, in pixels; 0: native (no resizing).
  int side = 0;

  bool native() const noexcept { return side == 0; }
  /// The size `input` is resized to: input itself when native() or when it
  /// has at most side^2 pixels; each side at least 1 pixel.
  cv::Size size_for(cv::Size input) const;
  /// `gray` at the working resolution (shared, not copied, when the size is unchanged).
  cv::Mat1b apply(const cv::Mat1b& gray) const;
  /// @throws std::invalid_argument unless side is 0 or in [kMinSide, kMaxSide].
  void validate() const;

  /// The median over `sizes` of sqrt(width x height), rounded to a multiple
  /// of kRounding pixels, so that training sets drawn from one dataset
  /// (the splits of an experiment) agree on one resolution.
  /// @throws std::invalid_argument for an empty list.
  static WorkingResolution median_of(const std::vector<cv::Size>& sizes);

  static constexpr int kMinSide = 32;     ///< a few patches across (our choice)
  static constexpr int kMaxSide = 4096;   ///< beyond any training set we know of (our choice)
  static constexpr int kRounding = 8;     ///< the dense grid's step (Wu & Rehg IV-E)

  bool operator==(const WorkingResolution&) const = default;
};

}  // namespace centrist::core
