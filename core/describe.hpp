// Dense CENTRIST descriptors of many image files at once, in parallel with
// TBB (one task per image; the result order is the input order, whatever the
// number of threads). Images are read through core/image_input.hpp (EXIF
// orientation, working resolution, size checks).
//
//   BatchDescriptors batch = describe_files(paths, ImageParams{}, DenseParams{}, progress);
//   if (!batch.failures.empty()) report(batch.failures);
//
// Memory: N_patches x 256 x 2 bytes per image (about 0.5 MB for a 270 x 250
// image with the default grid).
#pragma once

#include <filesystem>
#include <vector>

#include "core/dense_grid.hpp"
#include "core/image_input.hpp"
#include "core/progress.hpp"

namespace centrist::core {

struct BatchDescriptors {
  std::vector<DenseDescriptors> images;  ///< one per input; empty (count() == 0) for failures
  std::vector<ImageFailure> failures;    ///< ascending index
};

/// Reads each file (read_image with `image`) and computes its dense descriptors.
/// Unreadable or too-small images are collected in `failures`, not thrown;
/// Cancelled from `progress` propagates.
BatchDescriptors describe_files(const std::vector<std::filesystem::path>& files, const ImageParams& image,
                                const DenseParams& params, Progress& progress = no_progress());

}  // namespace centrist::core
