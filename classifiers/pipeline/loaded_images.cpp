#include "classifiers/pipeline/loaded_images.hpp"

#include <algorithm>

#include <tbb/parallel_for.h>

#include "core/errors.hpp"
#include "core/image.hpp"

namespace centrist::pipeline {

LoadOptions load_options_for(const TrainParams& params) {
  LoadOptions load;
  load.descriptors = params.encoder == EncoderKind::bow;
  load.mirrored = load.descriptors && params.mirror_training;
  load.gray = params.encoder == EncoderKind::pact;
  load.min_side = load.gray ? core::pact_min_image_side(params.pact.levels) : 18;
  return load;
}

std::size_t LoadedImages::usable_count() const {
  return static_cast<std::size_t>(std::count(usable.begin(), usable.end(), true));
}

std::vector<std::size_t> LoadedImages::packed_rows(const std::vector<std::size_t>& images) const {
  std::vector<std::size_t> rows;
  rows.reserve(images.size());
  for (std::size_t i : images) rows.push_back(packed_index.at(i));
  return rows;
}

std::vector<std::size_t> LoadedImages::usable_only(const std::vector<std::size_t>& indices) const {
  std::vector<std::size_t> out;
  out.reserve(indices.size());
  for (std::size_t i : indices)
    if (usable.at(i)) out.push_back(i);
  return out;
}

LoadedImages load_images(const core::Dataset& data, const LoadOptions& options, const core::DenseParams& dense,
                         Progress& progress) {
  dense.validate();
  const std::size_t n = data.images.size();
  LoadedImages loaded;
  loaded.data = data;
  loaded.dense = dense;
  loaded.usable.assign(n, false);
  loaded.packed_index.assign(n, 0);
  if (options.gray) loaded.gray.resize(n);
  const bool mirrored = options.descriptors && options.mirrored;
  std::vector<codebook::PackedDescriptors> packed(options.descriptors ? n : 0);
  std::vector<codebook::PackedDescriptors> mirrored_packed(mirrored ? n : 0);
  std::vector<std::string> errors(n);
  const int min_side = std::max(options.min_side, dense.patch_size + 2);
  {
    ProgressTask task(progress, "loading images", n);
    tbb::parallel_for(std::size_t{0}, n, [&](std::size_t i) {
      try {
        cv::Mat1b gray = core::load_gray(data.images[i].path, min_side);
        if (options.descriptors) packed[i].append(core::dense_centrist(gray, dense));
        if (mirrored) mirrored_packed[i].append(core::dense_centrist(core::mirror_image(gray), dense));
        if (options.gray) loaded.gray[i] = std::move(gray);
      } catch (const InputError& e) {
        errors[i] = e.what();
      }
      task.advance();
    });
  }
  // One allocation for the whole store: growing it image by image copied
  // the ~660 MB of 15-scene several times over (a fifth of a BoW run's
  // loading time went to memmove and page faults).
  const auto reserve_for = [n](codebook::PackedDescriptors& store, const std::vector<codebook::PackedDescriptors>& parts) {
    std::size_t patches = 0;
    std::size_t entries = 0;
    for (const auto& p : parts) {
      patches += p.patch_count();
      entries += p.entries().size();
    }
    store.reserve(n, patches, entries);
  };
  if (options.descriptors) reserve_for(loaded.descriptors, packed);
  if (mirrored) reserve_for(loaded.mirrored_descriptors, mirrored_packed);
  std::vector<std::size_t> usable_per_class(data.class_names.size(), 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (!errors[i].empty()) {
      loaded.failures.push_back(std::move(errors[i]));
      continue;
    }
    loaded.usable[i] = true;
    ++usable_per_class[static_cast<std::size_t>(data.images[i].label)];
    if (options.descriptors) {
      loaded.packed_index[i] = loaded.descriptors.image_count();
      loaded.descriptors.append(packed[i]);
      packed[i] = codebook::PackedDescriptors();
    }
    if (mirrored) {
      loaded.mirrored_descriptors.append(mirrored_packed[i]);
      mirrored_packed[i] = codebook::PackedDescriptors();
    }
  }
  for (std::size_t c = 0; c < usable_per_class.size(); ++c) {
    if (usable_per_class[c] == 0) {
      throw InputError(data.root / data.class_names[c], "class has no readable image (" +
                                                            std::to_string(data.class_counts()[c]) +
                                                            " files, none could be used)");
    }
  }
  return loaded;
}

}  // namespace centrist::pipeline
