#include "core/describe.hpp"

namespace centrist::core {

BatchDescriptors describe_files(const std::vector<std::filesystem::path>& files, const ImageParams& image,
                                const DenseParams& params, Progress& progress) {
  params.validate();
  BatchDescriptors batch;
  batch.images.resize(files.size());
  batch.failures = for_each_image(files, image, "describing images", [&](std::size_t i, const cv::Mat1b& gray) {
    batch.images[i] = dense_centrist(gray, params);
  }, progress);
  return batch;
}

}  // namespace centrist::core
