// The images of a dataset, decoded and described once, for every step of
// `train` and every split and configuration of `experiment`.
//
//   LoadedImages images = load_images(data, load_options_for(params), dense, progress);
//   for (const std::string& f : images.failures) warn(f);     // unreadable images, named
//
// Memory: the packed descriptors up to LoadOptions::descriptor_memory_bytes
// per store (256 MiB by default; all of 15-scene would be ~0.65 GB, twice that
// with the mirror images), the rest in a temporary file; the gray images when
// PACT is used (~0.3 GB for 15-scene).
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "classifiers/pipeline/train_params.hpp"
#include "codebook/descriptor_store.hpp"
#include "core/dataset.hpp"
#include "core/dense_grid.hpp"
#include "core/image_input.hpp"
#include "core/progress.hpp"

namespace centrist::pipeline {

/// Which version of each image a feature describes: the image as read
/// (copy 0) or its copy shrunk by LoadOptions::copy_scales[copy - 1], or
/// the mirror image of either.
struct ImageView {
  std::size_t copy = 0;
  bool mirrored = false;
};

struct LoadOptions {
  bool descriptors = true;  ///< dense CENTRIST (bag of words)
  bool gray = false;        ///< the gray images (spatial PACT)
  /// Also describe every image's left-right mirror image
  /// (LoadedImages::mirrored_descriptors; with `descriptors` only), for
  /// TrainParams::mirror_training with bag of words. Doubles the
  /// descriptors' memory and describe time. On by default, as
  /// mirror_training is.
  bool mirrored = true;
  /// Also describe a copy of every image shrunk by each of these factors
  /// (core::scaled_copy of the image as read, no smaller than
  /// image.min_side; and its mirror image when `mirrored`), for
  /// TrainParams::augment_scales with bag of words: one more store per
  /// factor (two with `mirrored`). PACT makes its copies from the gray images.
  std::vector<double> copy_scales;
  /// The images (indices into the dataset) whose mirror image and shrunk
  /// copies are described; empty: every image. `train --train-per-class`
  /// passes its training images, so that the held-out ones, which are only
  /// predicted, are described once, as read (with 3 copies and mirror
  /// images, 8 descriptions of each image are otherwise made).
  std::vector<std::size_t> view_images;
  /// How every image is read: the working resolution (native unless set)
  /// and the smallest usable side (smaller images are reported, left out).
  core::ImageParams image;
  /// Descriptor bytes each store (originals, mirror images) keeps in
  /// memory; beyond it the store moves to a temporary file in
  /// spill_directory and is read back in batches (codebook/descriptor_store.hpp).
  /// The results are the same either way.
  std::uint64_t descriptor_memory_bytes = kDefaultDescriptorMemory;
  /// Largest batch read back from a store on disk, in descriptor bytes.
  std::uint64_t batch_bytes = kDefaultBatchBytes;
  /// Empty: std::filesystem::temp_directory_path() ($TMPDIR, else /tmp).
  std::filesystem::path spill_directory;
  static constexpr std::uint64_t kDefaultDescriptorMemory = std::uint64_t{256} << 20;
  static constexpr std::uint64_t kDefaultBatchBytes = std::uint64_t{64} << 20;
};

/// What `train` / `experiment` must load for `params` (one encoder), with
/// the smallest usable image side of that encoder, at `resolution`.
LoadOptions load_options_for(const TrainParams& params, const core::WorkingResolution& resolution = {});

/// The working resolution of the training images `train` (indices into
/// data.images) under params.resolution (their median size by default).
core::WorkingResolution training_resolution(const TrainParams& params, const core::Dataset& data,
                                            const std::vector<std::size_t>& train);

struct LoadedImages {
  core::Dataset data;
  /// usable[i]: image i of data.images was read (and described).
  std::vector<bool> usable;
  /// One line per unusable image: file and problem.
  std::vector<std::string> failures;
  core::ImageParams image;  ///< as the images were read (resolution, smallest side)
  core::DenseParams dense;
  /// Descriptors of the usable images; packed_index[i] is image i's index
  /// in `descriptors` (only valid when usable[i]).
  codebook::DescriptorStore descriptors;
  std::vector<std::size_t> packed_index;
  /// Batch size for reading the stores (LoadOptions::batch_bytes).
  std::uint64_t batch_bytes = LoadOptions::kDefaultBatchBytes;
  /// Descriptors of the mirror images (same packing as `descriptors`), when
  /// loaded with LoadOptions::mirrored; empty otherwise.
  codebook::DescriptorStore mirrored_descriptors;
  /// LoadOptions::copy_scales, and (bag of words) the descriptors of each
  /// copy and of its mirror image, numbered as `descriptors`.
  std::vector<double> copy_scales;
  std::vector<codebook::DescriptorStore> copy_descriptors, mirrored_copy_descriptors;
  /// with_views[i]: image i's mirror image and copies were described
  /// (LoadOptions::view_images); view_index[i] is then its index in those
  /// stores (when usable[i]), which number these images in dataset order.
  std::vector<bool> with_views;
  std::vector<std::size_t> view_index;
  bool mirrored = false;  ///< LoadOptions::mirrored, as loaded
  /// Gray images (empty Mat for unusable ones), when asked for.
  std::vector<cv::Mat1b> gray;
  std::size_t usable_count() const;
  /// The usable subset of `indices`.
  std::vector<std::size_t> usable_only(const std::vector<std::size_t>& indices) const;
  /// packed_index of each of `images` (usable images only): their indices in `descriptors`.
  std::vector<std::size_t> packed_rows(const std::vector<std::size_t>& images) const;
  /// The indices of `images` (usable images only) in store(view).
  /// @throws std::invalid_argument for an image whose mirror image and
  ///         copies were not described (LoadOptions::view_images).
  std::vector<std::size_t> rows(const ImageView& view, const std::vector<std::size_t>& images) const;
  /// The descriptors of `view` (the images or their mirror images, as read
  /// or as copy view.copy), numbered as `descriptors`.
  /// @throws std::invalid_argument when they were not loaded.
  const codebook::DescriptorStore& store(const ImageView& view) const;
};

/// Loads and describes every image of `data` in parallel (core::read_image
/// with options.image). Unreadable images are recorded in `failures`, not thrown.
/// @throws InputError naming the class folder when a class has no usable image.
LoadedImages load_images(const core::Dataset& data, LoadOptions options, const core::DenseParams& dense,
                         Progress& progress = no_progress());

/// The same for decoded images in memory (any type core::prepare_image takes),
/// image i of class labels[i] (0 .. class_names.size() - 1); in the result's
/// dataset, image i is named "image <i>" (data.root is empty).
/// @throws std::invalid_argument when sizes differ or a label is out of range;
///         InputError as above.
LoadedImages load_images(const std::vector<cv::Mat>& images, const std::vector<int>& labels,
                         std::vector<std::string> class_names, LoadOptions options,
                         const core::DenseParams& dense, Progress& progress = no_progress());

}  // namespace centrist::pipeline
