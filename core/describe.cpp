#include "core/describe.hpp"

#include <mutex>

#include <tbb/parallel_for.h>

#include "core/errors.hpp"
#include "core/image.hpp"

namespace centrist::core {

BatchDescriptors describe_files(const std::vector<std::filesystem::path>& files, const DenseParams& params,
                                Progress& progress) {
  params.validate();
  BatchDescriptors batch;
  batch.images.resize(files.size());
  std::vector<std::string> errors(files.size());
  ProgressTask task(progress, "describing images", files.size());
  const int min_side = params.patch_size + 2 * 1;
  tbb::parallel_for(std::size_t{0}, files.size(), [&](std::size_t i) {
    try {
      batch.images[i] = dense_centrist(load_gray(files[i], min_side), params);
    } catch (const InputError& e) {
      errors[i] = e.what();
    }
    task.advance();
  });
  for (std::size_t i = 0; i < files.size(); ++i) {
    if (!errors[i].empty()) batch.failures.push_back({i, std::move(errors[i])});
  }
  return batch;
}

}  // namespace centrist::core
