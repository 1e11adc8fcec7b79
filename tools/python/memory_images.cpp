#include "tools/python/memory_images.hpp"

#include <algorithm>
#include <stdexcept>

#include <tbb/parallel_for.h>

#include "core/image.hpp"

namespace centrist::python {

using pipeline::LoadedImages;

namespace {

// The dataset entry of each image (its name and label), checked.
core::Dataset memory_dataset(std::size_t images, const std::vector<int>& labels, std::vector<std::string> class_names) {
  if (labels.size() != images) {
    throw std::invalid_argument("load_images: " + std::to_string(images) + " images but " +
                                std::to_string(labels.size()) + " labels");
  }
  core::Dataset data;
  data.root = "(images in memory)";
  data.class_names = std::move(class_names);
  for (std::size_t i = 0; i < images; ++i) {
    if (labels[i] < 0 || static_cast<std::size_t>(labels[i]) >= data.class_names.size()) {
      throw std::invalid_argument("load_images: label " + std::to_string(labels[i]) + " of images[" +
                                  std::to_string(i) + "] is outside [0, " + std::to_string(data.class_names.size()) +
                                  ")");
    }
    data.images.push_back({"images[" + std::to_string(i) + "]", labels[i]});
  }
  return data;
}

}  // namespace

LoadedImages load_images_in_memory(const std::vector<cv::Mat>& images, const std::vector<int>& labels,
                                   std::vector<std::string> class_names, const pipeline::LoadOptions& options,
                                   const core::DenseParams& dense, Progress& progress) {
  dense.validate();
  const std::size_t n = images.size();
  LoadedImages loaded;
  loaded.data = memory_dataset(n, labels, std::move(class_names));
  loaded.dense = dense;
  loaded.usable.assign(n, false);
  loaded.packed_index.assign(n, 0);
  if (options.gray) loaded.gray.resize(n);
  const bool mirrored = options.descriptors && options.mirrored;
  std::vector<codebook::PackedDescriptors> packed(n), mirrored_packed(n);
  std::vector<std::string> errors(n);
  const int min_side = std::max(options.min_side, dense.patch_size + 2);
  {
    ProgressTask task(progress, "describing images", n);
    tbb::parallel_for(std::size_t{0}, n, [&](std::size_t i) {
      const cv::Mat1b gray = core::to_gray8(images[i]);
      if (gray.cols < min_side || gray.rows < min_side) {
        errors[i] = loaded.data.images[i].path.string() + ": image is " + std::to_string(gray.cols) + "x" +
                    std::to_string(gray.rows) + ", smaller than the minimum " + std::to_string(min_side) + "x" +
                    std::to_string(min_side);
      } else {
        if (options.descriptors) packed[i].append(core::dense_centrist(gray, dense));
        if (mirrored) mirrored_packed[i].append(core::dense_centrist(core::mirror_image(gray), dense));
        if (options.gray) loaded.gray[i] = gray;
      }
      task.advance();
    });
  }
  std::vector<bool> class_used(loaded.data.class_names.size(), false);
  for (std::size_t i = 0; i < n; ++i) {
    if (!errors[i].empty()) {
      loaded.failures.push_back(errors[i]);
      continue;
    }
    loaded.usable[i] = true;
    class_used[static_cast<std::size_t>(labels[i])] = true;
    loaded.packed_index[i] = loaded.descriptors.image_count();
    if (options.descriptors) loaded.descriptors.append(packed[i]);
    if (mirrored) loaded.mirrored_descriptors.append(mirrored_packed[i]);
  }
  for (std::size_t c = 0; c < class_used.size(); ++c) {
    if (!class_used[c]) {
      throw std::invalid_argument("load_images: class '" + loaded.data.class_names[c] + "' (label " +
                                  std::to_string(c) + ") has no usable image");
    }
  }
  return loaded;
}

}  // namespace centrist::python
