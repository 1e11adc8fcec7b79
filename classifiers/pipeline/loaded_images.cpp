#include "classifiers/pipeline/loaded_images.hpp"

#include <algorithm>
#include <functional>
#include <stdexcept>

#include "core/errors.hpp"
#include "core/pact_levels.hpp"

namespace centrist::pipeline {

LoadOptions load_options_for(const TrainParams& params, const core::WorkingResolution& resolution) {
  LoadOptions load;
  load.descriptors = params.encoder == EncoderKind::bow;
  load.mirrored = load.descriptors && params.mirror_training;
  if (load.descriptors) load.copy_scales = params.augment_scales;
  load.gray = params.encoder == EncoderKind::pact;
  load.image.resolution = resolution;
  load.image.min_side = load.gray ? core::pact_min_image_side(params.pact.levels)
                                  : core::min_image_side(params.codebook.sample.dense);
  return load;
}

core::WorkingResolution training_resolution(const TrainParams& params, const core::Dataset& data,
                                            const std::vector<std::size_t>& train) {
  std::vector<std::filesystem::path> files;
  files.reserve(train.size());
  for (std::size_t i : train) files.push_back(data.images.at(i).path);
  return params.resolution.resolve(files);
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

std::vector<std::size_t> LoadedImages::rows(const ImageView& view, const std::vector<std::size_t>& images) const {
  if (view.copy == 0 && !view.mirrored) return packed_rows(images);
  std::vector<std::size_t> out;
  out.reserve(images.size());
  for (std::size_t i : images) {
    if (!with_views.at(i)) {
      throw std::invalid_argument("LoadedImages: image " + std::to_string(i) + " (" + data.images[i].path.string() +
                                  ") was loaded without its mirror image and copies (LoadOptions::view_images)");
    }
    out.push_back(view_index[i]);
  }
  return out;
}

const codebook::DescriptorStore& LoadedImages::store(const ImageView& view) const {
  if (view.mirrored && !mirrored)
    throw std::invalid_argument("LoadedImages: images were loaded without mirror images (LoadOptions::mirrored)");
  if (view.copy == 0) return view.mirrored ? mirrored_descriptors : descriptors;
  if (view.copy > copy_descriptors.size())
    throw std::invalid_argument("LoadedImages: no copy " + std::to_string(view.copy) + " of the images (" +
                                std::to_string(copy_descriptors.size()) + " loaded: LoadOptions::copy_scales)");
  return (view.mirrored ? mirrored_copy_descriptors : copy_descriptors)[view.copy - 1];
}

std::vector<std::size_t> LoadedImages::usable_only(const std::vector<std::size_t>& indices) const {
  std::vector<std::size_t> out;
  out.reserve(indices.size());
  for (std::size_t i : indices)
    if (usable.at(i)) out.push_back(i);
  return out;
}

namespace {

// Describes image i (already at the working resolution) into the stores,
// which keep them in memory up to their budget and on disk beyond.
struct ImageSink {
  const LoadOptions& options;
  const core::DenseParams& dense;
  LoadedImages& loaded;
  // Per version of the images (as read, then each copy; each with its
  // mirror images): the store and image -> its slot in it.
  struct Stores {
    codebook::DescriptorStore* store;
    codebook::DescriptorStore* mirrored;
    std::vector<std::size_t> slot, mirrored_slot;
  };
  std::vector<Stores> versions;

  ImageSink(const LoadOptions& o, const core::DenseParams& d, LoadedImages& l, std::size_t n)
      : options(o), dense(d), loaded(l) {
    const std::filesystem::path dir =
        options.spill_directory.empty() ? std::filesystem::temp_directory_path() : options.spill_directory;
    const auto new_store = [&] { return codebook::DescriptorStore(options.descriptor_memory_bytes, dir); };
    loaded.descriptors = new_store();
    loaded.mirrored_descriptors = new_store();
    loaded.copy_scales = options.descriptors ? options.copy_scales : std::vector<double>();
    for (std::size_t k = 0; k < loaded.copy_scales.size(); ++k) {
      loaded.copy_descriptors.push_back(new_store());
      loaded.mirrored_copy_descriptors.push_back(new_store());
    }
    versions.push_back({&loaded.descriptors, &loaded.mirrored_descriptors, {}, {}});
    for (std::size_t k = 0; k < loaded.copy_scales.size(); ++k)
      versions.push_back({&loaded.copy_descriptors[k], &loaded.mirrored_copy_descriptors[k], {}, {}});
    for (Stores& v : versions) v.slot.assign(n, 0), v.mirrored_slot.assign(n, 0);
    loaded.mirrored = options.descriptors && options.mirrored;
    loaded.with_views.assign(n, options.view_images.empty());
    for (std::size_t i : options.view_images) {
      if (i >= n) {
        throw std::invalid_argument("load_images: view image " + std::to_string(i) + " of a dataset of " +
                                    std::to_string(n) + " images");
      }
      loaded.with_views[i] = true;
    }
    loaded.batch_bytes = options.batch_bytes;
    if (options.gray) loaded.gray.resize(n);
  }
  void operator()(std::size_t i, const cv::Mat1b& gray) {
    if (options.gray) loaded.gray[i] = gray;
    if (!options.descriptors) return;
    const std::size_t described = loaded.with_views[i] ? versions.size() : 1;
    for (std::size_t v = 0; v < described; ++v) {
      const cv::Mat1b image = v == 0 ? gray : core::scaled_copy(gray, loaded.copy_scales[v - 1], options.image.min_side);
      codebook::PackedDescriptors one;
      one.append(core::dense_centrist(image, dense));
      versions[v].slot[i] = versions[v].store->append(one);
      if (!options.mirrored || !loaded.with_views[i]) continue;
      one = codebook::PackedDescriptors();
      one.append(core::dense_centrist(core::mirror_image(image), dense));
      versions[v].mirrored_slot[i] = versions[v].mirrored->append(one);
    }
  }
  // The stores number the usable images in dataset order (the mirror and
  // copy stores those with views only).
  void select(const std::vector<bool>& usable) {
    loaded.view_index.assign(usable.size(), 0);
    for (std::size_t i = 0, next = 0; i < usable.size(); ++i)
      if (usable[i] && loaded.with_views[i]) loaded.view_index[i] = next++;
    if (!options.descriptors) return;
    for (std::size_t k = 0; k < versions.size(); ++k) {
      Stores& v = versions[k];
      std::vector<std::size_t> kept, kept_mirrored;
      for (std::size_t i = 0; i < usable.size(); ++i) {
        if (!usable[i]) continue;
        const bool views = loaded.with_views[i];
        if (k == 0 || views) kept.push_back(v.slot[i]);
        if (views) kept_mirrored.push_back(v.mirrored_slot[i]);
      }
      v.store->select(kept);
      if (options.mirrored) v.mirrored->select(kept_mirrored);
    }
  }
};

// Marks the usable images, numbers them in the packed stores and checks
// that every class kept one.
void finish(LoadedImages& loaded, ImageSink& sink, const std::vector<core::ImageFailure>& failures) {
  const core::Dataset& data = loaded.data;
  loaded.usable.assign(data.images.size(), true);
  for (const auto& f : failures) {
    loaded.usable[f.index] = false;
    loaded.failures.push_back(f.message);
  }
  loaded.packed_index.assign(data.images.size(), 0);
  std::vector<std::size_t> usable_per_class(data.class_names.size(), 0);
  for (std::size_t i = 0, next = 0; i < data.images.size(); ++i) {
    if (!loaded.usable[i]) continue;
    loaded.packed_index[i] = next++;
    ++usable_per_class[static_cast<std::size_t>(data.images[i].label)];
  }
  sink.select(loaded.usable);
  for (std::size_t c = 0; c < usable_per_class.size(); ++c) {
    if (usable_per_class[c] == 0) {
      throw InputError(data.root / data.class_names[c], "class has no readable image (" +
                                                            std::to_string(data.class_counts()[c]) +
                                                            " images, none could be used)");
    }
  }
}

// The images as they will be read: the descriptors need one patch per image
// whatever the options ask.
LoadedImages start_loading(const core::Dataset& data, LoadOptions& options, const core::DenseParams& dense) {
  dense.validate();
  if (options.descriptors) options.image.min_side = std::max(options.image.min_side, core::min_image_side(dense));
  options.image.validate();
  LoadedImages loaded;
  loaded.data = data;
  loaded.image = options.image;
  loaded.dense = dense;
  return loaded;
}

}  // namespace

LoadedImages load_images(const core::Dataset& data, LoadOptions options, const core::DenseParams& dense,
                         Progress& progress) {
  LoadedImages loaded = start_loading(data, options, dense);
  std::vector<std::filesystem::path> files;
  files.reserve(data.images.size());
  for (const auto& im : data.images) files.push_back(im.path);
  ImageSink sink(options, dense, loaded, files.size());
  const auto failures = core::for_each_image(files, options.image, "loading images", std::ref(sink), progress);
  finish(loaded, sink, failures);
  return loaded;
}

LoadedImages load_images(const std::vector<cv::Mat>& images, const std::vector<int>& labels,
                         std::vector<std::string> class_names, LoadOptions options,
                         const core::DenseParams& dense, Progress& progress) {
  if (images.size() != labels.size()) {
    throw std::invalid_argument("load_images: " + std::to_string(images.size()) + " images but " +
                                std::to_string(labels.size()) + " labels");
  }
  core::Dataset data;
  data.class_names = std::move(class_names);
  for (std::size_t i = 0; i < images.size(); ++i) {
    if (labels[i] < 0 || static_cast<std::size_t>(labels[i]) >= data.class_names.size()) {
      throw std::invalid_argument("load_images: label " + std::to_string(labels[i]) + " of image " + std::to_string(i) +
                                  " is not in [0, " + std::to_string(data.class_names.size()) + ")");
    }
    data.images.push_back({"image " + std::to_string(i), labels[i]});
  }
  LoadedImages loaded = start_loading(data, options, dense);
  ImageSink sink(options, dense, loaded, images.size());
  const auto failures = core::for_each_input(images.size(), "loading images", [&](std::size_t i) {
    sink(i, core::prepare_image(images[i], options.image, data.images[i].path));
  }, progress);
  finish(loaded, sink, failures);
  return loaded;
}

}  // namespace centrist::pipeline
