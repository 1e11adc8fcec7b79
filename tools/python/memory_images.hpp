// Interim: training images from memory (decoded images and labels instead
// of a dataset folder), with the signature of the in-memory loader that is
// coming to classifiers/pipeline/loaded_images.hpp. Delete this file and call
// pipeline::load_images when that lands.
//
//   LoadedImages loaded = load_images_in_memory(images, labels, names, load_options_for(params), dense, progress);
//
// Image i stands in the dataset as "images[i]" (the name in failures).
// Unusable images (smaller than options.min_side or one patch plus the census
// border) are recorded in `failures`, as the file loader records unreadable
// files. Memory and cost: as pipeline::load_images.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "classifiers/pipeline/loaded_images.hpp"

namespace centrist::python {

/// @throws std::invalid_argument when images and labels differ in size, a
///         label is outside [0, class_names.size()), or a class has no usable image.
pipeline::LoadedImages load_images_in_memory(const std::vector<cv::Mat>& images, const std::vector<int>& labels,
                                             std::vector<std::string> class_names, const pipeline::LoadOptions& options,
                                             const core::DenseParams& dense, Progress& progress);

}  // namespace centrist::python
